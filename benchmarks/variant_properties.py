"""What defines each task variant, measured: the wrist's compliance, the peg end's offset from the
arm tip, and the scripted expert.  Used by memoryless_baseline.py to write pomdp.md.

    python benchmarks/variant_properties.py --variant authors
"""

from __future__ import annotations

import argparse

import numpy as np

from memoryless_controller import VARIANTS, Controller
from symrl.episodes import ended_in_success
from symrl.tasks.peg_in_hole import PegInHoleConfig, make_task
from symrl.tasks.peg_in_hole import env as peg_env
from symrl.tasks.peg_in_hole.probes import push_peg_end

PROBE_FORCE_N = 1.0


def compliance(config: PegInHoleConfig) -> dict[str, float]:
    """Static compliance at the peg end, the flange held in free air: a 1 N push sideways and up.

    Returns mm/N sideways, °/N of tilt and mm/N upwards (compression).
    """
    env = make_task(config).make_env(0)
    env.reset()
    side, tilt = push_peg_end(env, np.array([PROBE_FORCE_N, 0.0, 0.0]))
    up, _ = push_peg_end(env, np.array([0.0, 0.0, PROBE_FORCE_N]))
    return {"side_mm_per_n": 1e3 * float(side[0]) / PROBE_FORCE_N,
            "tilt_deg_per_n": tilt / PROBE_FORCE_N, "up_mm_per_n": 1e3 * float(up[2]) / PROBE_FORCE_N}


def peg_end_offsets(config: PegInHoleConfig, controller, n: int, seed0: int = 1000) -> dict[str, float]:
    """The peg end's planar offset from the arm tip as the robot sees it (the peg end relative
    to the true hole, minus the observed tip), in mm: at the first observation, and over the
    steps in free air before the first contact under `controller`."""
    task = make_task(config)
    first, free = [], []
    for seed in range(seed0, seed0 + n):
        env = task.make_env(seed)
        ts = env.reset()
        first.append(_offset_mm(env, ts.observation))
        while not ts.last():
            ts = env.step(controller(ts.observation))
            if env.physics.data.ncon:
                break
            free.append(_offset_mm(env, ts.observation))
    return {"first_median": float(np.median(first)), "first_max": float(np.max(first)),
            "free_median": float(np.median(free)), "free_p90": float(np.percentile(free, 90))}


def _offset_mm(env, observation: np.ndarray) -> float:
    seen_tip = observation[:2] * peg_env.POSITION_SCALE_M
    return float(np.linalg.norm(env.physics.site_in_hole("peg_end")[:2] - seen_tip)) * 1000.0


def expert(config: PegInHoleConfig, n: int) -> tuple[int, list[int]]:
    """The scripted expert's successes and episode lengths over seeds 0..n-1."""
    task, successes, lengths = make_task(config), 0, []
    for seed in range(n):
        env, policy = task.make_env(seed), task.expert(seed)
        ts, steps = env.reset(), 0
        while not ts.last():
            ts, steps = env.step(policy(env)), steps + 1
        successes += int(ended_in_success(ts))
        lengths.append(steps)
    return successes, lengths


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--variant", choices=tuple(VARIANTS), default="authors")
    parser.add_argument("-n", type=int, default=20)
    args = parser.parse_args()
    config = PegInHoleConfig(part="square", **VARIANTS[args.variant])
    print(compliance(config))
    print(peg_end_offsets(config, Controller(0.35), args.n))
    print(expert(config, args.n))


if __name__ == "__main__":
    main()
