"""No import runs back up the layers: cli → runner → agents, tasks → core.

Read from the source with `ast`, so a lazy import inside a function counts too.  Agents and
tasks are siblings: neither imports the other, and the core imports neither (the registry finds
them by name at run time).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = {"symrl": ROOT / "symrl", "symrl.tasks": ROOT / "tasks", "symrl.agents": ROOT / "agents"}
CLI = {"symrl.cli", "symrl.marked_tables"}          # marked tables run `symrl table` commands
RUNNER = {"symrl.runner", "symrl.sweep", "symrl.policy"}


def modules() -> dict[str, Path]:
    found = {}
    for prefix, folder in FOLDERS.items():
        for path in folder.rglob("*.py"):
            parts = [p for p in path.relative_to(folder).with_suffix("").parts if p != "__init__"]
            found[".".join([prefix, *parts])] = path
    return found


def layer(module: str) -> str:
    if module in CLI:
        return "cli"
    if module in RUNNER:
        return "runner"
    for kind in ("agents", "tasks"):
        if module == f"symrl.{kind}" or module.startswith(f"symrl.{kind}."):
            return kind
    return "core"


ALLOWED = {"core": {"core"}, "tasks": {"core", "tasks"}, "agents": {"core", "agents"},
           "runner": {"core", "tasks", "agents", "runner"}, "cli": {"core", "tasks", "agents", "runner", "cli"}}


def imported(path: Path, known: dict[str, Path]) -> set[str]:
    """The symrl modules that a file imports, `from symrl.x import y` naming y when y is one."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("symrl"):
            names.add(node.module)
            names |= {f"{node.module}.{a.name}" for a in node.names if f"{node.module}.{a.name}" in known}
        elif isinstance(node, ast.Import):
            names |= {a.name for a in node.names if a.name.startswith("symrl")}
    return names - {"symrl"}


KNOWN = modules()


@pytest.mark.parametrize("module", sorted(KNOWN))
def test_no_import_runs_back_up_the_layers(module):
    own = layer(module)
    upward = sorted(name for name in imported(KNOWN[module], KNOWN) if layer(name) not in ALLOWED[own])
    assert not upward, f"{module} ({own}) imports {upward} ({[layer(n) for n in upward]})"


def test_the_walk_sees_every_layer():
    assert {layer(m) for m in KNOWN} == set(ALLOWED)


def test_a_core_module_importing_the_runner_would_be_caught(tmp_path):
    lazy = tmp_path / "lazy.py"
    lazy.write_text("def f():\n    from symrl.runner import build\n    from symrl.tasks import peg_in_hole\n")
    names = imported(lazy, KNOWN)
    assert {layer(n) for n in names} == {"runner", "tasks"}
    assert not {layer(n) for n in names} <= ALLOWED["core"]
