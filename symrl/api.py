"""The contracts between the core, the plugins and the runner.

Plugins (tasks in `tasks/`, agents in `agents/`) implement these protocols and register a
factory in `symrl.registry`; they never import the runner.  Data flows one way:
spec → resolved objects (task, group, agent) → runner.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Mapping, NamedTuple, Protocol

import dm_env
import numpy as np

from symrl.groups import FiniteGroup
from symrl.reps import Layout, regular_representation, representation


class Task(Protocol):
    """What the framework needs from a symmetric POMDP.

    obs_layout / action_layout: field layouts of the POMDP observation and of the action.
    state_dim: size of the privileged state observation (for SAC-State).
    make_env(seed, observation): a dm_env.Environment; observation is "pomdp" or "state".
      Actions are float arrays in [-1, 1]^action_dim.  Episodes end with discount 0 on
      termination and discount 1 on truncation (time limit).
    check_symmetry(group): raise SymmetryError naming the first element that is not a symmetry.
    expert(seed): a privileged scripted policy for demonstrations, or None when the task has none;
      it is called as policy(env) -> action after each time step and may read the env's state.
    An env may offer `state_observation()`, the privileged state (state_dim values) that every
      recorded episode carries (symrl.episodes); one without it (a robot) records an empty state.
    A task whose env has MuJoCo `physics` may also implement `PhysicsSymmetry`.
    A task may also find its own largest symmetry group, `symmetry_group() -> FiniteGroup`
      (proven), which `symrl check` and `symrl symmetries` report.
    A task may also declare `return_bounds(gamma) -> (lo, hi)`: bounds on every discounted return
      its rewards allow, which agents may use to keep TD targets in range (`td_clip`).
    """

    obs_layout: Layout
    action_layout: Layout
    state_dim: int
    max_episode_steps: int

    def make_env(self, seed: int, observation: str = "pomdp") -> dm_env.Environment: ...

    def check_symmetry(self, group: FiniteGroup) -> None: ...

    def expert(self, seed: int) -> Callable[[dm_env.Environment], np.ndarray] | None: ...


class PhysicsSymmetry(Protocol):
    """Optional, for `symrl.testing.assert_task_symmetry`: the group's action on the simulator.

    transform_physics_state(physics, g): replace the state of `physics` (an env's MuJoCo
    physics) by its image under the group matrix g (group.dim × group.dim), in place, then
    recompute derived quantities (physics.forward()).  It must move everything the next step
    depends on: qpos, qvel, warm-start accelerations, controls.
    """

    def transform_physics_state(self, physics: Any, g: np.ndarray) -> None: ...


@dataclass(frozen=True)
class Spaces:
    """Everything an agent needs to know about the task and its symmetry, as arrays.

    rho_obs: (|G|, obs_dim, obs_dim), rho_act: (|G|, act_dim, act_dim), regular: (|G|,|G|,|G|).
    For the state-observation variant (no known action of G on the state) the group is trivial.
    """

    obs_dim: int
    action_dim: int
    group: FiniteGroup
    obs_layout: Layout
    action_layout: Layout
    rho_obs: np.ndarray
    rho_act: np.ndarray
    regular: np.ndarray
    return_bounds: Callable[[float], tuple[float, float]] | None = None

    @classmethod
    def build(cls, obs_layout: Layout, action_layout: Layout, group: FiniteGroup,
              return_bounds: Callable[[float], tuple[float, float]] | None = None) -> "Spaces":
        return cls(obs_layout.dim, action_layout.dim, group, obs_layout, action_layout,
                   representation(obs_layout, group), representation(action_layout, group),
                   regular_representation(group), return_bounds)


class Batch(NamedTuple):
    """A batch of B episode windows of T steps (zero-padded past each episode's end).

    obs:       (B, T+1, obs_dim)   o_0 … o_T (o_{t+1} is the observation after action a_t)
    actions:   (B, T, act_dim)     a_0 … a_{T-1}
    rewards:   (B, T)              r_t for the step a_t
    discounts: (B, T)              0 where the step terminated the episode, 1 otherwise
    mask:      (B, T)              1 for real steps, 0 for padding
    expert:    (B,)                1 for a demonstration's window, 0 for the agent's own
               (None where the source does not say, e.g. synthetic test batches)
    """

    obs: Any
    actions: Any
    rewards: Any
    discounts: Any
    mask: Any
    expert: Any = None


class Agent(Protocol):
    """A pure, jit-compiled learner.  State is a pytree; nothing is hidden in the object.

    init(rng) -> state
    initial_carry() -> carry for one acting episode (recurrent state; () for MLP agents)
    act(state, carry, obs, prev_action, rng, deterministic) -> (action, carry); obs (obs_dim,)
    update(state, batch) -> (state, metrics); one jitted call; metrics is a flat dict of scalars
    """

    def init(self, rng: Any) -> Any: ...

    def initial_carry(self) -> Any: ...

    def act(self, state: Any, carry: Any, obs: Any, prev_action: Any, rng: Any,
            deterministic: bool) -> tuple[Any, Any]: ...

    def update(self, state: Any, batch: Batch) -> tuple[Any, Mapping[str, Any]]: ...
