"""Experiment specs: YAML with sections task, group, agent, train, eval and an optional profile.

`load_spec` reads a file with `yaml.safe_load`, applies the profile and `--set` overrides, and
validates everything into frozen objects; any problem is a SpecError naming the file, the dotted
key and what was expected.
"""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Sequence

import yaml

from symrl import registry
from symrl.config import build, to_plain
from symrl.errors import GroupError, SpecError
from symrl.groups import FiniteGroup, group_from_mapping, load_group
from symrl.machine.cpu_limit import cpu_limit
from symrl.naming import closest
from symrl.profiles import PROFILES, Cap

SECTIONS = ("task", "group", "agent", "train", "eval", "profile", "description")


# Sanity caps: the paper's runs are 10^5 steps; 10^9 steps would take years on one machine.
MAX_ENV_STEPS = 100_000_000
_STEPS_WHY = "a cap: 1,000 times the paper's budget, months of updates on one machine"
_DEMOS_WHY = "a cap: the paper uses 100-200 demonstrations"


@dataclass(frozen=True)
class TrainConfig:
    """The training protocol (paper defaults).  Demo steps do not count toward env_steps."""

    seed: int = field(default=0, metadata={"min": 0})
    env_steps: int = field(default=100_000, metadata={"min": 1, "max": MAX_ENV_STEPS, "why": _STEPS_WHY})
    demos: int = field(default=100, metadata={"min": 0, "max": 100_000, "why": _DEMOS_WHY})
    demo_dir: str | None = None
    warmup_steps: int = field(default=0, metadata={"min": 0, "max": MAX_ENV_STEPS, "why": _STEPS_WHY})
    updates_per_step: float = field(default=1.0, metadata={"gt": 0.0, "max": 1000.0})
    eval_every: int = field(default=1000, metadata={"min": 1, "max": MAX_ENV_STEPS, "why": _STEPS_WHY})
    checkpoint_every: int = field(default=1000, metadata={"min": 1, "max": MAX_ENV_STEPS,
                                                          "why": _STEPS_WHY})
    buffer_episodes: int = field(default=2000, metadata={"min": 1, "max": 100_000, "why": (
        "the replay buffer is allocated whole: 100,000 episodes of 200 steps are about 1 GB")})
    explore_deterministic: bool = False


@dataclass(frozen=True)
class EvalConfig:
    episodes: int = field(default=10, metadata={"min": 1, "max": 10_000, "why": (
        "10,000 episodes already measure a success rate to ±1 %")})
    seed_offset: int = field(default=10_000, metadata={"min": 1})


@dataclass(frozen=True)
class PluginSection:
    name: str
    params: Any


@dataclass(frozen=True)
class Spec:
    """A fully resolved experiment: every name looked up, every value validated."""

    source: str
    name: str
    task: PluginSection
    group: FiniteGroup
    group_decl: Any
    agent: PluginSection
    train: TrainConfig
    eval: EvalConfig
    profile: str
    description: str = ""

    def resolved(self) -> dict[str, Any]:
        """The plain-data form written to a run directory (and compared on resume)."""
        return {"task": {"name": self.task.name, "params": to_plain(self.task.params)},
                "group": self.group_decl,
                "agent": {"name": self.agent.name, "params": to_plain(self.agent.params)},
                "train": to_plain(self.train), "eval": to_plain(self.eval),
                "profile": self.profile}

    def replace(self, **changes: Any) -> "Spec":
        return dataclasses.replace(self, **changes)


def shipped_spec_dir() -> Path:
    return Path(str(resources.files("symrl.spec_files")))


def portable_source(source: str) -> str:
    """A spec's path as a run directory records it: a shipped spec as `specs/<name>.yaml`, so
    that no machine's install path ends up in shared results."""
    path = Path(source)
    return f"specs/{path.name}" if path.parent.resolve() == shipped_spec_dir().resolve() else source


def find_spec_file(name_or_path: str) -> Path:
    """A path as given, or the name of a shipped spec ('square_FxyR4')."""
    path = Path(name_or_path)
    if path.exists():
        return path
    shipped = shipped_spec_dir()
    candidate = shipped / (path.name if path.suffix else f"{path.name}.yaml")
    if candidate.exists():
        return candidate
    names = sorted(p.stem for p in shipped.glob("*.yaml"))
    raise SpecError(f"{name_or_path}: no such spec file{closest(path.stem, names)} "
                    f"(shipped: {', '.join(names)})")


