"""Seconds to prove a group exactly, on one core: plane groups up to MAX_ORDER, and the generic route.

Each group is built as `load_group` builds it, without its cache (`load_group.__wrapped__`), with
sympy's cache cleared first so that no group profits from the one before.  CPU seconds are the
proving thread's own (what the 10 s deadline counts); wall seconds also show how busy the machine was.

    python benchmarks/group_proof_speed.py [--out benchmarks/results/group_proof_speed.md] [--note TEXT]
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

import report
import sympy as sp

from symrl.cores import pin_to_one_core
from symrl.groups import FiniteGroup, load_group

NAMES = ("C8", "C24", "C32", "C64", "C97", "C128", "C256", "C512", "C1024",
         "D8", "D24", "D64", "D512", "FxyR4", "FxyR6", "D4z")
SEVENTH_AND_ELEVENTH = """name: pi7_pi11
description: rotations by pi/7 and pi/11, which generate C154
generators:
  - [[cos(pi/7), -sin(pi/7)], [sin(pi/7), cos(pi/7)]]
  - [[cos(pi/11), -sin(pi/11)], [sin(pi/11), cos(pi/11)]]
"""
# Reported in the issue, before the plane route (one core): no answer within 60 s is ">60".
OLD_SECONDS = {"C24": "1", "C32": "59", "C97": ">60", "C1024": ">60", "D64": ">60",
               "pi7_pi11.yaml": ">60"}


def prove(name_or_path: str) -> tuple[FiniteGroup, float, float]:
    """The group, its CPU seconds and its wall seconds, from a cold sympy cache."""
    sp.core.cache.clear_cache()
    cpu, wall = time.thread_time(), time.perf_counter()
    group = load_group.__wrapped__(name_or_path)
    return group, time.thread_time() - cpu, time.perf_counter() - wall


def header(note: str) -> list[str]:
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    return ["# Exact group proofs: seconds per group (one core)", "",
            f"Command: `{shlex.join(['python', *sys.argv])}`  ",
            f"Date: {datetime.date.today().isoformat()}  ",
            f"Machine: {report.cpu_model()}, {os.cpu_count()} cores, pinned to one; load average {load} at the "
            f"start{'; ' + note if note else ''}  ",
            f"Python {platform.python_version()}, sympy {sp.__version__}  ",
            "CPU s: the proving thread's CPU time (what the 10 s deadline counts); wall s: elapsed "
            "time, inflated by whatever else runs.  Old: the times reported in the issue before "
            "the plane route, not re-measured (C24 1 s, C32 59 s; C97, C1024, D64 and the "
            "π/7 + π/11 file no answer within 60 s).", "",
            "| group | order | abelian | CPU s | wall s | old s |", "|---|---|---|---|---|---|"]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="benchmarks/results/group_proof_speed.md")
    parser.add_argument("--note", default="", help="what else the machine runs, for the header")
    args = parser.parse_args()
    pin_to_one_core()
    rows = header(args.note)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "pi7_pi11.yaml"
        path.write_text(SEVENTH_AND_ELEVENTH)
        for label, name in [(n, n) for n in NAMES] + [(path.name, str(path))]:
            group, cpu, wall = prove(name)
            rows.append(f"| {label} | {group.order} | {'yes' if group.is_abelian else 'no'} | "
                        f"{cpu:.2f} | {wall:.2f} | {OLD_SECONDS.get(label, '')} |")
            print(rows[-1], flush=True)
    report.write(args.out, rows)


if __name__ == "__main__":
    main()
