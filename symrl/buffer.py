"""Episode replay buffer: whole episodes stored contiguously, sampled as fixed-length windows.

An episode no longer than `seq_len` is always sampled whole, from its first step, as in the paper
(`seq_len` 200).  A longer one gives a window [s, s + T) cut to the episode, with s uniform in
[-(T - 1), L - 1]: every step is then equally likely to be trained on.  (Starting windows only
inside [0, L - T] would show the last step, the one with a sparse task's reward, in one window
start of L - T + 1.)  A cut window is zero-padded (mask 0) at its end, and one that starts
mid-episode begins the recurrent state from zero: the `cpu` profile's approximation.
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
        lengths = self.lengths[episodes].astype(np.int64)
        cut = lengths > seq_len
        offsets = (rng.random(batch_size) * (lengths + seq_len - 1)).astype(np.int64) - (seq_len - 1)
        starts = np.where(cut, np.maximum(offsets, 0), 0)
        ends = np.where(cut, np.minimum(offsets + seq_len, lengths), lengths)   # exclusive
        t = starts[:, None] + np.arange(seq_len + 1)[None, :]      # observation indices
        obs_valid = t <= ends[:, None]                             # a window of n steps has n+1 obs
        t = np.minimum(t, self.max_len)
        rows = episodes[:, None]
        step_t = np.minimum(t[:, :-1], self.max_len - 1)
        mask = (t[:, :-1] < ends[:, None]).astype(np.float32)
        return Batch(obs=self.obs[rows, t] * obs_valid[..., None],
                     actions=self.actions[rows, step_t] * mask[..., None],
                     rewards=self.rewards[rows, step_t] * mask,
                     discounts=self.discounts[rows, step_t] * mask,
                     mask=mask, expert=self.expert[episodes].astype(np.float32))

    def state_dict(self) -> dict[str, Any]:
        keys = ("obs", "actions", "rewards", "discounts", "lengths", "expert")
        n = len(self)
        return {"count": self.count, **{k: getattr(self, k)[:n].copy() for k in keys}}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        n = len(state["lengths"])
        for k in ("obs", "actions", "rewards", "discounts", "lengths", "expert"):
            getattr(self, k)[:n] = state[k]
        self.count = int(state["count"])
