"""Scripted-expert success rate and episode length per shipped part (and the two test outlines).

    python benchmarks/expert_success.py -n 50 [--style human|fast] [--out benchmarks/results/expert_success.md]
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np
import report

from symrl.episodes import ended_in_success
from symrl.tasks.peg_in_hole import PegInHoleConfig, ShapeConfig, make_task

CROSS = ((0.008, 0.024), (-0.008, 0.024), (-0.008, 0.008), (-0.024, 0.008), (-0.024, -0.008),
         (-0.008, -0.008), (-0.008, -0.024), (0.008, -0.024), (0.008, -0.008), (0.024, -0.008),
         (0.024, 0.008), (0.008, 0.008))
RECTANGLE = ((0.03, 0.015), (-0.03, 0.015), (-0.03, -0.015), (0.03, -0.015))


def configs(style: str) -> dict[str, PegInHoleConfig]:
    out = {p: PegInHoleConfig(part=p, expert_style=style)
           for p in ("triangle", "square", "pentagon", "hexagon", "round")}
    for name, verts in (("cross", CROSS), ("rectangle", RECTANGLE)):
        out[name] = PegInHoleConfig(part="custom", expert_style=style,
                                    shape=ShapeConfig(kind="outline", vertices=verts))
    return out


def measure(config: PegInHoleConfig, n: int) -> tuple[int, list[int], int, float]:
    task = make_task(config)
    successes, lengths, diverged, t0 = 0, [], 0, time.perf_counter()
    for seed in range(n):
        env, policy = task.make_env(seed), task.expert(seed)
        ts = env.reset()
        steps = 0
        while not ts.last():
            ts = env.step(policy(env))
            steps += 1
        successes += int(ended_in_success(ts))
        diverged += int(env.diverged)
        lengths.append(steps)
    return successes, lengths, diverged, time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("-n", type=int, default=50)
    parser.add_argument("--style", default="human", choices=("human", "fast"))
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    rows = [f"# Scripted expert ({args.style}), {args.n} episodes per part (seeds 0..{args.n - 1})", "",
            f"Command: `python benchmarks/expert_success.py -n {args.n} --style {args.style}`  ",
            f"Machine: {report.cpu_model()}, {platform.system()}, Python "
            f"{platform.python_version()}", "",
            "| part | success | mean ± std length | min | max | diverged | wall s |", "|---|---|---|---|---|---|---|"]
    for name, cfg in configs(args.style).items():
        s, lengths, div, wall = measure(cfg, args.n)
        rows.append(f"| {name} | {s}/{args.n} ({100 * s / args.n:.0f} %) | {np.mean(lengths):.1f} ± "
                    f"{np.std(lengths):.1f} | {min(lengths)} | {max(lengths)} | {div} | {wall:.0f} |")
        print(rows[-1], flush=True)
    report.write(args.out, rows)


if __name__ == "__main__":
    main()
