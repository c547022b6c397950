"""The memoryless controller of docs/reference-simulator.md §7 and the task variants it runs on.

Shared by memoryless_baseline.py (its tables) and variant_properties.py (the peg end's offset
under it), which imports nothing back.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from symrl.tasks.peg_in_hole import env as peg_env

VARIANTS = {"damped": {"dynamics": "damped"}, "authors": {"dynamics": "authors"},
            "hidden": {"dynamics": "authors", "hidden_state": True}}


@dataclass(frozen=True)
class Controller:
    """a_xy = clip(-gain · tip_xy / 1 cm, -1, 1); a_z = descent once |tip_xy| < tol_m, else 0."""

    gain: float
    tol_m: float = 0.004
    descent: float = -0.5

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        tip_xy = observation[:2] * peg_env.POSITION_SCALE_M
        a_xy = np.clip(-self.gain * tip_xy / peg_env.ACTION_STEP_M, -1.0, 1.0)
        a_z = self.descent if np.hypot(*tip_xy) < self.tol_m else 0.0
        return np.array([*a_xy, a_z])
