"""Demonstrations by teleoperation: key or stick input → δ, one episode → a symrl demo `.npz`.

The operator drives the same environment the agent learns in (`symrl.episodes` format), so the
demonstrations have the agent's action limits, safety limits, rewards and episode ends; on a
robot, that is the same backend as well.  Reading the device is the caller's part
(docs/real-robot.md shows a terminal keyboard and a pygame gamepad).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable, Mapping, Sequence

import dm_env
import numpy as np

from symrl import episodes

# Hole-frame directions: a/d −x/+x, s/w −y/+y, f/r down/up; anything else is a pause.
KEY_BINDINGS: Mapping[str, tuple[float, float, float]] = {
    "a": (-1.0, 0.0, 0.0), "d": (1.0, 0.0, 0.0), "s": (0.0, -1.0, 0.0), "w": (0.0, 1.0, 0.0),
    "f": (0.0, 0.0, -1.0), "r": (0.0, 0.0, 1.0)}
STICK_DEADZONE = 0.1


def action_from_keys(keys: Iterable[str], speed: float = 0.5,
                     bindings: Mapping[str, tuple[float, float, float]] = KEY_BINDINGS) -> np.ndarray:
    """The action for the keys held: the sum of their directions times `speed` (a fraction of
    the largest step), each axis clipped to [-1, 1]; unbound keys add nothing."""
    action = sum((np.asarray(bindings[k], dtype=np.float64) for k in keys if k in bindings),
                 np.zeros(3))
    return np.clip(speed * action, -1.0, 1.0)


def action_from_axes(axes: Sequence[float], deadzone: float = STICK_DEADZONE) -> np.ndarray:
    """A gamepad's (x, y, z) axes in [-1, 1] as an action.  Inside the dead zone an axis reads
    0, so a stick at rest never drifts the robot; beyond it the axis is rescaled to reach ±1."""
    axes = np.clip(np.asarray(axes, dtype=np.float64), -1.0, 1.0)
    if axes.shape != (3,):
        raise ValueError(f"expected 3 axes (x, y, z), got shape {axes.shape}")
    live = np.abs(axes) > deadzone
    return np.where(live, np.sign(axes) * (np.abs(axes) - deadzone) / (1.0 - deadzone), 0.0)


@dataclass(frozen=True)
class RecordedEpisode:
    path: Path
    length: int
    success: bool


def record_episode(env: dm_env.Environment, next_action: Callable[[np.ndarray], np.ndarray],
                   path: str | Path) -> RecordedEpisode:
    """Run one episode with `next_action(observation) -> action` and save it to `path` as a
    demonstration.  Failed episodes are saved too; the runner loads only successful ones."""
    recording = episodes.rollout(
        env, lambda obs, prev: np.asarray(next_action(obs), dtype=np.float64))
    return RecordedEpisode(recording.save(path), recording.length, recording.success)
