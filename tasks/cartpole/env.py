"""Cart-pole's dm_control environment: `dm_control.suite.cartpole` (its model, physics accessors,
reset distribution and smooth reward as they are), changing only what the agent observes:

  "pomdp" (3-D): cart position, cos θ, sin θ.  No velocities, so acting well needs memory.
  "state" (5-D): the same, then cart velocity and pole angular velocity (for SAC-State).

Episodes never terminate; the time limit truncates them (discount 1), as in dm_control.
"""

from __future__ import annotations

import numpy as np
from dm_control.rl import control
from dm_control.suite import cartpole
from dm_env import specs

from symrl.tasks.cartpole.config import CartpoleConfig

OBS_DIM = 3
STATE_DIM = 5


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
        dim = OBS_DIM if self._observation == "pomdp" else STATE_DIM
        return specs.Array((dim,), np.float64, name=self._observation)


def make_env(config: CartpoleConfig, seed: int, observation: str) -> control.Environment:
    """A dm_control Environment; its randomness is `env.task.random` (a RandomState)."""
    physics = cartpole.Physics.from_xml_string(*cartpole.get_model_and_assets())
    task = MirrorCartpole(config.swing_up, observation, np.random.RandomState(seed))
    control_timestep = config.action_repeat * physics.timestep()
    # Half a step short of the limit, so float division cannot add a step.
    time_limit = (config.max_episode_steps - 0.5) * control_timestep
    return control.Environment(physics, task, time_limit=time_limit,
                               n_sub_steps=config.action_repeat)
