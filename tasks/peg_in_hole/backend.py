"""The robot backend: the hardware-profile task's only contact with the world.

Everything is in the hole frame (the world frame of the simulation; on a robot, the frame that
calibration puts at the hole's centre on the plate's top surface, z up).  The "tip" is where the
peg's end is when the soft wrist is relaxed: it follows the arm, not the peg.  Implementations:
`MujocoBackend` (the simulated model) and `URBackend` (a UR e-Series arm through ur_rtde).  Each
enforces its SafetyLimits itself: a violation stops the robot, then raises SafetyFault.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np


class RobotBackend(Protocol):
    def reset(self, tip_m: np.ndarray) -> None:
        """Bring the tip to this start position, settle, tare the F/T sensor, re-arm the limits."""

    def move_tip(self, delta_m: np.ndarray) -> None:
        """Move the tip target by delta (metres) over one control step (0.1 s), sampling the F/T
        sensor at its own rate; returns when the step is over."""

    def read_wrench(self) -> tuple[np.ndarray, np.ndarray]:
        """(force N, torque N·m) at the sensor before the wrist: low-pass filtered, tared at reset."""

    def read_tip(self) -> np.ndarray:
        """The tip position (metres)."""

    def emergency_stop(self) -> None:
        """Stop all motion now; moves are refused until the next reset."""
