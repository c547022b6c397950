"""Phase 1 alone (demonstrations only, no environment data), watched as it trains.

Every `--every` updates: the learner's last losses, then `--episodes` deterministic episodes on
the evaluation environment: success rate, mean length, the peg end's final distance from the
hole axis and its lowest height (mm).  It measures what the optional behaviour-cloning term
does to offline phase 1 (docs/profiles.md).

    python benchmarks/phase1_offline.py --agent rsac --updates 8704 --every 1000 \
        [--set agent.params.bc_weight=1.0] --out benchmarks/results/phase1_rsac_bc1.jsonl
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np

from symrl import rundir
from symrl.episodes import rollout
from symrl.runner import Runner
from symrl.spec import load_spec


class _Notes:
    def note(self, message: str) -> None:
        print(message, flush=True)


def evaluate(runner: Runner, episodes: int) -> dict[str, float]:
    act, reset = runner.policy(runner.state, deterministic=True)
    results, ends = [], []
    for _ in range(episodes):
        path: list[np.ndarray] = []
        results.append(rollout(runner.eval_env, act, reset,
                               observe=lambda env: path.append(env.physics.site_pos("peg_end").copy())))
        ends.append((np.hypot(*path[-1][:2]) * 1000, min(p[2] for p in path) * 1000))
    ends_mm = np.array(ends)
    return dict(success=float(np.mean([r.success for r in results])),
                length=float(np.mean([r.length for r in results])),
                final_xy_mm=float(ends_mm[:, 0].mean()), min_z_mm=float(ends_mm[:, 1].mean()))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--spec", default="square_FxyR4")
    p.add_argument("--profile", default="cpu")
    p.add_argument("--agent", default="rsac")
    p.add_argument("--set", dest="overrides", action="append", default=[])
    p.add_argument("--updates", type=int, default=8704)
    p.add_argument("--every", type=int, default=1000)
    p.add_argument("--episodes", type=int, default=10)
    p.add_argument("--runs-root", default="runs", help="where the demonstration cache lives")
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args()
    spec = load_spec(args.spec, args.overrides, profile=args.profile, agent=args.agent)
    with tempfile.TemporaryDirectory() as tmp:
        runner = Runner(spec, run_dir=Path(tmp) / "run", runs_root=args.runs_root, quiet=True)
        rundir.prepare(runner.run_dir, spec)
        runner.state = runner.agent.init(runner._next_key())
        runner._fill_initial(_Notes())
        started, done = time.perf_counter(), 0
        with args.out.open("w") as out:
            while done < args.updates:
                runner.update(args.every)
                done += args.every
                row = dict(updates=done, wall_s=round(time.perf_counter() - started, 1),
                           **{k: round(v, 4) for k, v in runner.last_metrics.items()},
                           **evaluate(runner, args.episodes))
                print(json.dumps(row), flush=True)
                out.write(json.dumps(row) + "\n")
                out.flush()


if __name__ == "__main__":
    main()
