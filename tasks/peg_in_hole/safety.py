"""Hard safety limits that every robot backend enforces on itself, and the fault they raise.

These sit outside the task's soft limits (the force penalty, the allowed distance): the task
never asks for more than they allow, so a fault means something went wrong (a policy pressing
too hard, a bad calibration, a bug).  A violated limit stops the robot first, then raises.  The
workspace is a vertical cylinder about the hole axis, not a box: a box is not invariant under
the rotations of R3, R5 or R6, so ending episodes at its walls would break the task's symmetry.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from symrl.errors import SpecError, SymrlError


class SafetyFault(SymrlError):
    """A safety limit was violated; the robot was stopped before this was raised."""


@dataclass(frozen=True)
class SafetyLimits:
    """The backend's hard limits, in the hole frame (metres, newtons).

    max_force_n: the filtered, tared F/T force norm, checked at every sensor sample (500 Hz).
    workspace_radius_m, workspace_z_m: the tip target stays within this distance of the hole axis
      and this height range (the plate's top surface is z = 0).
    max_step_m: the norm of one commanded tip displacement; per control step of 0.1 s, so
      0.012 m is 12 cm/s.
    """

    max_force_n: float = field(default=40.0, metadata={"gt": 0.0, "max": 500.0})
    workspace_radius_m: float = field(default=0.1, metadata={"gt": 0.0, "max": 1.0})
    workspace_z_m: tuple[float, float] = (-0.05, 0.1)
    max_step_m: float = field(default=0.012, metadata={"gt": 0.0, "max": 0.1})

    def __post_init__(self) -> None:
        low, high = self.workspace_z_m
        if not low < 0.0 < high:
            raise SpecError(f"params.safety.workspace_z_m: expected [low, high] with low < 0 < high "
                            f"(the plate's surface is z = 0), got [{low}, {high}]")


class SafetyGuard:
    """Checks commands and readings against the limits; on a violation it calls `stop`, stays
    stopped (every later move is refused) until `rearm`, and raises SafetyFault naming the limit."""

    def __init__(self, limits: SafetyLimits, stop: Callable[[], None]) -> None:
        self.limits = limits
        self._stop = stop
        self.stopped = False

    def rearm(self) -> None:
        self.stopped = False

    def check_running(self) -> None:
        if self.stopped:
            raise SafetyFault("safety: the robot was stopped by a safety limit; reset it before "
                              "moving again")

    def check_step(self, delta_m: np.ndarray) -> None:
        step = float(np.linalg.norm(delta_m))
        if not step <= self.limits.max_step_m:   # also refuses NaN
            self._fault(f"max_step_m: a step of {step * 1000:.2f} mm exceeds "
                        f"{self.limits.max_step_m * 1000:.2f} mm")

    def check_target(self, tip_m: np.ndarray) -> None:
        radius = float(np.hypot(tip_m[0], tip_m[1]))
        low, high = self.limits.workspace_z_m
        if not radius <= self.limits.workspace_radius_m:
            self._fault(f"workspace_radius_m: a target {radius * 1000:.1f} mm from the hole axis "
                        f"exceeds {self.limits.workspace_radius_m * 1000:.1f} mm")
        if not low <= tip_m[2] <= high:
            self._fault(f"workspace_z_m: a target at z = {tip_m[2] * 1000:.1f} mm is outside "
                        f"[{low * 1000:.1f}, {high * 1000:.1f}] mm")

    def check_force(self, force_n: np.ndarray) -> None:
        magnitude = float(np.linalg.norm(force_n))
        if not magnitude <= self.limits.max_force_n:
            self._fault(f"max_force_n: |f| = {magnitude:.1f} N exceeds {self.limits.max_force_n:g} N")

    def _fault(self, message: str) -> None:
        self.stopped = True
        self._stop()
        raise SafetyFault(f"safety limit {message}; motion stopped")
