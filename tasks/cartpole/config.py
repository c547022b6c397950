"""Cart-pole's `task.params`: which suite task and how long an episode runs."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class CartpoleConfig:
    """swing_up: start hanging down (dm_control's swingup) instead of near upright (balance).

    action_repeat: physics steps (0.01 s each) per control step; max_episode_steps counts
    control steps, so an episode lasts max_episode_steps × action_repeat × 0.01 s.
    """

    swing_up: bool = False
    max_episode_steps: int = field(default=1000, metadata={"min": 1, "max": 100_000})
    action_repeat: int = field(default=1, metadata={"min": 1, "max": 100})
