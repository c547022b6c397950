"""What a trained policy does, step by step: its observation fields and its action.

    python benchmarks/policy_trace.py RUN_DIR [--episodes 3] [--steps 0,5,10,20,50,100,-1]

A success rate says that a policy fails, not how: this prints, for a few deterministic episodes
(the evaluation seed of `symrl eval`), each observation field (for the peg: the tip position in
the hole frame and the force, scaled as the agent sees them) and the action at chosen steps.
It found that the pentagon's RSAC-Equi policy stops on the hole's axis above the hole
(docs/results/fig5/README.md).
"""

from __future__ import annotations

import argparse

import numpy as np

from symrl.policy import TrainedPolicy
from symrl.episodes import rollout
from symrl.runner import observation_kind


def trace(run_dir: str, episodes: int, steps: list[int], seed: int = 12345) -> list[str]:
    """Step t shows the action taken at t and the observation it led to."""
    policy = TrainedPolicy(run_dir)
    kind = observation_kind(policy.spec)
    env = policy.task.make_env(seed, kind)
    slices = policy.task.obs_layout.slices() if kind != "state" else {}
    act, reset = policy.actor()
    lines = []
    for episode in range(episodes):
        result = rollout(env, act, reset)
        ep, n = result.episode, result.length
        lines.append(f"episode {episode}: {n} steps, success {result.success}"
                     + (", diverged" if result.diverged else ""))
        for t in sorted({s if s >= 0 else n + s for s in steps if -n <= s < n}):
            obs, action = ep.obs[t + 1], ep.actions[t]
            fields = " ".join(f"{name}={np.round(obs[sl], 3)}" for name, sl in slices.items())
            lines.append(f"  step {t:3d}: {fields or np.round(obs, 3)} action={np.round(action, 2)}")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir")
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--steps", default="0,5,10,20,50,100,-1",
                        help="steps to print, comma-separated; negative counts from the end")
    args = parser.parse_args()
    print("\n".join(trace(args.run_dir, args.episodes, [int(s) for s in args.steps.split(",")])))


if __name__ == "__main__":
    main()
