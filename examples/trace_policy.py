"""Print what a trained peg policy does, step by step: its action, the tip, the force, the reward.

A learning curve says *that* a run fails; a trace says how (docs/results/hardware/ uses it):

    python examples/trace_policy.py runs/square_FxyR4_hardware/rsac_aug_aux/seed0 --episodes 3
"""

from __future__ import annotations

import argparse

import numpy as np

from symrl.policy import TrainedPolicy
from symrl.episodes import flat_obs
from symrl.tasks.peg_in_hole.env import FORCE_SCALE_N, POSITION_SCALE_M


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir")
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--every", type=int, default=5, help="print every n-th step")
    parser.add_argument("--seed", type=int, default=777)
    args = parser.parse_args()
    policy = TrainedPolicy(args.run_dir)
    act, reset = policy.actor()
    env = policy.task.make_env(args.seed)
    for episode in range(args.episodes):
        ts, prev, step = env.reset(), None, 0
        reset()
        obs = flat_obs(ts.observation)
        print(f"episode {episode}: tip starts at {_tip_mm(obs)} mm")
        while not ts.last():
            prev = act(obs.astype(np.float32), prev)
            ts, step = env.step(prev), step + 1
            obs = flat_obs(ts.observation)
            if step % args.every == 0 or ts.last():
                force = np.linalg.norm(obs[3:6]) * FORCE_SCALE_N
                print(f"  step {step:3d}  action {np.round(prev, 2)}  tip {_tip_mm(obs)} mm"
                      f"  |f| {force:5.1f} N  reward {ts.reward:+.2f}")


def _tip_mm(obs: np.ndarray) -> np.ndarray:
    return np.round(obs[:3] * POSITION_SCALE_M * 1e3, 1)


if __name__ == "__main__":
    main()
