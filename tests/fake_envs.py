"""Tiny dm_env environments and helpers for agent and runner tests (no MuJoCo).

Actions are float arrays in [-1, 1]; episodes end with discount 0 on termination.
"""

from __future__ import annotations

from typing import Any

import dm_env
import jax
import numpy as np
from dm_env import specs

from symrl.api import Batch, Spaces
from symrl.groups import load_group
from symrl.reps import Layout


class Bandit(dm_env.Environment):
    """One step: observe [1], act a ∈ [-1, 1]^d, reward −Σ(a − target)², terminate."""

    def __init__(self, target: float = 0.5, action_dim: int = 1, seed: int = 0):
        self.target, self.action_dim = target, action_dim

    def reset(self) -> dm_env.TimeStep:
        return dm_env.restart(np.ones(1, np.float32))

    def step(self, action) -> dm_env.TimeStep:
        reward = -float(np.sum((np.asarray(action) - self.target) ** 2))
        return dm_env.termination(reward, np.ones(1, np.float32))

    def observation_spec(self):
        return specs.Array((1,), np.float32, "obs")

    def action_spec(self):
        return specs.BoundedArray((self.action_dim,), np.float32, -1.0, 1.0, "action")


class CueMemory(dm_env.Environment):
    """Remember a cue: obs = [cue, query]; the cue (±1) shows only at t = 0, the query flag only
    at the last step, where the reward is a₀·cue and the episode terminates.  A memoryless
    policy earns 0 on average; one that remembers earns 1."""

    def __init__(self, delay: int = 2, seed: int = 0):
        self.delay, self.rng = delay, np.random.default_rng(seed)
        self.t, self.cue = 0, 1.0

    def _obs(self) -> np.ndarray:
        cue = self.cue if self.t == 0 else 0.0
        return np.array([cue, float(self.t == self.delay)], np.float32)

    def reset(self) -> dm_env.TimeStep:
        self.t, self.cue = 0, float(self.rng.choice([-1.0, 1.0]))
        return dm_env.restart(self._obs())

    def step(self, action) -> dm_env.TimeStep:
        if self.t == self.delay:
            return dm_env.termination(float(np.asarray(action)[0]) * self.cue, self._obs())
        self.t += 1
        return dm_env.transition(0.0, self._obs())

    def observation_spec(self):
        return specs.Array((2,), np.float32, "obs")

    def action_spec(self):
        return specs.BoundedArray((1,), np.float32, -1.0, 1.0, "action")


def scalar_spaces(obs_dim: int, action_dim: int, group: str = "trivial") -> Spaces:
    """Spaces whose fields are all scalars (no symmetry acts on them)."""
    return Spaces.build(Layout.of([("obs", "scalar", obs_dim)]),
                        Layout.of([("action", "scalar", action_dim)]), load_group(group))


def run_episode(env: dm_env.Environment, agent: Any, state: Any, key: jax.Array,
                deterministic: bool = False) -> dict[str, np.ndarray]:
    """One episode with agent.act: obs (T+1, d_o), actions (T, d_a), rewards, discounts (T,)."""
    ts = env.reset()
    carry, prev = agent.initial_carry(), np.zeros(env.action_spec().shape, np.float32)
    obs, actions, rewards, discounts = [ts.observation], [], [], []
    while not ts.last():
        key, k = jax.random.split(key)
        action, carry = agent.act(state, carry, ts.observation, prev, k, deterministic)
        prev = np.asarray(action, np.float32)
        ts = env.step(prev)
        obs.append(ts.observation)
        actions.append(prev)
        rewards.append(ts.reward)
        discounts.append(ts.discount)
    f32 = lambda x: np.asarray(x, np.float32)
    return dict(obs=f32(obs), actions=f32(actions), rewards=f32(rewards),
                discounts=f32(discounts))


def episodes_to_batch(episodes: list[dict[str, np.ndarray]], steps: int) -> Batch:
    """Zero-pad episodes (windows from their start) to `steps` and stack them into a Batch."""
    n, d_o, d_a = len(episodes), episodes[0]["obs"].shape[-1], episodes[0]["actions"].shape[-1]
    obs = np.zeros((n, steps + 1, d_o), np.float32)
    act = np.zeros((n, steps, d_a), np.float32)
    rew, disc, mask = (np.zeros((n, steps), np.float32) for _ in range(3))
    for b, ep in enumerate(episodes):
        t = min(len(ep["actions"]), steps)
        obs[b, :t + 1], act[b, :t] = ep["obs"][:t + 1], ep["actions"][:t]
        rew[b, :t], disc[b, :t], mask[b, :t] = ep["rewards"][:t], ep["discounts"][:t], 1.0
    return Batch(obs, act, rew, disc, mask)