def load_spec(name_or_path: str, overrides: Sequence[str] = (), profile: str | None = None,
              agent: str | None = None) -> Spec:
    """Read, override and validate a spec.  overrides: 'dotted.key=value' strings (YAML values).

    A run's record (a run directory's spec.yaml, or a results folder's <stem>_spec.yaml) is a
    spec too, the one that reruns that run (`spec_from_record`).
    """
    path = find_spec_file(name_or_path)
    source = str(path)
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise SpecError(f"{source}: not valid YAML ({str(exc).splitlines()[0]})") from None
    if is_record(data):
        return spec_from_record(data, source, overrides, profile, agent)
    return spec_from_data(data, source, overrides, profile, agent, name=path.stem)


def is_record(data: Any) -> bool:
    """Whether YAML data is a run's record ({spec: resolved spec, source, versions, ...}) rather
    than a spec, which has a `task` section and no `spec`."""
    return isinstance(data, dict) and "spec" in data and "task" not in data


def spec_from_record(record: dict[str, Any], source: str, overrides: Sequence[str] = (),
                     profile: str | None = None, agent: str | None = None) -> Spec:
    """The spec that reruns a recorded run: its resolved spec as recorded, named after the spec
    file that made it, so that it runs into the same runs/<spec>/<agent>/seed<k>/.  The recorded
    profile is a label, not applied again: it was applied when the run was made, and a profile's
    values change over time (`cpu` gained LayerNorm).  A `profile` given here is applied."""
    name = Path(str(record.get("source") or source)).stem
    return spec_from_data(record["spec"], source, overrides, profile, agent, name=name,
                          resolved=True)


def spec_from_data(data: Any, source: str, overrides: Sequence[str] = (),
                   profile: str | None = None, agent: str | None = None,
                   name: str = "spec", resolved: bool = False) -> Spec:
    """Validate spec data; `resolved`: the data is a resolved spec, whose recorded profile is
    applied already (`spec_from_record`)."""
    if not isinstance(data, dict):
        raise SpecError(f"{source}: expected a mapping with sections {', '.join(SECTIONS[:5])}")
    data = copy.deepcopy(data)
    for key in data:
        if key not in SECTIONS:
            raise SpecError(f"{source}: {key}: unknown section{closest(str(key), SECTIONS)} "
                            f"(expected one of {', '.join(SECTIONS)})")
    for key in ("task", "group", "agent"):
        if key not in data:
            raise SpecError(f"{source}: {key}: missing section")
    if agent is not None:
        data["agent"] = {"name": agent}
    profile_name = profile or data.get("profile") or "paper"
    if not isinstance(profile_name, str) or profile_name not in PROFILES:
        raise SpecError(f"{source}: profile: unknown profile {profile_name!r}"
                        f"{closest(str(profile_name), PROFILES)} (expected one of {', '.join(PROFILES)})")
    data["profile"] = profile_name
    if not isinstance(data.get("description", ""), str):
        raise SpecError(f"{source}: description: expected a string, got "
                        f"{type(data['description']).__name__} {data['description']!r}")

    parsed = [_parse_override(item) for item in overrides]
    probe = copy.deepcopy(data)
    for dotted, value in parsed:  # --set may rename the plugins: look them up after it
        _set(probe, dotted, value, source)
    task_plugin = _plugin(probe, "task", source, registry.get_task)
    agent_plugin = _plugin(probe, "agent", source, registry.get_agent)
    for dotted, value in (PROFILES[profile_name] if profile or not resolved else {}).items():
        if dotted.startswith("agent.params.") and not _has_field(agent_plugin.config, dotted[13:]):
            continue
        if isinstance(value, Cap):
            value = min(value.limit, _current(data, dotted, agent_plugin))
        _set(data, dotted, value, source)
    for dotted, value in parsed:
        _set(data, dotted, value, source)
    frozen_over = frozenset(dotted for dotted, _ in parsed)

    def section(key: str, cls: type) -> Any:
        return build(cls, data.get(key), key, source, frozen_over)

    task_params = _params(data, "task", task_plugin.config, source, frozen_over)
    agent_params = _params(data, "agent", agent_plugin.config, source, frozen_over)
    group, decl = resolve_group(data["group"], source)
    return Spec(source=source, name=name, task=PluginSection(task_plugin.name, task_params),
                group=group, group_decl=decl,
                agent=PluginSection(agent_plugin.name, agent_params),
                train=section("train", TrainConfig), eval=section("eval", EvalConfig),
                profile=profile_name, description=str(data.get("description", "")))


