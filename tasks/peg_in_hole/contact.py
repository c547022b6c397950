"""What in the cell is solid: one record per contact model, read by `model.build_mjcf`.

`solid` (the default) is a cell that a robot could have.  `pass_through` is the model that every
result before 2026-12-24 ran on, kept so that those runs rerun from their resolved specs: the
arm's flange and the wrist's adapter collide with nothing, the wrist bends without limit, and a
sustained push at the arm's force limit could drive the wrist through the plate and turn the peg
over (docs/task-variants.md, "Contact models").  Each field is one mechanism, so that
benchmarks/solid_world.py can measure what each changes on its own.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from symrl.tasks.peg_in_hole.variants import AUTHORS_ARM_FORCE_LIMIT_N

ContactName = Literal["solid", "pass_through"]

# The reference's hole plates (docs/reference-simulator.md §3): condim 6 (torsional and rolling
# friction) on the triangle's, hexagon's and round's, 3 on the square's and pentagon's.
REFERENCE_CONDIM = {"triangle": 6, "square": 3, "pentagon": 3, "hexagon": 6, "round": 6}


@dataclass(frozen=True)
class ContactModel:
    """The solid parts and limits of the cell."""

    arm_collides: bool             # the flange (with the sensor on it) and the adapter collide
    bend_limit_deg: float | None   # the soft wrist's largest bend; None: unlimited
    compression_stop: bool         # the adapter rests on the flange: the wrist cannot compress
    arm_force_limit_n: float | None  # every variant's servo saturates here; None: its own
    reference_condim: bool         # the plate's condim as the reference's, per part (else 3)

    def plate_condim(self, part: str) -> int:
        return REFERENCE_CONDIM.get(part, 3) if self.reference_condim else 3


# The reference's peg turns over sideways to about 88° under 5 N of compression, its adapter
# then lying against the arm (docs/reference-simulator.md §5).  The stop sits at 85°: the arm's
# 150 N, levered through the peg, takes a soft MuJoCo limit up to 89° (the push grid of
# benchmarks/solid_world.py), so the peg ends where the reference's does, short of 90°.  A UR
# e-Series limits its tool force to 150 N by default; `authors` always had that limit, `damped`
# (an unbounded servo whose target winds up against the plate) gets it with the solid cell.
BEND_LIMIT_DEG = 85.0

CONTACT_MODELS: dict[str, ContactModel] = {
    "solid": ContactModel(arm_collides=True, bend_limit_deg=BEND_LIMIT_DEG, compression_stop=True,
                          arm_force_limit_n=AUTHORS_ARM_FORCE_LIMIT_N, reference_condim=True),
    "pass_through": ContactModel(arm_collides=False, bend_limit_deg=None, compression_stop=False,
                                 arm_force_limit_n=None, reference_condim=False),
}
