"""`CartpoleTask`: the symrl Task for cart-pole from positions only (env.py), mirror symmetry Z2.

Symmetry: the mirror x → −x, θ → −θ, a → −a is Z2 acting on a line (1×1 generator [[-1]]).
Cart position and action are vectors, cos θ a scalar, sin θ a pseudoscalar.  The model (a
symmetric slider range ±1.8 m), the reset distributions (zero-mean uniform/normal; swing-up
starts at θ = π + ε, whose mirror −π − ε is the same pole position) and the reward (it depends
on cos θ, |x|, |a| and |θ̇| only) are all mirror invariant, so the group is exact.
"""

from __future__ import annotations

import math

import numpy as np
from dm_control.rl import control
from dm_control.suite import cartpole

from symrl.errors import SpecError, SymmetryError
from symrl.groups import FiniteGroup
from symrl.reps import Layout
from symrl.tasks.cartpole import env as cartpole_env
from symrl.tasks.cartpole.config import CartpoleConfig

OBS_LAYOUT = Layout.of([("cart", "vector", 1), ("cos", "scalar", 1), ("sin", "pseudoscalar", 1)])
ACTION_LAYOUT = Layout.of([("force", "vector", 1)])


class CartpoleTask:
    """The symrl Task: layouts, a seeded env factory, the exact Z2 check, the state transform."""

    obs_layout = OBS_LAYOUT
    action_layout = ACTION_LAYOUT
    state_dim = cartpole_env.STATE_DIM

    def __init__(self, config: CartpoleConfig) -> None:
        self.config = config
        self.max_episode_steps = config.max_episode_steps

    def return_bounds(self, gamma: float) -> tuple[float, float]:
        """dm_control's cartpole rewards lie in [0, 1] at every step, and episodes only truncate."""
        return 0.0, 1.0 / (1.0 - gamma) if gamma < 1.0 else math.inf

    def make_env(self, seed: int, observation: str = "pomdp") -> control.Environment:
        """A seeded dm_control Environment (env.py); its randomness is `env.task.random`."""
        if observation not in ("pomdp", "state"):
            raise SpecError(f"observation: expected 'pomdp' or 'state', got {observation!r}")
        return cartpole_env.make_env(self.config, seed, observation)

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
