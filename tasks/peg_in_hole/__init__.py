"""Peg-in-hole with a soft wrist: any star-shaped part, exact symmetry proof, scripted expert;
and its hardware profile (the paper's real-robot protocol) through a robot backend."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")   # headless machines: dm_control picks GL at import

from symrl.registry import register_task  # noqa: E402
from symrl.tasks.peg_in_hole.config import (PARTS, PegInHoleConfig, PegInHoleHardwareConfig,  # noqa: E402
                                             ShapeConfig)
from symrl.tasks.peg_in_hole.hardware_task import PegInHoleHardwareTask, make_hardware_task  # noqa: E402
from symrl.tasks.peg_in_hole.task import PegInHoleTask, make_task  # noqa: E402
from symrl.tasks.peg_in_hole.symmetry import transform_physics_state  # noqa: E402

register_task("peg_in_hole", PegInHoleConfig, make_task,
              doc="Insert a peg held by a soft wrist into a 1 mm-clearance hole (POMDP: F/T + tip "
                  "position). Parts: triangle, square, pentagon, hexagon, round, or custom shape.")
register_task("peg_in_hole_hardware", PegInHoleHardwareConfig, make_hardware_task,
              doc="The paper's real-robot protocol (50 steps, 2.5 mm z steps, F/T before the wrist, "
                  "filtered and tared) through a robot backend: the MuJoCo model, or a UR arm.")

__all__ = ["PARTS", "PegInHoleConfig", "PegInHoleHardwareConfig", "PegInHoleHardwareTask",
           "PegInHoleTask", "ShapeConfig", "make_hardware_task", "make_task", "transform_physics_state"]
