"""Does any state leave a solid world's reach?  Blind pushes and random episodes, per contact model.

For every shipped part and both dynamics variants: blind pushes at full downward action with
the arm tip held over a polar grid (8 directions × 6 offsets, 10-40 mm off the hole axis, 80
steps each), and episodes of uniformly random actions.  It counts those that reach a state that
solids could not (tasks/peg_in_hole/solidity.py: a contact deeper than MuJoCo's soft contact
allows, a part inside the plate or the table, the peg bent past 90°), and reports the deepest
contact and the largest bend.  `--fields` also turns the `solid` cell's mechanisms on one at a
time over `pass_through`, to show what each changes on its own.

    python benchmarks/solid_world.py --out benchmarks/results/solid_world.md
"""

from __future__ import annotations

import argparse
import platform
import time
from dataclasses import dataclass, fields, replace

import numpy as np

import report

from symrl.tasks.peg_in_hole import PARTS, PegInHoleConfig, make_task
from symrl.tasks.peg_in_hole import model as mdl, probes, solidity
from symrl.tasks.peg_in_hole import env as peg_env
from symrl.tasks.peg_in_hole.contact import CONTACT_MODELS, ContactModel

OFFSETS_M = (0.01, 0.016, 0.022, 0.028, 0.034, 0.04)
DIRECTIONS = 8
VARIANTS = ("authors", "damped")


@dataclass
class Tally:
    """Pushes and episodes that left a solid world, and the extremes reached on the way."""

    pushes_bad: int = 0
    pushes: int = 0
    random_bad: int = 0
    random: int = 0
    deepest_m: float = 0.0
    bend_deg: float = 0.0

    def cell(self) -> str:
        return (f"{self.pushes_bad}/{self.pushes}, {self.random_bad}/{self.random}, "
                f"{self.deepest_m * 1e3:.1f} mm, {self.bend_deg:.0f}°")


class WatchedEnv:
    """An env whose every step updates the tally's deepest contact and largest bend."""

    def __init__(self, env: peg_env.PegInHoleEnv, tally: Tally) -> None:
        self._env, self._tally = env, tally

    def __getattr__(self, name):
        return getattr(self._env, name)

    def step(self, action):
        timestep = self._env.step(action)
        physics = self._env.physics
        self._tally.deepest_m = max(self._tally.deepest_m, solidity.deepest_contact(physics))
        self._tally.bend_deg = max(self._tally.bend_deg, solidity.peg_bend_deg(physics))
        return timestep


def make_env(part: str, dynamics: str, cell: ContactModel) -> peg_env.PegInHoleEnv:
    task = make_task(PegInHoleConfig(part=part, dynamics=dynamics))
    task.mjcf_model = mdl.build_mjcf(task.config, task.geometry, cell)
    return task.make_env(0)


def measure(part: str, dynamics: str, cell: ContactModel, episodes: int) -> Tally:
    tally = Tally()
    env = WatchedEnv(make_env(part, dynamics, cell), tally)
    for xy in probes.push_grid(DIRECTIONS, OFFSETS_M):
        tally.pushes += 1
        tally.pushes_bad += probes.blind_push(env, xy) is not None
    rng = np.random.default_rng(0)
    for _ in range(episodes):
        tally.random += 1
        tally.random_bad += probes.random_episode(env, rng) is not None
    return tally


def table(cells: dict[str, ContactModel], episodes: int) -> list[str]:
    rows = [f"| cell | variant | {' | '.join(PARTS)} |", "|---|---|" + "---:|" * len(PARTS)]
    for name, cell in cells.items():
        for dynamics in VARIANTS:
            tallies = [measure(part, dynamics, cell, episodes) for part in PARTS]
            rows.append(f"| {name} | {dynamics} | {' | '.join(t.cell() for t in tallies)} |")
            print(rows[-1], flush=True)
    return rows


def one_field_at_a_time() -> dict[str, ContactModel]:
    """`pass_through`, then each of `solid`'s fields alone on top of it, then `solid`."""
    base, solid = CONTACT_MODELS["pass_through"], CONTACT_MODELS["solid"]
    cells = {"pass_through": base}
    for f in fields(ContactModel):
        cells[f"+ {f.name}"] = replace(base, **{f.name: getattr(solid, f.name)})
    cells["solid"] = solid
    return cells


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100, help="random episodes per cell")
    parser.add_argument("--fields", action="store_true", help="each mechanism on its own too")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    start = time.time()
    cells = one_field_at_a_time() if args.fields else dict(CONTACT_MODELS)
    rows = table(cells, args.episodes)
    lines = ["# States out of a solid world's reach, per contact model", "",
             f"Command: `python benchmarks/solid_world.py --episodes {args.episodes}"
             f"{' --fields' if args.fields else ''}` ({time.strftime('%Y-%m-%d')}, "
             f"{time.time() - start:.0f} s)  ",
             f"Machine: {report.cpu_model()}, {platform.system()}, Python {platform.python_version()}",
             "",
             f"Each cell: blind pushes that left a solid world (of {DIRECTIONS} directions × "
             f"{len(OFFSETS_M)} offsets, 10-40 mm off the axis, {probes.PUSH_STEPS_MAX} steps at "
             f"full downward action), random-action episodes that did, the deepest contact and the "
             f"largest bend reached. A contact may be {solidity.MAX_DEPTH_M * 1e3:.0f} mm deep "
             f"(MuJoCo's soft contact; why in tasks/peg_in_hole/solidity.py); the peg may not bend "
             f"past {solidity.MAX_BEND_DEG:.0f}°.", "", *rows]
    report.write(args.out, lines)


if __name__ == "__main__":
    main()
