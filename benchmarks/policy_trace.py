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
from symrl.runner import flat_obs, observation_kind


def trace(run_dir: str, episodes: int, steps: list[int], seed: int = 12345) -> list[str]:
    policy = TrainedPolicy(run_dir)
    env = policy.task.make_env(seed, observation_kind(policy.spec))
    slices = policy.task.obs_layout.slices() if observation_kind(policy.spec) != "state" else {}
    act, reset = policy.actor()
    lines = []
    for episode in range(episodes):
        ts = env.reset()
        reset()
        obs, action, rows = flat_obs(ts.observation), None, []
        while not ts.last():
            action = np.asarray(act(obs, action), np.float32)
            ts = env.step(action)
            obs = flat_obs(ts.observation)
            rows.append((obs, action))
        lines.append(f"episode {episode}: {len(rows)} steps, reward at the end {ts.reward}")
        for t in sorted({s if s >= 0 else len(rows) + s for s in steps if -len(rows) <= s < len(rows)}):
            obs, action = rows[t]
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