TASK_BUILD_SECONDS = 60.0     # a shipped part builds in under 5 s


def build_task(spec: Spec) -> Any:
    """The spec's task object.  A task checks what its config alone cannot (an outline that
    crosses itself, a plate too small for the hole); its errors then get the file and the key."""
    too_slow = lambda: SpecError(f"{spec.source}: task: building it took more than "
                                 f"{TASK_BUILD_SECONDS:g} s of CPU time (an exact outline too costly "
                                 "to construct; simplify its expressions)")
    try:
        with cpu_limit(TASK_BUILD_SECONDS, too_slow):
            return registry.get_task(spec.task.name).factory(spec.task.params)
    except SpecError as exc:
        raise SpecError(_located(str(exc), spec.source, "task")) from None


def _located(message: str, source: str, section: str) -> str:
    """A plugin's or a group's error with the file and the section in front, unless it names
    the file already; `params.x` keys become `section.params.x`."""
    if message.startswith(source):
        return message
    return f"{source}: {section}{'.' if message.startswith('params.') else ': '}{message}"


def resolve_group(decl: Any, source: str) -> tuple[FiniteGroup, Any]:
    """A group named ('FxyR4', 'Fxy*R4', 'D4', a .yaml path) or written inline {name, generators}."""
    try:
        if isinstance(decl, str):
            return load_group(decl), decl
        if isinstance(decl, dict):
            return group_from_mapping(decl, f"{source}: group"), decl
    except GroupError as exc:
        raise SpecError(_located(str(exc), source, "group")) from None
    raise SpecError(f"{source}: group: expected a group name or a mapping with name and generators, "
                    f"got {decl!r}")


def _plugin(data: dict, key: str, source: str, lookup: Any) -> registry.Plugin:
    section = data[key]
    if not isinstance(section, dict) or not isinstance(section.get("name"), str):
        raise SpecError(f"{source}: {key}.name: expected the {key} plugin's name")
    extra = sorted(set(section) - {"name", "params"})
    if extra:
        raise SpecError(f"{source}: {key}.{extra[0]}: unknown key (expected name, params)")
    try:
        return lookup(section["name"], f"{key}.name")
    except SpecError as exc:
        raise SpecError(f"{source}: {exc}") from None


def _params(data: dict, key: str, cls: type, source: str, overridden: frozenset[str]) -> Any:
    return build(cls, data[key].get("params"), f"{key}.params", source, overridden)


def _parse_override(item: str) -> tuple[str, Any]:
    dotted, sep, text = item.partition("=")
    if not sep or not dotted:
        raise SpecError(f"--set {item}: expected KEY=VALUE with a dotted key, e.g. train.env_steps=2000")
    try:
        return dotted, yaml.safe_load(text)
    except yaml.YAMLError:
        raise SpecError(f"--set {item}: the value is not valid YAML") from None


def _current(data: dict, dotted: str, agent_plugin: registry.Plugin) -> Any:
    """The value a dotted key has now: from the spec data, else the dataclass default."""
    node: Any = data
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            break
        node = node[part]
    else:
        return node
    section, *rest = dotted.split(".")
    cls = {"train": TrainConfig, "eval": EvalConfig, "agent": agent_plugin.config}[section]
    name = rest[-1]
    return next(f.default for f in dataclasses.fields(cls) if f.name == name)


def _has_field(cls: type, dotted: str) -> bool:
    return any(f.name == dotted for f in dataclasses.fields(cls))


def _set(data: dict, dotted: str, value: Any, source: str) -> None:
    parts = dotted.split(".")
    if parts[0] not in SECTIONS:
        raise SpecError(f"{source}: {dotted}: unknown section{closest(parts[0], SECTIONS)} "
                        f"(expected one of {', '.join(SECTIONS)})")
    node = data
    for i, part in enumerate(parts[:-1]):
        child = node.get(part)
        if child is None:
            child = node[part] = {}
        if not isinstance(child, dict):
            raise SpecError(f"{source}: {'.'.join(parts[:i + 1])}: is not a mapping, cannot set {dotted}")
        node = child
    node[parts[-1]] = value
