"""Run directories: runs/<spec>/<agent>/seed<k>/ with the resolved spec, metrics and checkpoints.

A finished run is committed to a results folder as three flat files named by one stem,
<stem>.csv, <stem>_spec.yaml and <stem>_demos.json (`export`).  Reading a run takes either form,
so tables and plots can be drawn again from committed results alone.
"""

from __future__ import annotations

import csv
import importlib.metadata
import io
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any, Sequence

import yaml

from symrl import atomic_file
from symrl.errors import DataError
from symrl.spec import Spec, portable_source, spec_from_data

SPEC_FILE, METRICS_FILE, CHECKPOINT_FILE, POLICY_FILE, DEMO_STATS_FILE = (
    "spec.yaml", "metrics.csv", "checkpoint.npz", "policy.npz", "demos.json")
EXPORTED_SUFFIXES = {SPEC_FILE: "_spec.yaml", METRICS_FILE: ".csv", DEMO_STATS_FILE: "_demos.json"}
# Older symrl pickled these; a pickle can run code on load, so such directories are refused.
LEGACY_PICKLES = ("checkpoint.pkl", "policy.pkl")
BUDGET_FIELD = "train.env_steps"
# metrics.csv starts with these, in this order, then the training metrics A→Z: a fixed order,
# because a row restored from a checkpoint comes back with its keys sorted.
LEADING_COLUMNS = ("env_steps", "updates", "episodes", "success_rate", "mean_length", "mean_return",
                   "eval_diverged", "diverged_episodes", "eval_impossible", "impossible_episodes",
                   "wall_time_s", "estimated_wall_time_s")
_PACKAGES = ("symrl", "jax", "jaxlib", "dm-haiku", "optax", "distrax", "dm-control", "mujoco",
             "sympy", "numpy")


def run_dir_for(spec: Spec, root: str | Path = "runs") -> Path:
    return Path(root) / spec.name / spec.agent.name / f"seed{spec.train.seed}"


def provenance() -> dict[str, Any]:
    """Package versions, the git revision and whether tracked files differ from it (both None
    outside a git checkout), so a result can be traced to its code."""
    versions = {}
    for name in _PACKAGES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    status = _git("status", "--porcelain", "--untracked-files=no")
    return {"versions": versions, "git_revision": _git("rev-parse", "HEAD"),
            "git_uncommitted": None if status is None else status != ""}


def _git(*args: str) -> str | None:
    """A git command's output in symrl's own checkout (None outside one)."""
    try:
        done = subprocess.run(["git", *args], capture_output=True, text=True,
                              cwd=Path(__file__).parent, timeout=5)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def prepare(run_dir: Path, spec: Spec) -> bool:
    """Create the run dir or accept an existing one made by the same spec; True if it resumes.

    A directory made by a different spec is refused, never overwritten.  The one change accepted
    is a larger `train.env_steps`: training only stops later, so a run extended from N to M steps
    ends where a fresh M-step run would when N is a multiple of `eval_every` (otherwise it keeps
    its extra evaluation at N).  `budget_history` keeps each old budget and the code revision
    that extended it.
    """
    refuse_legacy(run_dir)
    spec_path = run_dir / SPEC_FILE
    resolved = spec.resolved()
    if spec_path.exists():
        try:
            record = yaml.safe_load(spec_path.read_text())
            stored = record["spec"]
        except (yaml.YAMLError, KeyError, TypeError):
            raise DataError(f"{spec_path}: unreadable run spec; refusing to overwrite {run_dir}") from None
        diff = _new_fields_at_default(stored, resolved, sorted(_diff(stored, resolved)), spec)
        if diff == [BUDGET_FIELD] and budget(resolved) > budget(stored):
            extension = {"env_steps": budget(stored), "extended_by": provenance()["git_revision"]}
            record["budget_history"] = [*record.get("budget_history", []), extension]
            record["spec"] = resolved
            atomic_file.write_text(spec_path, yaml.safe_dump(record, sort_keys=False))
        elif diff:
            grow = " (a budget may only grow)" if diff == [BUDGET_FIELD] else ""
            raise DataError(f"{run_dir}: made by a different spec (differs at {', '.join(diff[:3])}){grow}; "
                            "use another --run-dir or remove it")
        return (run_dir / CHECKPOINT_FILE).exists()
    run_dir.mkdir(parents=True, exist_ok=True)
    atomic_file.write_text(spec_path, yaml.safe_dump(
        {"spec": resolved, "source": portable_source(spec.source), **provenance()}, sort_keys=False))
    return False


def _new_fields_at_default(stored: dict, resolved: dict, diff: list[str], spec: Spec) -> list[str]:
    """The differences left once keys that a newer symrl added (absent from the stored spec) and
    that hold their default are forgiven: a new option must not orphan every existing run."""
    added = [key for key in diff if _lookup(stored, key) is _ABSENT]
    if not added:
        return diff
    bare = {"task": {"name": spec.task.name}, "group": spec.group_decl, "agent": {"name": spec.agent.name}}
    defaults = spec_from_data(bare, spec.source).resolved()
    return [key for key in diff if key not in added or _lookup(resolved, key) != _lookup(defaults, key)]


