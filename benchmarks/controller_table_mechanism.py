"""Which mechanism the controller table's remaining gap comes from: each candidate alone.

benchmarks/results/pomdp.md misses the reference's table (docs/reference-simulator.md §7) at
gain 0.7 on the triangle, pentagon and square: the memoryless controller settles and inserts in
symrl where it fails in the authors' simulator.  Two differences between the two cells are
known and deliberate, because symrl keeps the task exactly symmetric:
- the arm: their tip's step response is anisotropic (fitted ω_n 14.8 rad/s, ζ 0.54 along x;
  9.7 rad/s, ζ 0.28 along y, docs/task-variants.md), symrl's planar servo takes one fit for both;
- the wrist: theirs is stiffer sideways and anisotropic (11-14 mm/N along x, 4-7 along y,
  docs/reference-simulator.md §5), symrl's bends as the tendons' linear estimate does.
Two more were changed when the solid cell landed, and are measured here too: the plates'
condim (6, torsional and rolling friction, on the triangle's, hexagon's and round's, as the
reference's; put back to 3 here), and the reference's outer plates are a 104 mm triangle, 126 mm squares (square,
round) and 63 mm disks (pentagon, hexagon), where symrl's is a 90 mm disk.  Two disks bracket
each outline: its inscribed circle and its circumscribed one.
Each is put back alone, on the `authors` variant, by editing the compiled model (the arm) or a
task parameter (the wrist, the plate), and the controller table is measured again.  The arm's
two fits and the wrist's anisotropy are not symmetric tasks: these are diagnostics, not variants.

    python benchmarks/controller_table_mechanism.py -n 50 \
        --out benchmarks/results/controller_table_mechanism.md
"""

from __future__ import annotations

import argparse
import datetime
import platform
import time
from dataclasses import dataclass, replace

import numpy as np
import report
import variant_properties as props
from memoryless_baseline import REFERENCE, SHAPES, config_for, scaled
from memoryless_controller import Controller

from symrl.episodes import rollout
from symrl.tasks.peg_in_hole import PegInHoleConfig, make_task
from symrl.tasks.peg_in_hole.variants import AUTHORS_ARM_XY, second_order

THEIR_ARM_X = (14.8, 0.54)   # docs/task-variants.md: the fit of their tip's step response
THEIR_ARM_Y = (9.7, 0.28)


@dataclass(frozen=True)
class Setting:
    """One candidate: the planar servo's (ω_n, ζ) per axis, and task params on top of `authors`."""

    label: str
    arm_x: tuple[float, float] = AUTHORS_ARM_XY
    arm_y: tuple[float, float] = AUTHORS_ARM_XY
    params: tuple[tuple[str, float], ...] = ()
    plate_radius_m: tuple[tuple[str, float], ...] = ()   # per shape; others keep the default
    plate_condim: int | None = None                      # None: the contact model's

    def config(self, shape: str) -> PegInHoleConfig:
        plate = dict(self.plate_radius_m)
        extra = {"plate_radius_m": plate[shape]} if shape in plate else {}
        return replace(config_for(shape, "authors"), **dict(self.params), **extra)


SETTINGS = (
    Setting("symrl's `authors` (one planar fit, 11.0 rad/s, ζ 0.39)"),
    Setting("their arm's x and y fits", THEIR_ARM_X, THEIR_ARM_Y),
    Setting("their arm's y fit on both axes (symmetric)", THEIR_ARM_Y, THEIR_ARM_Y),
    Setting("their arm's x fit on both axes (symmetric)", THEIR_ARM_X, THEIR_ARM_X),
    Setting("a wrist 2.3× stiffer in bending (about their x compliance)",
            params=(("wrist_bend_nm_per_rad", 1.5),)),
    # docs/reference-simulator.md §3: the outer plates' outlines, inscribed and circumscribed
    Setting("condim 3 on every plate (solid's is 6 on the triangle, hexagon and round)",
            plate_condim=3),
    Setting("their outer plates, each as its inscribed disk",
            plate_radius_m=(("triangle", 0.052), ("square", 0.063), ("round", 0.063),
                            ("pentagon", 0.063), ("hexagon", 0.063))),
    Setting("their outer plates, each as its circumscribed disk",
            plate_radius_m=(("triangle", 0.104), ("square", 0.0891), ("round", 0.0891),
                            ("pentagon", 0.063), ("hexagon", 0.063))),
)


def apply(physics, setting: Setting) -> None:
    """What a setting changes in the compiled model: the flange's x and y position servos get
    its (ω_n, ζ), the plate's pieces its condim."""
    for i, fit in enumerate((setting.arm_x, setting.arm_y)):
        kp, kv = second_order(*fit)
        physics.model.actuator_gainprm[i, 0] = kp
        physics.model.actuator_biasprm[i, 1:3] = (-kp, -kv)
    if setting.plate_condim is not None:
        for geom in range(physics.model.ngeom):
            if physics.model.id2name(geom, "geom").startswith("plate_"):
                physics.model.geom_condim[geom] = setting.plate_condim


def successes(config: PegInHoleConfig, setting: Setting, gain: float, n: int, seed0: int = 1000) -> int:
    """Episodes of the memoryless controller that inserted, seeds seed0.., as the table counts."""
    task, controller, wins = make_task(config), Controller(gain), 0
    for seed in range(seed0, seed0 + n):
        env = task.make_env(seed)
        apply(env.physics, setting)
        wins += rollout(env, lambda obs, prev: controller(obs)).success
    return wins


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("-n", type=int, default=50, help="episodes per cell")
    p.add_argument("--out", default="benchmarks/results/controller_table_mechanism.md")
    args = p.parse_args()
    t0 = time.perf_counter()
    gains = tuple(REFERENCE)
    lines = ["# The controller table's remaining gap: each candidate mechanism alone", "",
             f"Measured {datetime.date.today()} on {platform.machine()} ({report.cpu_model()}), with "
             f"`python benchmarks/controller_table_mechanism.py -n {args.n}`: the `authors` variant on "
             f"the default contact model, {args.n} episodes per cell (seeds 1000 on), scaled to 20, "
             "the reference's count in brackets. The module's docstring says what each row changes.",
             "", "| setting | sideways compliance | " + " | ".join(f"gain {g}: {s}" for g in gains for s in SHAPES)
             + " | mean \\|diff\\| | largest |", "|---|---:|" + "---:|" * (len(gains) * len(SHAPES) + 2)]
    for setting in SETTINGS:
        cells, diffs = [], []
        for gain in gains:
            for shape in SHAPES:
                ours = scaled(successes(setting.config(shape), setting, gain, args.n), args.n)
                ref = REFERENCE[gain][shape]
                diffs.append(abs(ours - ref))
                cells.append(f"{ours:.1f} ({ref})")
                print(f"{setting.label}: gain {gain} {shape} {cells[-1]}", flush=True)
        side = props.compliance(setting.config("square"))
        lines.append(f"| {setting.label} | {side['side_mm_per_n']:.1f} mm/N | {' | '.join(cells)} | "
                     f"{np.mean(diffs):.2f} | {np.max(diffs):.1f} |")
        print(lines[-1], flush=True)
    lines += ["", "The compliance column is the square's peg end with the flange held in free air "
              "(benchmarks/variant_properties.py), which the arm's servo does not change.",
              "", f"Wall time {time.perf_counter() - t0:.0f} s."]
    report.write(args.out, lines)


if __name__ == "__main__":
    main()
