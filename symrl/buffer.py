"""Episode replay buffer: whole episodes stored contiguously, sampled as fixed-length windows.

Windows start uniformly at random inside a uniformly chosen episode and are zero-padded (mask 0)
past its end.  A window that starts mid-episode begins the recurrent state from zero: with
`seq_len` ≥ the episode length (the paper: 200) every window is a whole episode, as in the paper;
shorter windows are the `cpu` profile's approximation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from symrl.api import Batch


@dataclass
class Episode:
    """obs (L+1, d_o), actions (L, d_a), rewards (L,), discounts (L,), expert flag."""

    obs: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    discounts: np.ndarray
    expert: bool = False

    def __len__(self) -> int:
        return len(self.actions)


class EpisodeBuffer:
    """A ring of `capacity` episodes of at most `max_len` steps (oldest dropped first)."""

    def __init__(self, capacity: int, max_len: int, obs_dim: int, action_dim: int):
        self.capacity, self.max_len = capacity, max_len
        self.obs = np.zeros((capacity, max_len + 1, obs_dim), np.float32)
        self.actions = np.zeros((capacity, max_len, action_dim), np.float32)
        self.rewards = np.zeros((capacity, max_len), np.float32)
        self.discounts = np.zeros((capacity, max_len), np.float32)
        self.lengths = np.zeros(capacity, np.int32)
        self.expert = np.zeros(capacity, bool)
        self.count = 0          # episodes ever added

    def __len__(self) -> int:
        return min(self.count, self.capacity)

    @property
    def steps(self) -> int:
        return int(self.lengths[: len(self)].sum())

    def add(self, episode: Episode) -> None:
        n = len(episode)
        if not 1 <= n <= self.max_len:
            raise ValueError(f"episode of {n} steps does not fit a buffer of {self.max_len}-step episodes")
        i = self.count % self.capacity
        for name in ("obs", "actions", "rewards", "discounts"):
            getattr(self, name)[i] = 0.0
        self.obs[i, : n + 1] = episode.obs
        self.actions[i, :n] = episode.actions
        self.rewards[i, :n] = episode.rewards
        self.discounts[i, :n] = episode.discounts
        self.lengths[i] = n
        self.expert[i] = episode.expert
        self.count += 1

    def sample(self, rng: np.random.Generator, batch_size: int, seq_len: int) -> Batch:
        """B windows of `seq_len` steps: obs (B, T+1, d_o), actions (B, T, d_a), ... mask (B, T)."""
        episodes = rng.integers(0, len(self), size=batch_size)
        lengths = self.lengths[episodes]
        starts = (rng.random(batch_size) * np.maximum(lengths - seq_len + 1, 1)).astype(np.int64)
        t = starts[:, None] + np.arange(seq_len + 1)[None, :]      # observation indices
        obs_valid = t <= lengths[:, None]                          # an episode has L+1 obs
        t = np.minimum(t, self.max_len)
        rows = episodes[:, None]
        step_t = np.minimum(t[:, :-1], self.max_len - 1)
        mask = (t[:, :-1] < lengths[:, None]).astype(np.float32)
        return Batch(obs=self.obs[rows, t] * obs_valid[..., None],
                     actions=self.actions[rows, step_t] * mask[..., None],
                     rewards=self.rewards[rows, step_t] * mask,
                     discounts=self.discounts[rows, step_t] * mask,
                     mask=mask)

    def state_dict(self) -> dict[str, Any]:
        keys = ("obs", "actions", "rewards", "discounts", "lengths", "expert")
        n = len(self)
        return {"count": self.count, **{k: getattr(self, k)[:n].copy() for k in keys}}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        n = len(state["lengths"])
        for k in ("obs", "actions", "rewards", "discounts", "lengths", "expert"):
            getattr(self, k)[:n] = state[k]
        self.count = int(state["count"])
