"""Test-only plugins without MuJoCo or JAX, for spec, CLI and runner tests.

A point on the plane starts on a circle and must reach the unit disc at the origin; it observes
its position (a vector) and its distance (a scalar).  Every planar orthogonal group is a
symmetry, so any 2-D group passes `check_symmetry`; an expert walks straight to the goal.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import dm_env
import numpy as np
from dm_env import specs

from symrl import registry
from symrl.errors import SymmetryError
from symrl.groups import FiniteGroup
from symrl.reps import Layout


@dataclass(frozen=True)
class PointConfig:
    start_radius: float = field(default=0.6, metadata={"gt": 0.0})
    step_size: float = field(default=0.1, metadata={"gt": 0.0})
    goal_radius: float = field(default=0.15, metadata={"gt": 0.0})
    max_steps: int = field(default=30, metadata={"min": 1})
    diverge_every: int = field(default=0, metadata={"min": 0})   # every k-th episode blows up
    impossible_every: int = field(default=0, metadata={"min": 0})   # ... reaches an impossible state


class PointEnv(dm_env.Environment):
    def __init__(self, config: PointConfig, seed: int, observation: str):
        self.config, self.random, self.observation = config, np.random.default_rng(seed), observation
        self.pos, self.t, self.episodes = np.zeros(2), 0, 0
        self.impossible: str | None = None

    def _obs(self) -> np.ndarray:
        return np.concatenate([self.pos, [np.linalg.norm(self.pos)]]).astype(np.float32)

    def reset(self) -> dm_env.TimeStep:
        angle = self.random.uniform(0, 2 * np.pi)
        self.pos = self.config.start_radius * np.array([np.cos(angle), np.sin(angle)])
        self.t = 0
        self.episodes += 1
        self.impossible = None
        return dm_env.restart(self._obs())

    def step(self, action) -> dm_env.TimeStep:
        a = np.clip(np.asarray(action, dtype=np.float64), -1, 1)
        a = a / max(1.0, float(np.linalg.norm(a)))
        self.pos = self.pos + self.config.step_size * a
        self.t += 1
        k = self.config.diverge_every
        if k and self.episodes % k == 0 and self.t == 3:
            self.pos = np.full(2, np.nan)   # a simulated instability
        k = self.config.impossible_every
        if k and self.episodes % k == 0 and self.t == 3:
            self.impossible = "the point inside a wall"   # as the peg task's solidity guard says
        if np.linalg.norm(self.pos) < self.config.goal_radius:
            return dm_env.termination(1.0, self._obs())
        if self.t >= self.config.max_steps:
            return dm_env.truncation(0.0, self._obs())
        return dm_env.transition(0.0, self._obs())

    def state_observation(self) -> np.ndarray:
        """The privileged state that demonstrations record: here the observation itself."""
        return self._obs()

    def observation_spec(self):
        return specs.Array((3,), np.float32, "observation")

    def action_spec(self):
        return specs.BoundedArray((2,), np.float32, -1.0, 1.0, "action")


class PointTask:
    obs_layout = Layout.of([("pos", "vector", 2), ("dist", "scalar", 1)])
    action_layout = Layout.of([("move", "vector", 2)])
    state_dim = 3

    def __init__(self, config: PointConfig):
        self.config = config
        self.max_episode_steps = config.max_steps

    def make_env(self, seed: int, observation: str = "pomdp") -> PointEnv:
        return PointEnv(self.config, seed, observation)

    def check_symmetry(self, group: FiniteGroup) -> None:
        if group.dim != 2:
            raise SymmetryError(f"point: group {group.name} acts on {group.dim}-D space, expected 2-D")

    def expert(self, seed: int):
        rng = np.random.default_rng(seed)

        def policy(env: PointEnv) -> np.ndarray:
            direction = -env.pos / max(np.linalg.norm(env.pos), 1e-9)
            return (direction + 0.1 * rng.normal(size=2)).astype(np.float32)
        return policy


registry.register_task("fake_point", PointConfig, PointTask, doc="test-only point task")


@dataclass(frozen=True)
class FakeAgentConfig:
    batch_size: int = field(default=32, metadata={"min": 1})
    seq_len: int = field(default=200, metadata={"min": 1})
    lr: float = field(default=3e-4, metadata={"gt": 0.0})
    squash: str = "tanh"


registry.register_agent("fake_agent", FakeAgentConfig, lambda config, spaces: None,
                        doc="test-only: validates params, cannot learn")
