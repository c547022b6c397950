"""Where a peg policy leaves the arm tip and the peg end when its episodes end (privileged).

    python benchmarks/peg_end_at_the_end.py RUN_DIR [RUN_DIR ...] [-n 20] [--seed 12345]

The agent sees the arm tip, where the peg end would be with the wrist relaxed. A policy that
brings the tip onto the hole's axis and still fails has left the peg end somewhere else: held
on the plate by friction while the soft wrist bends. This prints, per run, the medians over the
failed episodes' last states of the tip's and the peg end's distances from the hole's axis,
the peg end's height above the plate and the force the agent sees, and the share of failed
episodes whose tip is within 2 mm of the axis while the peg end is more than 5 mm off it.
With `hidden_state` the hole is not where the robot believes: two more columns give the tip's
distance from the believed hole centre and the true hole's, so a policy that goes to the
believed centre and stops (tip near it, the hole's error left over) shows as such.
"""

from __future__ import annotations

import argparse

import numpy as np

from symrl.policy import TrainedPolicy
from symrl.episodes import rollout
from symrl.runner import observation_kind
from symrl.tasks.peg_in_hole import env as peg_env

TIP_ON_AXIS_M, PEG_OFF_AXIS_M = 0.002, 0.005


def last_states(run_dir: str, episodes: int, seed: int) -> tuple[int, list[dict[str, float]]]:
    """(successes, the failed episodes' last states)."""
    policy = TrainedPolicy(run_dir)
    env = policy.task.make_env(seed, observation_kind(policy.spec))
    act, reset = policy.actor()
    seen: dict[str, float] = {}

    def observe(env) -> None:
        physics = env.physics
        tip, end = physics.site_in_hole("arm_tip"), physics.site_in_hole("peg_end")
        seen.update(tip=float(np.hypot(*tip[:2])), end=float(np.hypot(*end[:2])),
                    height=float(end[2]), believed=float(np.hypot(*physics.site_pos("arm_tip")[:2])),
                    hole=float(np.hypot(*physics.hole_pos()[:2])))

    wins, failed = 0, []
    for _ in range(episodes):
        result = rollout(env, act, reset, observe)
        if result.success:
            wins += 1
            continue
        force = np.linalg.norm(result.episode.obs[-1][3:6]) * peg_env.FORCE_SCALE_N
        failed.append({**seen, "force": float(force)})
    return wins, failed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+")
    parser.add_argument("-n", type=int, default=20)
    parser.add_argument("--seed", type=int, default=12345)
    args = parser.parse_args()
    print(f"| run | successes | failed: tip off axis (mm) | peg end off axis (mm) | peg end above "
          f"the plate (mm) | force (N) | tip ≤ {TIP_ON_AXIS_M * 1e3:.0f} mm, peg end > "
          f"{PEG_OFF_AXIS_M * 1e3:.0f} mm | tip off the believed centre (mm) | hole off the "
          f"believed centre (mm) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for run in args.runs:
        wins, failed = last_states(run, args.n, args.seed)
        med = {key: np.median([f[key] for f in failed]) if failed else float("nan")
               for key in ("tip", "end", "height", "force", "believed", "hole")}
        stuck = sum(f["tip"] <= TIP_ON_AXIS_M and f["end"] > PEG_OFF_AXIS_M for f in failed)
        print(f"| {run} | {wins}/{args.n} | {1e3 * med['tip']:.1f} | {1e3 * med['end']:.1f} | "
              f"{1e3 * med['height']:.1f} | {med['force']:.1f} | {stuck}/{len(failed)} | "
              f"{1e3 * med['believed']:.1f} | {1e3 * med['hole']:.1f} |", flush=True)


if __name__ == "__main__":
    main()
