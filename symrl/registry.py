"""Name → plugin lookup for tasks and agents.

A plugin module calls `register_task` / `register_agent` at import time with a frozen
dataclass describing its parameters (validated from the spec) and a factory.  The shipped
plugins live in `symrl.tasks` and `symrl.agents`; third-party packages add theirs through the
entry-point groups `symrl.tasks` and `symrl.agents`; unpackaged plugin modules load when named
in the environment variable SYMRL_PLUGINS (comma-separated module names on sys.path), which
also reaches sweep workers.
"""

from __future__ import annotations

import importlib
import os
import pkgutil
from dataclasses import dataclass
from importlib.metadata import entry_points
from typing import Any, Callable

from symrl.errors import SpecError
from symrl.naming import closest


@dataclass(frozen=True)
class Plugin:
    name: str
    config: type          # a frozen dataclass; its fields are the spec's `params`
    factory: Callable[..., Any]
    doc: str = ""
    observation: str = "pomdp"   # agents only: "state" for agents that see the privileged state


_TASKS: dict[str, Plugin] = {}
_AGENTS: dict[str, Plugin] = {}
_BROKEN: dict[str, str] = {}   # plugin module → why it failed to import
_LOADED = False


def register_task(name: str, config: type, factory: Callable[[Any], Any], doc: str = "") -> None:
    """factory(config) -> symrl.api.Task."""
    _TASKS[name] = Plugin(name, config, factory, doc)


def register_agent(name: str, config: type, factory: Callable[[Any, Any], Any],
                   doc: str = "", observation: str = "pomdp") -> None:
    """factory(config, spaces: symrl.api.Spaces) -> symrl.api.Agent.

    observation: "pomdp" (the task's observation, acted on by the group) or "state" (the
    privileged state, e.g. SAC-State; the runner then passes the trivial group).
    """
    if observation not in ("pomdp", "state"):
        raise ValueError(f"register_agent({name!r}): observation must be 'pomdp' or 'state'")
    _AGENTS[name] = Plugin(name, config, factory, doc, observation)


def _load_plugins() -> None:
    global _LOADED
    if _LOADED:
        return
    _LOADED = True
    for package in ("symrl.tasks", "symrl.agents"):
        pkg = importlib.import_module(package)
        modules = [(f"{package}.{info.name}", importlib.import_module)
                   for info in pkgutil.iter_modules(pkg.__path__)]
        modules += [(ep.value, lambda _, ep=ep: ep.load()) for ep in entry_points(group=package)]
        if package == "symrl.tasks":
            extra = os.environ.get("SYMRL_PLUGINS", "")
            modules += [(m.strip(), importlib.import_module) for m in extra.split(",") if m.strip()]
        for name, load in modules:
            try:
                load(name)
            except Exception as exc:  # one broken plugin must not hide the others
                _BROKEN[name] = f"{type(exc).__name__}: {exc}"


def tasks() -> dict[str, Plugin]:
    _load_plugins()
    return dict(_TASKS)


def agents() -> dict[str, Plugin]:
    _load_plugins()
    return dict(_AGENTS)


def get_task(name: str, where: str = "task.name") -> Plugin:
    return _get(tasks(), name, where, "task")


def get_agent(name: str, where: str = "agent.name") -> Plugin:
    return _get(agents(), name, where, "agent")


def _get(table: dict[str, Plugin], name: str, where: str, what: str) -> Plugin:
    if name not in table:
        broken = "".join(f"; plugin {m} failed to import ({why})" for m, why in _BROKEN.items())
        raise SpecError(f"{where}: unknown {what} {name!r}{closest(name, table)} "
                        f"(expected one of {', '.join(sorted(table)) or 'none registered'}){broken}")
    return table[name]
