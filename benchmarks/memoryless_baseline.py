"""How far a memoryless controller gets on each task variant: is the task a true POMDP?

The controller reads only the current 9-D observation (the arm tip's position in the hole
frame the robot believes in) and steers the tip onto the hole axis:
a_xy = clip(-gain · tip_xy / 1 cm, -1, 1); a_z = descent once |tip_xy| < tol, else 0.
The same rule was run on the authors' simulator (docs/reference-simulator.md §7), whose table
is the target that the `authors` dynamics are matched against.

    python benchmarks/memoryless_baseline.py table -n 100 [--variant damped|authors|hidden]
    python benchmarks/memoryless_baseline.py grid -n 20 --fresh 100 --variant hidden
    python benchmarks/memoryless_baseline.py all -n 100 --out benchmarks/results/pomdp.md
    python benchmarks/memoryless_baseline.py table -n 100 --param wrist_bend_nm_per_rad=2.8

`all` writes the controller table of every variant, the best controller of a grid on the
hidden-state variant, and what defines each variant (benchmarks/variant_properties.py).
"""

from __future__ import annotations

import argparse
import itertools
import platform
import sys
import time
from dataclasses import dataclass, replace

import numpy as np
import yaml

import report
import variant_properties as props
from memoryless_controller import VARIANTS, Controller

from symrl.episodes import ended_in_success
from symrl.tasks.peg_in_hole import PegInHoleConfig, make_task
from symrl.tasks.peg_in_hole import env as peg_env

SHAPES = ("square", "round", "hexagon", "triangle", "pentagon")
# docs/reference-simulator.md §7: successes of 20 (seeds 1000-1019), tol 4 mm, descent -0.5.
REFERENCE = {0.35: {"square": 20, "round": 19, "hexagon": 19, "triangle": 15, "pentagon": 19},
             0.7: {"square": 11, "round": 4, "hexagon": 2, "triangle": 2, "pentagon": 4}}
CONTACT_N = 1.0
HEADER = ["# Is the task a true POMDP? A memoryless controller on each variant", "",
          "The controller and the reference's counts are those of docs/reference-simulator.md §7 "
          "(the authors' simulator, 20 episodes per cell, seeds 1000-1019): a_xy = clip(-gain · "
          "tip_xy / 1 cm, -1, 1), a_z = -0.5 once |tip_xy| < 4 mm. Ours: seeds 1000 on, scaled to "
          "20. docs/task-variants.md reads these numbers; symmetry_one_step_authors.md and "
          "symmetry_one_step_hidden.md have the one-step symmetry error of the two new variants.", ""]


@dataclass
class Episodes:
    """What a batch of episodes did: successes, lengths, peak forces, contact share, offsets."""

    successes: int = 0
    lengths: list[int] = None
    peak_force: list[float] = None
    contact_steps: int = 0
    steps: int = 0
    touched: int = 0

    def __post_init__(self) -> None:
        self.lengths, self.peak_force = [], []


def config_for(shape: str, variant: str) -> PegInHoleConfig:
    return PegInHoleConfig(part=shape, **VARIANTS[variant])


def run_episodes(config: PegInHoleConfig, controller: Controller, n: int, seed0: int = 1000) -> Episodes:
    task, out = make_task(config), Episodes()
    for seed in range(seed0, seed0 + n):
        env = task.make_env(seed)
        ts, steps, peak = env.reset(), 0, 0.0
        while not ts.last():
            ts = env.step(controller(ts.observation))
            force = float(np.linalg.norm(ts.observation[3:6])) * peg_env.FORCE_SCALE_N
            peak, steps = max(peak, force), steps + 1
            out.contact_steps += force > CONTACT_N
        out.successes += int(ended_in_success(ts))
        out.lengths.append(steps)
        out.peak_force.append(peak)
        out.touched += peak > CONTACT_N
        out.steps += steps
    return out


def scaled(successes: int, n: int) -> float:
    return 20.0 * successes / n


def controller_table(variant: str, n: int) -> tuple[list[str], float, float]:
    """The reference's table (docs/reference-simulator.md §7) on one variant, scaled to 20 episodes, beside the reference's counts; then
    how much each cell touched: episodes above 1 N, steps above 1 N, median peak force."""
    header = [f"| gain | {' | '.join(SHAPES)} |", "|---|" + "---:|" * len(SHAPES)]
    success, contact, diffs = list(header), list(header), []
    for gain in REFERENCE:
        wins, touches = [], []
        for shape in SHAPES:
            ep = run_episodes(config_for(shape, variant), Controller(gain), n)
            ours, ref = scaled(ep.successes, n), REFERENCE[gain][shape]
            diffs.append(abs(ours - ref))
            wins.append(f"{ours:.1f} (ref {ref})")
            touches.append(f"{100 * ep.touched / n:.0f} %, {100 * ep.contact_steps / ep.steps:.0f} %, "
                           f"{np.median(ep.peak_force):.0f} N")
            print(f"{variant} gain {gain} {shape}: {wins[-1]}; {touches[-1]}", flush=True)
        success.append(f"| {gain} | {' | '.join(wins)} |")
        contact.append(f"| {gain} | {' | '.join(touches)} |")
    rows = [*success, "", "Contact: episodes that touched (> 1 N), steps in contact, median peak force.",
            "", *contact]
    return rows, float(np.mean(diffs)), float(np.max(diffs))


