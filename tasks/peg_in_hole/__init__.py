"""Peg-in-hole with a soft wrist: any star-shaped part, exact symmetry proof, scripted expert."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")   # headless machines: dm_control picks GL at import

from symrl.registry import register_task  # noqa: E402
from symrl.tasks.peg_in_hole.config import PARTS, PegInHoleConfig, ShapeConfig  # noqa: E402
from symrl.tasks.peg_in_hole.plugin import PegInHoleTask, make_task  # noqa: E402
from symrl.tasks.peg_in_hole.symmetry import transform_physics_state  # noqa: E402

register_task("peg_in_hole", PegInHoleConfig, make_task,
              doc="Insert a peg held by a soft wrist into a 1 mm-clearance hole (POMDP: F/T + tip "
                  "position). Parts: triangle, square, pentagon, hexagon, round, or custom shape.")

__all__ = ["PARTS", "PegInHoleConfig", "PegInHoleTask", "ShapeConfig",
           "make_task", "transform_physics_state"]
