"""`GymView`: any symrl task as a `gymnasium.Env`, so gymnasium tools (checkers, wrappers,
other libraries' agents) can run on it without knowing dm_env.

dm_env ends an episode with discount 0 on termination and discount 1 on truncation; gymnasium
has two flags for the same thing: terminated = (last step and discount 0), truncated = (last step
and discount 1, the time limit).  Observations are the runner's flat float32 vectors.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from symrl.episodes import flat_obs


class GymView(gymnasium.Env):
    """A gymnasium view of `task.make_env(seed, observation)` ("pomdp" or "state")."""

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(self, task: Any, seed: int = 0, observation: str = "pomdp") -> None:
        self.task, self.observation = task, observation
        self._env = task.make_env(seed, observation)
        dim = task.obs_layout.dim if observation == "pomdp" else task.state_dim
        self.observation_space = spaces.Box(-np.inf, np.inf, (dim,), np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (task.action_layout.dim,), np.float32)

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """A new episode; a seed rebuilds the env with it, so equal seeds give equal episodes."""
        super().reset(seed=seed)
        if seed is not None:
            self._env = self.task.make_env(seed, self.observation)
        return flat_obs(self._env.reset().observation), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        ts = self._env.step(np.asarray(action, np.float64))
        terminated = bool(ts.last() and ts.discount == 0.0)
        truncated = bool(ts.last() and not terminated)
        return flat_obs(ts.observation), float(ts.reward or 0.0), terminated, truncated, {}
