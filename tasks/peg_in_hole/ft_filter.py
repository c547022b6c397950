"""The F/T signal path of the paper's robot (§VI): a low-pass filter and offset removal (tare).

A first-order low-pass filter per channel, y ← y + α (x − y) with α = 1 − exp(−2π f_c / f_s)
(50 Hz cut-off at 500 Hz sampling: α ≈ 0.47), and a tare taken at each reset, so every episode
starts from a zero reading whatever the sensor has drifted to.  The whole state is one array of
STATE_SIZE floats held by the caller: the simulated backend keeps it in MuJoCo's `userdata`, so
it is saved and restored with the physics state, and `transform_state` moves it with the group.
"""

from __future__ import annotations

import math

import numpy as np

STATE_SIZE = 12            # filtered force, filtered torque, tare force, tare torque (hole frame)
_FILTERED, _TARE = slice(0, 6), slice(6, 12)
_VECTORS, _PSEUDOVECTORS = (0, 6), (3, 9)   # where each 3-D force / torque starts


def smoothing(cutoff_hz: float, rate_hz: float) -> float:
    """α of the first-order filter with this cut-off at this sampling rate."""
    return 1.0 - math.exp(-2.0 * math.pi * cutoff_hz / rate_hz)


class WrenchFilter:
    """Filter and tare a 6-D wrench (force N, torque N·m) whose state is `state`, kept in place."""

    def __init__(self, state: np.ndarray, cutoff_hz: float, rate_hz: float) -> None:
        if state.shape != (STATE_SIZE,):
            raise ValueError(f"expected a filter state of shape ({STATE_SIZE},), got {state.shape}")
        self.state = state
        self.alpha = smoothing(cutoff_hz, rate_hz)

    def start(self, wrench: np.ndarray, tare: bool = True) -> None:
        """At rest after a reset: the filter settles on `wrench`, which becomes the offset
        (`tare=False`: no offset, the reading keeps the static load)."""
        self.state[_FILTERED] = wrench
        self.state[_TARE] = wrench if tare else 0.0

    def update(self, wrench: np.ndarray) -> None:
        self.state[_FILTERED] += self.alpha * (wrench - self.state[_FILTERED])

    def read(self) -> tuple[np.ndarray, np.ndarray]:
        """(force, torque): filtered, offset removed."""
        tared = self.state[_FILTERED] - self.state[_TARE]
        return tared[:3], tared[3:]


def transform_state(state: np.ndarray, big: np.ndarray, det: float) -> None:
    """Move a filter state by the 3×3 map `big` = diag(g, 1), in place: forces are vectors,
    torques pseudovectors (the filter is linear, so it commutes with this map)."""
    for start in _VECTORS:
        state[start:start + 3] = big @ state[start:start + 3]
    for start in _PSEUDOVECTORS:
        state[start:start + 3] = det * big @ state[start:start + 3]
