"""Control steps per second of the peg-in-hole env per part, on one core, vs raw mj_step.

Each part replays recorded expert episodes (contact-rich: approach, sliding, insertion), so the
expert's own cost is excluded.  "raw" runs only mujoco.mj_step (50 substeps) on the same model
with the same controls; the ratio is the overhead of the dm_control env and the observation.

    python benchmarks/task_speed.py [--episodes 5] [--out benchmarks/results/task_speed.md]
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import mujoco
import numpy as np
import report

from symrl.machine.cores import pin_to_one_core
from symrl.tasks.peg_in_hole import PegInHoleConfig, make_task
from symrl.tasks.peg_in_hole import env as peg_env
from symrl.tasks.peg_in_hole.model import TIMESTEP_S

PARTS = ("triangle", "square", "pentagon", "hexagon", "round")


def record(task, episodes: int) -> list[list[np.ndarray]]:
    out = []
    for seed in range(episodes):
        env, policy = task.make_env(seed), task.expert(seed)
        ts, actions = env.reset(), []
        while not ts.last():
            actions.append(policy(env))
            ts = env.step(actions[-1])
        out.append(actions)
    return out


def env_rate(task, plans) -> float:
    env = task.make_env(0)
    steps, t0 = 0, time.perf_counter()
    for seed, actions in enumerate(plans):
        env.task.random.seed(seed)
        env.reset()
        for a in actions:
            env.step(a)
        steps += len(actions)
    return steps / (time.perf_counter() - t0)


def raw_rate(task, plans) -> float:
    env = task.make_env(0)
    m, d = env.physics.model._model, env.physics.data._data
    n_sub = task.config.n_substeps
    steps, elapsed = 0, 0.0
    for seed, actions in enumerate(plans):
        env.task.random.seed(seed)
        env.reset()
        t0 = time.perf_counter()
        for a in actions:
            d.ctrl[:] += peg_env.ACTION_STEP_M * peg_env.effective_action(a, task.config.variant.step_cap)
            mujoco.mj_step(m, d, n_sub)
        elapsed += time.perf_counter() - t0
        steps += len(actions)
    return steps / elapsed


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    pin_to_one_core()
    defaults = PegInHoleConfig()
    rows = ["# Peg-in-hole env speed (control steps/s, one core)", "",
            f"Command: `python benchmarks/task_speed.py --episodes {args.episodes} --repeats "
            f"{args.repeats}` (best of the repeats)  ",
            f"Machine: {report.cpu_model()}, {os.cpu_count()} cores shared with other jobs, {platform.system()}, "
            f"Python {platform.python_version()}, MuJoCo {mujoco.__version__}  ",
            "Workload: replayed human-style expert episodes (free motion, contact, sliding, "
            f"insertion) on the `{defaults.dynamics}` dynamics; {defaults.n_substeps} substeps of "
            f"{TIMESTEP_S * 1e3:g} ms per control step.", "",
            "| part | env control steps/s | raw mj_step control steps/s | env / raw | physics steps/s (raw) |",
            "|---|---|---|---|---|"]
    for part in PARTS:
        task = make_task(PegInHoleConfig(part=part))
        plans = record(task, args.episodes)
        # Interleaved repeats, best of each: the machine is shared, so the max is the cleanest.
        env_r = raw_r = 0.0
        for _ in range(args.repeats):
            env_r, raw_r = max(env_r, env_rate(task, plans)), max(raw_r, raw_rate(task, plans))
        rows.append(f"| {part} | {env_r:,.0f} | {raw_r:,.0f} | {env_r / raw_r:.2f} | "
                    f"{raw_r * task.config.n_substeps:,.0f} |")
        print(rows[-1], flush=True)
    report.write(args.out, rows)


if __name__ == "__main__":
    main()