GRID = {"gain": (0.2, 0.35, 0.7), "tol_m": (0.002, 0.004, 0.008), "descent": (-0.25, -0.5, -1.0)}


def best_memoryless(variant: str, n: int, fresh_n: int) -> list[str]:
    """The best controller of the grid on each shape: chosen on n episodes (seeds 1000..), then
    scored on fresh_n others (seeds 5000..), since the best of many is biased upwards."""
    rows = [f"| shape | best gain, tol, descent (chosen on {n} episodes) | success on {fresh_n} fresh "
            f"episodes |", "|---|---|---:|"]
    for shape in SHAPES:
        config = config_for(shape, variant)
        scores = {}
        for gain, tol, descent in itertools.product(*GRID.values()):
            c = Controller(gain, tol, descent)
            scores[c] = run_episodes(config, c, n).successes
        best = max(scores, key=scores.get)
        fresh = run_episodes(config, best, fresh_n, seed0=5000).successes
        rows.append(f"| {shape} | {best.gain}, {best.tol_m * 1000:.0f} mm, {best.descent} "
                    f"({scores[best]}/{n}) | {fresh}/{fresh_n} ({100 * fresh / fresh_n:.0f} %) |")
        print(rows[-1], flush=True)
    return rows


def properties(variant: str, n: int) -> list[str]:
    """Compliance, peg-end offsets (square) and the expert on every shape, for one variant."""
    square = config_for("square", variant)
    c = props.compliance(square)
    off = props.peg_end_offsets(square, Controller(0.35), n)
    rows = [f"- Compliance at the peg end, flange held in free air (square): "
            f"{c['side_mm_per_n']:.1f} mm/N sideways, {c['tilt_deg_per_n']:.1f}°/N of tilt, "
            f"{c['up_mm_per_n']:.2f} mm/N upwards (wrist and arm together).",
            f"- Peg end off the arm tip as the robot sees it (square, {n} episodes): at the first "
            f"observation median {off['first_median']:.2f} mm, max {off['first_max']:.2f} mm; in free "
            f"air before the first contact (gain 0.35) median {off['free_median']:.2f} mm, 90th "
            f"percentile {off['free_p90']:.2f} mm.", "",
            "| expert | " + " | ".join(SHAPES) + " |", "|---|" + "---:|" * len(SHAPES)]
    cells = []
    for shape in SHAPES:
        successes, lengths = props.expert(config_for(shape, variant), n)
        cells.append(f"{successes}/{n}, {np.mean(lengths):.1f} steps")
        print(f"{variant} expert {shape}: {cells[-1]}", flush=True)
    rows.append(f"| success, mean length | {' | '.join(cells)} |")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("what", choices=("table", "grid", "all"))
    parser.add_argument("-n", type=int, default=100, help="episodes per cell")
    parser.add_argument("--fresh", type=int, default=100, help="episodes to score a grid's best on")
    parser.add_argument("--variant", choices=tuple(VARIANTS),
                        help="one variant (default: authors; every variant for `all`)")
    parser.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                        help="a task param on top of every variant's, e.g. wrist_bend_nm_per_rad=2.8")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    extra = {key: yaml.safe_load(value) for key, value in (p.split("=", 1) for p in args.param)}
    for name in VARIANTS:
        VARIANTS[name] = {**VARIANTS[name], **extra}
    t0 = time.perf_counter()
    lines = HEADER + [f"Command: `python benchmarks/memoryless_baseline.py {' '.join(sys.argv[1:])}`  ",
                      f"Machine: {report.cpu_model()}, {platform.system()}, Python "
                      f"{platform.python_version()}", ""]
    variants = (args.variant,) if args.variant else tuple(VARIANTS) if args.what == "all" else ("authors",)
    for variant in variants:
        if args.what in ("table", "all"):
            rows, mean_diff, max_diff = controller_table(variant, args.n)
            lines += [f"## {variant}: the controller table, {args.n} episodes per cell, scaled to 20",
                      "", *rows, "", f"Against the reference: mean |difference| {mean_diff:.2f} of 20, "
                      f"largest {max_diff:.1f}.", ""]
        if args.what == "grid" or (args.what == "all" and variant == "hidden"):
            lines += [f"## {variant}: the best memoryless controller of a grid", "",
                      *best_memoryless(variant, min(args.n, 20), args.fresh), ""]
        if args.what == "all":
            lines += [f"## {variant}: what defines it", "", *properties(variant, min(args.n, 50)), ""]
    lines.append(f"Wall time {time.perf_counter() - t0:.0f} s.")
    print("\n".join(lines))
    report.write(args.out, lines)


if __name__ == "__main__":
    main()
