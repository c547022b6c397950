"""Cart-pole from dm_control's suite as a symmetric POMDP: positions only, mirror symmetry Z2.

Wraps `dm_control.suite.cartpole` (its model, physics accessors, reset distribution and smooth
reward are used as they are) and changes only what the agent observes:

  "pomdp" (3-D): cart position, cos θ, sin θ.  No velocities, so acting well needs memory.
  "state" (5-D): the same, then cart velocity and pole angular velocity (for SAC-State).

Symmetry: the mirror x → −x, θ → −θ, a → −a is Z2 acting on a line (1×1 generator [[-1]]).
Cart position and action are vectors, cos θ a scalar, sin θ a pseudoscalar.  The model (a
symmetric slider range ±1.8 m), the reset distributions (zero-mean uniform/normal; swing-up
starts at θ = π + ε, whose mirror −π − ε is the same pole position) and the reward (it depends
on cos θ, |x|, |a| and |θ̇| only) are all mirror invariant, so the group is exact.

Episodes never terminate; the time limit truncates them (discount 1), as in dm_control.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from dm_control.rl import control
from dm_control.suite import cartpole
from dm_env import specs

from symrl.errors import SpecError, SymmetryError
from symrl.groups import FiniteGroup
from symrl.reps import Layout

OBS_LAYOUT = Layout.of([("cart", "vector", 1), ("cos", "scalar", 1), ("sin", "pseudoscalar", 1)])
ACTION_LAYOUT = Layout.of([("force", "vector", 1)])
STATE_DIM = 5


@dataclass(frozen=True)
class CartpoleConfig:
    """swing_up: start hanging down (dm_control's swingup) instead of near upright (balance).

    action_repeat: physics steps (0.01 s each) per control step; max_episode_steps counts
    control steps, so an episode lasts max_episode_steps × action_repeat × 0.01 s.
    """

    swing_up: bool = False
    max_episode_steps: int = field(default=1000, metadata={"min": 1, "max": 100_000})
    action_repeat: int = field(default=1, metadata={"min": 1, "max": 100})


class MirrorCartpole(cartpole.Balance):
    """dm_control's Balance task with a flat position-only (or position+velocity) observation."""

    def __init__(self, swing_up: bool, observation: str, random: np.random.RandomState) -> None:
        super().__init__(swing_up=swing_up, sparse=False, random=random)
        self._observation = observation

    def get_observation(self, physics: cartpole.Physics) -> np.ndarray:
        position = physics.bounded_position()
        return position if self._observation == "pomdp" else np.concatenate(
            [position, physics.velocity()])

    def observation_spec(self, physics: cartpole.Physics) -> specs.Array:
        dim = OBS_LAYOUT.dim if self._observation == "pomdp" else STATE_DIM
        return specs.Array((dim,), np.float64, name=self._observation)


class CartpoleTask:
    """The symrl Task: layouts, a seeded env factory, the exact Z2 check, the state transform."""

    obs_layout = OBS_LAYOUT
    action_layout = ACTION_LAYOUT
    state_dim = STATE_DIM

    def __init__(self, config: CartpoleConfig) -> None:
        self.config = config
        self.max_episode_steps = config.max_episode_steps

    def return_bounds(self, gamma: float) -> tuple[float, float]:
        """dm_control's cartpole rewards lie in [0, 1] at every step, and episodes only truncate."""
        return 0.0, 1.0 / (1.0 - gamma) if gamma < 1.0 else math.inf

    def make_env(self, seed: int, observation: str = "pomdp") -> control.Environment:
        """A dm_control Environment; its randomness is `env.task.random` (a RandomState)."""
        if observation not in ("pomdp", "state"):
            raise SpecError(f"observation: expected 'pomdp' or 'state', got {observation!r}")
        physics = cartpole.Physics.from_xml_string(*cartpole.get_model_and_assets())
        task = MirrorCartpole(self.config.swing_up, observation, np.random.RandomState(seed))
        control_timestep = self.config.action_repeat * physics.timestep()
        # Half a step short of the limit, so float division cannot add a step.
        time_limit = (self.config.max_episode_steps - 0.5) * control_timestep
        return control.Environment(physics, task, time_limit=time_limit,
                                   n_sub_steps=self.config.action_repeat)

    def check_symmetry(self, group: FiniteGroup) -> None:
        """Exact: the mirror acts on a line, so the group must be 1-D; a finite orthogonal 1-D
        group (which load_group proves) consists of [1] and [-1] only."""
        if group.dim != 1:   # name a non-identity element when there is one
            i = next((i for i in range(group.order) if i != group.identity), group.identity)
            raise SymmetryError(
                f"cartpole: group {group.name} is not a symmetry of the cart-pole: {group.label(i)} "
                f"acts on {group.dim}-D space; the mirror acts on the cart's line (expected a 1-D "
                f"group of ±1, e.g. Z2)")

    def expert(self, seed: int) -> None:
        """No scripted expert: specs use train.demos: 0 and a random warm-up."""
        return None

    @staticmethod
    def transform_physics_state(physics: cartpole.Physics, g: np.ndarray) -> None:
        """Mirror the full state in place: both joints (slider, hinge) are odd under x → −x."""
        g = np.asarray(g, dtype=np.float64)
        if g.shape != (1, 1) or abs(g[0, 0]) != 1.0:
            raise ValueError(f"cartpole: expected a 1×1 matrix [±1], got {g.tolist()}")
        sign, data = g[0, 0], physics.data
        for array in (data.qpos, data.qvel, data.qacc_warmstart, data.ctrl):
            array[:] = sign * array
        physics.forward()


def make_task(config: CartpoleConfig) -> CartpoleTask:
    return CartpoleTask(config)
