"""The dynamics variants as data: one frozen record each (docs/task-variants.md).

`PegInHoleConfig.variant` looks the record up once, from `dynamics`; the model (`model.py`) and
the environment (`env.py`) read its fields, never the variant's name.  A new variant is one record
here, the name in `config.Dynamics`, and a test of what it models (tests/test_peg_dynamics.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

FLANGE_MASS_KG = 10.0                # effective arm inertia seen by the Cartesian servo
# `damped`: ω_n = 25 rad/s, critically damped: the flange lags its target by ~1 control step.
DAMPED_SERVO = (6250.0, 500.0)       # (kp N/m, kv N·s/m)
# The authors' arm: the tip's response to a step of its Cartesian target, measured on their
# simulator (docs/task-variants.md), is second order; fitted ω_n 14.8 rad/s, ζ 0.54 along x and
# 9.7 rad/s, ζ 0.28 along y (overshoot 11 % and 37 %), 12.7 rad/s, ζ 0.44 along z.  The planar
# servo takes the joint x/y fit, so the arm stays isotropic: about 43 % of a step arrives within
# it, the tip overshoots by 26 % two steps later.  (ω_n, ζ) per axis; gains = M ω², 2 ζ ω M.
AUTHORS_ARM_XY = (11.0, 0.39)
AUTHORS_ARM_Z = (12.7, 0.44)
# Their arm is torque-limited (±150 N·m at the shoulder, ±28 N·m at the wrist joints, whose lever
# to the peg end is about 0.2 m), and a UR e-Series' default safety limit on the tool force is
# 150 N: the flange servo pushes at most this hard along each axis, not the 1 kN that an
# unbounded servo reached with its target driven into the plate.
AUTHORS_ARM_FORCE_LIMIT_N = 150.0
WRIST_PRELOAD_N = 5.8                # reference: the adapter pressed onto the flange
REST_HEIGHT_M = 0.03                 # the authors' arm at rest: peg end 28.5-34.5 mm above the plate
TOOL_OFFSET_M = 0.0017               # the authors' peg end hangs this far off the arm tip, at rest
RESET_STEPS = 5                      # the authors' reset: this many steps of one random action
START_RADIUS_M = 0.05                # `damped`: the tip starts uniform in this disk ...
START_LIFT_M = (0.05, 0.12)          # ... this high, at rest

Servo = tuple[float, float]


def second_order(omega: float, zeta: float) -> Servo:
    """(kp, kv) that give the flange this natural frequency and damping ratio."""
    return FLANGE_MASS_KG * omega * omega, 2.0 * zeta * omega * FLANGE_MASS_KG


@dataclass(frozen=True)
class Variant:
    """One dynamics variant: the arm, the wrist's preload, the action's cap and the reset."""

    servo: tuple[Servo, Servo, Servo]    # the flange's x, y and z position servos
    force_limit_n: float | None          # the servo's saturation; None: unbounded
    wrist_preload_n: float | None        # the adapter pressed onto the flange (a compression
    #                                      stop with this preload); None: neither
    step_cap: Literal["ball", "disk"]    # the action's norm cap: the whole step, or its planar part
    start_radius_m: float                # the tip starts uniform in this disk about the axis ...
    start_height_m: tuple[float, float]  # ... at a height uniform in this range (fixed: no draw)
    tool_offset_m: float                 # the peg end off the arm tip, in a random direction
    lift_steps: int                      # the reset's steps of one random action with δz ≥ 0
    always_draws_hole_error: bool        # draws the hidden hole's error even when it is off, so
    #                                      that its committed runs replay their random streams

    @property
    def fixed_start(self) -> bool:
        return self.start_radius_m == 0.0 and self.start_height_m[0] == self.start_height_m[1]


VARIANTS: dict[str, Variant] = {
    # The arm, the reset and the wrist of the authors' simulator: an arm that lags its
    # integrating Cartesian target, a reset that lifts the arm with one random action.
    "authors": Variant(
        servo=(second_order(*AUTHORS_ARM_XY), second_order(*AUTHORS_ARM_XY),
               second_order(*AUTHORS_ARM_Z)),
        force_limit_n=AUTHORS_ARM_FORCE_LIMIT_N, wrist_preload_n=WRIST_PRELOAD_N,
        step_cap="ball", start_radius_m=0.0, start_height_m=(REST_HEIGHT_M, REST_HEIGHT_M),
        tool_offset_m=TOOL_OFFSET_M, lift_steps=RESET_STEPS, always_draws_hole_error=True),
    # symrl's first task: a well-damped arm, the wrist at rest at a random start.
    "damped": Variant(
        servo=(DAMPED_SERVO,) * 3, force_limit_n=None, wrist_preload_n=None, step_cap="disk",
        start_radius_m=START_RADIUS_M, start_height_m=START_LIFT_M, tool_offset_m=0.0,
        lift_steps=0, always_draws_hole_error=False),
}
