"""Where a run's wall time goes, per 1,000 phase-2 env steps: updates, acting, simulation,
evaluation, checkpointing (from the `time/<part>_s` columns every run writes to metrics.csv).

    python benchmarks/run_profile.py RUN_DIR                     # a run that exists
    python benchmarks/run_profile.py --spec square_FxyR4 --agent rsac_aug_aux --env-steps 3000 \
        [--set key=value ...]                                  # a short fresh cpu-profile run

Phase 1 and the demonstrations are reported once, as totals.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from symrl import rundir
from symrl.errors import SymrlError
from symrl.runner import Runner
from symrl.spec import load_spec

PARTS = ("updates", "acting", "simulation", "evaluation", "checkpointing")


def profile_table(run_dir: Path) -> list[str]:
    rows = rundir.read_metrics(run_dir)
    if not any(k.startswith("time/") for k in rows[-1]):
        raise SystemExit(f"{run_dir}: its metrics.csv has no time/ columns (written by an older symrl)")
    first, last = rows[0], rows[-1]
    steps = last["env_steps"] - first["env_steps"]
    per_k = {p: (_seconds(last, p) - _seconds(first, p)) * 1000 / steps for p in PARTS}
    total = (last["wall_time_s"] - first["wall_time_s"]) * 1000 / steps
    # the wall clock's share that no stopwatch saw: a check on the split itself
    per_k["not in a part"] = total - sum(per_k.values())
    lines = [f"{run_dir}: {first['env_steps']:.0f} → {last['env_steps']:.0f} env steps, "
             f"{last['updates']:.0f} updates", "",
             "| part | s per 1,000 env steps | share |", "|---|---:|---:|"]
    lines += [f"| {p} | {v:.1f} | {v / total:.0%} |" for p, v in per_k.items()]
    lines += [f"| wall time | {total:.1f} | |", "",
              f"once: phase 1 {_seconds(first, 'phase1'):.0f} s, demonstrations "
              f"{_seconds(first, 'demos'):.0f} s"]
    return lines


def _seconds(row: dict, part: str) -> float:
    """A time/ cell; empty (0 s) in rows written before that part first ran."""
    value = row.get(f"time/{part}_s", "")
    return value if isinstance(value, float) else 0.0


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run_dir", nargs="?", type=Path)
    p.add_argument("--spec", default="square_FxyR4")
    p.add_argument("--agent")
    p.add_argument("--profile", default="cpu")
    p.add_argument("--env-steps", type=int, default=3000)
    p.add_argument("--set", dest="overrides", action="append", default=[])
    args = p.parse_args()
    if args.run_dir is not None:
        try:
            print("\n".join(profile_table(args.run_dir)))
        except SymrlError as exc:
            raise SystemExit(f"run_profile: {exc}") from None
        return
    overrides = [*args.overrides, f"train.env_steps={args.env_steps}"]
    spec = load_spec(args.spec, overrides, profile=args.profile, agent=args.agent)
    with tempfile.TemporaryDirectory() as tmp:
        runner = Runner(spec, run_dir=Path(tmp) / "run", quiet=True)
        runner.run()
        print("\n".join(profile_table(runner.run_dir)))


if __name__ == "__main__":
    main()
