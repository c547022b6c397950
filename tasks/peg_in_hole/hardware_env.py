"""The hardware-profile POMDP: a dm_env.Environment that meets the world only through a backend.

Observation, action and their layouts are the default env's (`env.py`), with per-axis action
steps.  Reward and termination (PegInHoleHardwareConfig says why each) use only what a robot
measures: the tip position and the filtered, tared F/T wrench.  Every quantity they use is
invariant under planar orthogonal maps (a distance from the hole axis or centre, a depth, a
force norm), so the task stays symmetric.  A SafetyFault from the backend ends the episode like
leaving the allowed distance; a diverging simulation ends it as in the default task.  On a
simulated backend every step is checked as in the default task (solidity.py): `impossible` and
`impossible_episodes` say whether the physics reached a state that a solid cell could not.
"""

from __future__ import annotations

import logging

import dm_env
import numpy as np
from dm_control.rl import control
from dm_env import specs

from symrl.tasks.peg_in_hole import env as peg_env, solidity
from symrl.tasks.peg_in_hole.backend import RobotBackend
from symrl.tasks.peg_in_hole.config import PegInHoleHardwareConfig
from symrl.tasks.peg_in_hole.safety import SafetyFault

_LOG = logging.getLogger(__name__)   # safety stops reach the operator's terminal, not only a counter


class HardwareEnv(dm_env.Environment):
    """One seeded episode stream on a backend; `safety_stops` counts the episodes a fault ended."""

    def __init__(self, backend: RobotBackend, config: PegInHoleHardwareConfig,
                 hole_inradius_m: float, hole_circumradius_m: float, seed: int,
                 observation: str = "pomdp") -> None:
        self.backend = backend
        self.random = np.random.RandomState(seed)
        self._config = config
        self._hole_inradius = hole_inradius_m
        self._hole_circumradius = hole_circumradius_m
        self.impossible: str | None = None
        self.impossible_episodes = 0
        self._observation = observation
        self._step_m = np.array([config.step_xy_m, config.step_xy_m, config.step_z_m])
        self._steps = 0
        self._needs_reset = True
        self.last_observation = np.zeros(peg_env.OBS_DIM)
        self.diverged = False
        self.divergences = 0
        self.safety_stops = 0
        self.last_fault: str | None = None

    @property
    def physics(self) -> peg_env.Physics:
        """The simulated backend's physics (privileged: the expert, tests, rendering)."""
        return self.backend.physics

    def state_observation(self) -> np.ndarray:
        """The privileged state on a simulated backend; empty on a robot, which has none, so
        that a teleoperated episode records the same fields there (symrl.episodes)."""
        physics = getattr(self.backend, "physics", None)
        return np.zeros(0) if physics is None else peg_env.state_observation(physics)

    def action_spec(self) -> specs.BoundedArray:
        return specs.BoundedArray((peg_env.ACTION_DIM,), np.float64, -1.0, 1.0, name="delta")

    def observation_spec(self) -> specs.Array:
        dim = peg_env.OBS_DIM if self._observation == "pomdp" else peg_env.STATE_DIM
        return specs.Array((dim,), np.float64, name=self._observation)

    def reset(self) -> dm_env.TimeStep:
        config = self._config
        self.backend.reset(peg_env.random_start(self.random, config.start_radius_m, config.start_height_m))
        self._steps, self._needs_reset, self.diverged, self.impossible = 0, False, False, None
        return dm_env.restart(self._observe(*self._read()))

    def step(self, action: np.ndarray) -> dm_env.TimeStep:
        if self._needs_reset:
            return self.reset()
        config = self._config
        self._steps += 1
        try:
            # The protocol's steps: step_xy_m in the plane (a disk: rotation invariant), step_z_m.
            self.backend.move_tip(peg_env.effective_action(action, "disk") * self._step_m)
        except SafetyFault as fault:
            self.safety_stops += 1
            self.last_fault = str(fault)
            _LOG.warning("episode ended by a safety stop: %s", fault)
            return self._end(dm_env.termination(-config.out_of_bounds_penalty,
                                                self._observe(*self._read())))
        except control.PhysicsError:
            self.diverged = True
            self.divergences += 1
            return self._end(dm_env.TimeStep(dm_env.StepType.LAST, 0.0, 0.0,
                                             self.last_observation.copy()))
        self._check_solid()
        tip, force, torque = self._read()
        observation = self._observe(tip, force, torque)
        pressing = float(np.linalg.norm(force)) > config.force_threshold_n
        inserted = not pressing and peg_env.in_hole(tip, config.insertion_depth_m, self._hole_inradius)
        outside = float(np.linalg.norm(tip)) > config.allowed_distance_m
        reward = (float(inserted) - config.force_penalty * pressing
                  - config.out_of_bounds_penalty * outside)
        if inserted or outside:
            return self._end(dm_env.termination(reward, observation))
        if self._steps >= config.max_episode_steps:
            return self._end(dm_env.truncation(reward, observation))
        return dm_env.transition(reward, observation)

    def _check_solid(self) -> None:
        """A robot's world is solid; a simulated one is checked, once an episode."""
        physics = getattr(self.backend, "physics", None)
        if physics is None or self.impossible is not None:
            return
        config = self._config
        self.impossible = solidity.violation(physics, config.hole_depth_m, self._hole_circumradius,
                                             config.plate_radius_m)
        self.impossible_episodes += self.impossible is not None

    def _end(self, timestep: dm_env.TimeStep) -> dm_env.TimeStep:
        self._needs_reset = True
        return timestep

    def _read(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Tip, force, torque: read once per step, since a robot's next reading would differ."""
        return (self.backend.read_tip(), *self.backend.read_wrench())

    def _observe(self, tip: np.ndarray, force: np.ndarray, torque: np.ndarray) -> np.ndarray:
        if self._observation == "state":
            observation = peg_env.state_observation(self.physics)
        else:
            observation = peg_env.scaled_observation(tip, force, torque)
        if np.all(np.isfinite(observation)):
            self.last_observation = observation
        return observation
