"""Seconds to prove a group exactly, on one core: plane groups up to MAX_ORDER, and the generic route.

Each group is built as `load_group` builds it, without its cache (`load_group.__wrapped__`), with
sympy's cache cleared first so that no group profits from the one before.  CPU seconds are the
proving thread's own (what the 10 s deadline counts); wall seconds also show how busy the machine was.

`--specs` times instead what `symrl run` proves at start-up, on every shipped spec: its group a
symmetry of its task (`symrl.check.prove_symmetry`), after the task is built, each spec from cold
caches.  It adds a section to the file, which a rerun of the group table keeps.

    python benchmarks/group_proof_speed.py [--specs] [--out benchmarks/results/group_proof_speed.md] [--note TEXT]
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import shlex
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Callable

import report
import sympy as sp

from symrl.check import prove_symmetry
from symrl.machine.cores import pin_to_one_core
from symrl.groups import FiniteGroup, load_group
from symrl.spec import Spec, build_task, load_spec, shipped_spec_dir

NAMES = ("C8", "C24", "C32", "C64", "C97", "C128", "C256", "C512", "C1024",
         "D8", "D24", "D64", "D512", "FxyR4", "FxyR6", "D4z")
SEVENTH_AND_ELEVENTH = """name: pi7_pi11
description: rotations by pi/7 and pi/11, which generate C154
generators:
  - [[cos(pi/7), -sin(pi/7)], [sin(pi/7), cos(pi/7)]]
  - [[cos(pi/11), -sin(pi/11)], [sin(pi/11), cos(pi/11)]]
"""

TITLE = "Exact group proofs: seconds per group (one core)"
# Reported in the issue, before the plane route (one core): no answer within 60 s is ">60".
OLD_SECONDS = {"C24": "1", "C32": "59", "C97": ">60", "C1024": ">60", "D64": ">60",
               "pi7_pi11.yaml": ">60"}


def timed(work: Callable[[], Any]) -> tuple[Any, float, float]:
    """work()'s result, its CPU seconds (this thread's) and its wall seconds."""
    cpu, wall = time.thread_time(), time.perf_counter()
    result = work()
    return result, time.thread_time() - cpu, time.perf_counter() - wall


def prove(name_or_path: str) -> tuple[FiniteGroup, float, float]:
    """The group, its CPU seconds and its wall seconds, from a cold sympy cache."""
    sp.core.cache.clear_cache()
    return timed(lambda: load_group.__wrapped__(name_or_path))


def setting(note: str) -> list[str]:
    """Command, date, machine and versions: what a sitting's numbers belong to."""
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    return [f"Command: `{shlex.join(['python', *sys.argv])}`  ",
            f"Date: {datetime.date.today().isoformat()}  ",
            f"Machine: {report.cpu_model()}, {os.cpu_count()} cores, pinned to one; load average {load} at the "
            f"start{'; ' + note if note else ''}  ",
            f"Python {platform.python_version()}, sympy {sp.__version__}  "]


def header(note: str) -> list[str]:
    return [f"# {TITLE}", "", *setting(note),
            "CPU s: the proving thread's CPU time (what the 10 s deadline counts); wall s: elapsed "
            "time, inflated by whatever else runs.  Old: the times reported in the issue before "
            "the plane route, not re-measured (C24 1 s, C32 59 s; C97, C1024, D64 and the "
            "π/7 + π/11 file no answer within 60 s).", "",
            "| group | order | abelian | CPU s | wall s | old s |", "|---|---|---|---|---|---|"]


def prove_spec(path: Path) -> tuple[Spec, float, float, float]:
    """A shipped spec, its task build's CPU seconds, then its start-up proof's CPU and wall
    seconds, as a fresh `symrl run` meets them: no group loaded, sympy's cache empty."""
    load_group.cache_clear()
    sp.core.cache.clear_cache()
    spec = load_spec(str(path))
    task, build_cpu, _ = timed(lambda: build_task(spec))
    _, cpu, wall = timed(lambda: prove_symmetry(spec, task))
    return spec, build_cpu, cpu, wall


def spec_lines(note: str) -> list[str]:
    lines = [*setting(note),
             "What `symrl run`, `symrl sweep` and the runner prove before training "
             "(`symrl.check.prove_symmetry`), each spec from cold caches. Build: building the task "
             "(paid before, with or without the proof); proof: the proof alone.", "",
             "| spec | group | order | build CPU s | proof CPU s | proof wall s |",
             "|---|---|---|---|---|---|"]
    slowest = (0.0, "")
    for path in sorted(shipped_spec_dir().glob("*.yaml")):
        spec, build_cpu, cpu, wall = prove_spec(path)
        lines.append(f"| {path.stem} | {spec.group.name} | {spec.group.order} | {build_cpu:.2f} | "
                     f"{cpu:.2f} | {wall:.2f} |")
        print(lines[-1], flush=True)
        slowest = max(slowest, (cpu, path.stem))
    return [*lines, "", f"Slowest proof: {slowest[1]}, {slowest[0]:.2f} CPU s."]


def kept_sections(path: str) -> list[str]:
    """The file's `## ` sections (the `--specs` sittings), which rewriting the group table keeps."""
    old = Path(path).read_text().splitlines() if Path(path).exists() else []
    first = next((i for i, line in enumerate(old) if line.startswith("## ")), len(old))
    return ["", *old[first:]] if first < len(old) else []


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="benchmarks/results/group_proof_speed.md")
    parser.add_argument("--note", default="", help="what else the machine runs, for the header")
    parser.add_argument("--specs", action="store_true",
                        help="time the start-up proof of every shipped spec instead of the groups")
    args = parser.parse_args()
    pin_to_one_core()
    if args.specs:
        report.add_section(args.out, TITLE, f"Start-up proof per shipped spec: {report.cpu_model()}, "
                           f"{datetime.date.today().isoformat()}", spec_lines(args.note))
        return
    rows = header(args.note)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "pi7_pi11.yaml"
        path.write_text(SEVENTH_AND_ELEVENTH)
        for label, name in [(n, n) for n in NAMES] + [(path.name, str(path))]:
            group, cpu, wall = prove(name)
            rows.append(f"| {label} | {group.order} | {'yes' if group.is_abelian else 'no'} | "
                        f"{cpu:.2f} | {wall:.2f} | {OLD_SECONDS.get(label, '')} |")
            print(rows[-1], flush=True)
    report.write(args.out, [*rows, *kept_sections(args.out)])


if __name__ == "__main__":
    main()
