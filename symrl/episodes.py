"""The one episode recorder: the runner's rollouts, `symrl demos` and teleoperation all run and
record an episode here, so they share one success rule, one divergence rule and one file format.

A recording, in memory and on disk (one `.npz` per episode, written atomically):
    obs       (L+1, obs_dim)    the flat observations o_0 … o_L (float64)
    state     (L+1, state_dim)  the env's privileged state at each o_t (`env.state_observation()`,
                                for SAC-State); (L+1, 0) where the env has none (a robot)
    actions   (L, act_dim)      as the policy gave them and the env received them
    rewards   (L,)
    discounts (L,)              0 where the step terminated the episode, 1 otherwise
    expert    ()                True: recorded by a demonstrator (files only)
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import dm_env
import numpy as np
from dm_control.rl.control import PhysicsError

from symrl import atomic_file
from symrl.buffer import Episode
from symrl.errors import DataError
from symrl.machine.timing import Stopwatch

FIELDS = ("obs", "state", "actions", "rewards", "discounts", "expert")

# (observation, previous action or None on the first step) -> action
Policy = Callable[[np.ndarray, np.ndarray | None], np.ndarray]


def flat_obs(observation: Any, dtype: Any = np.float32) -> np.ndarray:
    """dm_control returns an OrderedDict of arrays; agents see one flat float32 vector."""
    if isinstance(observation, dict):
        return np.concatenate([np.ravel(v) for v in observation.values()]).astype(dtype)
    return np.asarray(observation, dtype).ravel()


def succeeded(rewards: np.ndarray, discounts: np.ndarray) -> bool:
    """The one success rule: the episode terminated (discount 0) on a step with a positive reward.

    Why the sign and not a threshold: a task's reward is positive only on the step that
    succeeds.  The peg task pays 1 on insertion, less `force_penalty` when that step also
    presses (so an insertion under a penalty of 0.5 or more, which `> 0.5` would call a
    failure, is still positive); every other reward is 0 or a penalty, and leaving the
    workspace terminates with one of those.  Requiring termination leaves out a positive reward
    on a truncated step, a shaped reward rather than an end (cart-pole never succeeds).  A
    diverged episode ends on its last finite step, which did not terminate, so it never
    succeeds.
    """
    return bool(len(rewards) and discounts[-1] == 0.0 and rewards[-1] > 0.0)


def ended_in_success(last: dm_env.TimeStep) -> bool:
    """`succeeded` for a loop that keeps only the episode's last timestep."""
    return succeeded(np.array([last.reward]), np.array([last.discount]))


@dataclass(frozen=True)
class Recording:
    """One recorded episode (module docstring); `impossible` is what the env said its physics
    should not have reached, if anything."""

    obs: np.ndarray
    state: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    discounts: np.ndarray
    diverged: bool = False
    impossible: str | None = None

    @property
    def length(self) -> int:
        return len(self.rewards)

    @property
    def success(self) -> bool:
        return succeeded(self.rewards, self.discounts)

    @property
    def ret(self) -> float:
        """The undiscounted return, summed in step order."""
        return float(sum(self.rewards.tolist()))

    @property
    def episode(self) -> Episode | None:
        """The replay buffer's float32 view, or None for an episode without steps."""
        if not self.length:
            return None
        return Episode(self.obs.astype(np.float32), self.actions.astype(np.float32),
                       self.rewards.astype(np.float32), self.discounts.astype(np.float32))

    def save(self, path: str | Path, expert: bool = True) -> Path:
        """Write the episode to `path` atomically (a kill leaves whole files only)."""
        out = Path(path)
        if not self.length:
            raise DataError(f"{out}: the episode diverged on its first step, nothing to save")
        atomic_file.save_npz(out, {"obs": self.obs, "state": self.state, "actions": self.actions,
                                   "rewards": self.rewards, "discounts": self.discounts,
                                   "expert": np.array(expert)})
        return out


def rollout(env: dm_env.Environment, policy: Policy, reset: Callable[[], None] = lambda: None,
            observe: Callable[[dm_env.Environment], None] = lambda env: None,
            watch: Stopwatch | None = None) -> Recording:
    """Run and record one episode.  A diverging simulation (PhysicsError, a non-finite
    observation, or the env's own `diverged` flag) ends the episode and drops the broken step: it
    is reported (`diverged`), never raised, and never recorded as a terminal transition.
    `reset()` runs after the env's reset (a recurrent policy's carry); `observe(env)` sees every
    state (e.g. to render); `watch` times the policy ("acting") and the env ("simulation")."""
    watch = watch or Stopwatch()
    state_of = getattr(env, "state_observation", None) or (lambda: np.zeros(0))
    ts = env.reset()
    reset()
    observe(env)
    obs, states = [flat_obs(ts.observation, np.float64)], [state_of()]
    actions, rewards, discounts = [], [], []
    diverged = False
    while not ts.last():
        with watch("acting"):
            action = np.asarray(policy(obs[-1], actions[-1] if actions else None))
        try:
            with watch("simulation"):
                ts = env.step(action)
            next_obs = flat_obs(ts.observation, np.float64)
        except PhysicsError:
            diverged = True
            break
        if getattr(env, "diverged", False) or not np.all(np.isfinite(next_obs)):
            diverged = True   # tasks that catch their own instability say so with env.diverged
            break
        observe(env)
        obs.append(next_obs)
        states.append(state_of())
        actions.append(action)
        rewards.append(float(ts.reward))
        discounts.append(float(ts.discount))
    action_shape = env.action_spec().shape
    return Recording(np.stack(obs), np.stack(states).astype(np.float64),
                     np.reshape(actions, (len(actions), *action_shape)),
                     np.array(rewards, np.float64), np.array(discounts, np.float64), diverged,
                     getattr(env, "impossible", None))