_ABSENT = object()


def _lookup(tree: Any, dotted: str) -> Any:
    for part in dotted.split("."):
        if not isinstance(tree, dict) or part not in tree:
            return _ABSENT
        tree = tree[part]
    return tree


def refuse_legacy(run_dir: Path) -> None:
    """A one-line refusal for run directories that an older symrl wrote with pickle."""
    found = [name for name in LEGACY_PICKLES if (Path(run_dir) / name).exists()]
    if found:
        raise DataError(f"{run_dir}: {found[0]} was written by an older symrl as a pickle, which "
                        "can run code when read; symrl reads only .npz checkpoints, so retrain "
                        "into a new run directory")


def budget(resolved: dict[str, Any]) -> int:
    """The env-step budget (BUDGET_FIELD) of a resolved spec."""
    section, key = BUDGET_FIELD.split(".")
    return resolved[section][key]


def run_file(run: Path, name: str) -> Path:
    """The file `name` (SPEC_FILE, METRICS_FILE or DEMO_STATS_FILE) of a run directory, or of a
    run exported as flat files, given by their stem."""
    run = Path(run)
    if run.is_dir():
        return run / name
    return run.parent / f"{run.name}{EXPORTED_SUFFIXES[name]}"


def exported_stem(path: Path) -> Path | None:
    """The stem of an exported run that `path` names (its stem, or any of its files: the CSV a
    user sees first, the spec, the demonstrations' statistics), else None."""
    path = Path(path)
    suffix = next((s for s in EXPORTED_SUFFIXES.values() if path.name.endswith(s)), "")
    stem = path.parent / path.name[:len(path.name) - len(suffix)]
    return stem if not stem.is_dir() and run_file(stem, SPEC_FILE).is_file() else None


def export(run_dir: Path, out_dir: Path, prefix: str) -> Path:
    """Copy a finished run's spec, metrics and demo statistics into `out_dir` as
    <prefix>_<agent>_seed<k>{.csv,_spec.yaml,_demos.json}; returns the stem."""
    if not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.-]*", prefix):
        raise DataError(f"--prefix {prefix!r}: expected a file-name part (letters, digits, _ . -)")
    if Path(out_dir).exists() and not Path(out_dir).is_dir():
        raise DataError(f"--to {out_dir}: exists and is not a folder")
    record, rows = read_spec(run_dir), read_metrics(run_dir)
    steps, total = rows[-1]["env_steps"], budget(record["spec"])
    if steps < total:
        raise DataError(f"{run_dir}: unfinished ({steps:,.0f} of {total:,} env steps); "
                        "export finished runs only")
    spec = record["spec"]
    stem = Path(out_dir) / f"{prefix}_{spec['agent']['name']}_seed{spec['train']['seed']}"
    stem.parent.mkdir(parents=True, exist_ok=True)
    for name in EXPORTED_SUFFIXES:
        if run_file(run_dir, name).exists():
            shutil.copyfile(run_file(run_dir, name), run_file(stem, name))
    return stem


def read_spec(run_dir: Path) -> dict[str, Any]:
    path = run_file(run_dir, SPEC_FILE)
    if not path.exists():
        raise DataError(f"{run_dir}: not a run directory (no {SPEC_FILE})")
    return yaml.safe_load(path.read_text())


def _diff(a: Any, b: Any, prefix: str = "") -> list[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in set(a) | set(b):
            out += _diff(a.get(k), b.get(k), f"{prefix}.{k}" if prefix else str(k))
        return out
    return [] if a == b else [prefix or "<root>"]


def write_metrics(run_dir: Path, rows: Sequence[dict[str, Any]]) -> None:
    """Rewrite metrics.csv from the evaluation history (so a resumed run has no duplicates)."""
    if not rows:
        return
    present = {k for row in rows for k in row}
    fields = [k for k in LEADING_COLUMNS if k in present] + sorted(present - set(LEADING_COLUMNS))
    table = io.StringIO()
    writer = csv.DictWriter(table, fieldnames=fields)
    writer.writeheader()
    writer.writerows(rows)
    atomic_file.write_text(run_dir / METRICS_FILE, table.getvalue())


def read_metrics(run_dir: Path) -> list[dict[str, float]]:
    path = run_file(run_dir, METRICS_FILE)
    if not path.exists():
        raise DataError(f"{run_dir}: no {METRICS_FILE} (has the run evaluated yet?)")
    with open(path, newline="") as f:
        return [{k: _number(v) for k, v in row.items()} for row in csv.DictReader(f)]


def _number(text: str) -> Any:
    try:
        return float(text)
    except ValueError:
        return text
