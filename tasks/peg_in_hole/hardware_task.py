"""`PegInHoleHardwareTask`: the peg task under the paper's real-robot protocol (§VI).

The same parts, layouts, exact symmetry proof and largest-group search as `PegInHoleTask`; a
different environment (`HardwareEnv`, which meets the world only through a RobotBackend) and the
F/T sensor before the wrist.  It is a task of its own (`peg_in_hole_hardware`) rather than an
option of `peg_in_hole`, so the default task's resolved params, and with them the demo caches
and resumable run directories made with it, stay exactly as they are.
"""

from __future__ import annotations

import math
from typing import Callable

import dm_env
import numpy as np

from symrl.errors import SpecError
from symrl.tasks.peg_in_hole import env as peg_env, ft_filter, model as mdl, ur_backend
from symrl.tasks.peg_in_hole.config import PegInHoleHardwareConfig
from symrl.tasks.peg_in_hole.expert import ScriptedExpert
from symrl.tasks.peg_in_hole.hardware_env import HardwareEnv
from symrl.tasks.peg_in_hole.mujoco_backend import MujocoBackend
from symrl.tasks.peg_in_hole.task import PegInHoleTask, check_observation


class PegInHoleHardwareTask(PegInHoleTask):
    """The hardware profile for one part; one robot connection shared by all its environments."""

    def __init__(self, config: PegInHoleHardwareConfig) -> None:
        super().__init__(config)
        mdl.add_flange_ft_sensor(self.mjcf_model, ft_filter.STATE_SIZE)
        self._robot: ur_backend.URBackend | None = None
        # Whether an env is a simulation: the runner probes a simulated env's cost, never a robot.
        self.simulated = config.backend != "ur"

    def make_env(self, seed: int, observation: str = "pomdp") -> HardwareEnv:
        """A seeded env on a fresh simulated backend, or on the (one) connected robot."""
        check_observation(observation)
        config = self.config
        if config.backend == "ur":
            if observation == "state":
                raise SpecError("observation: a real robot has no privileged 'state' observation")
            backend = self._robot = self._robot or ur_backend.connect(
                ur_backend.load_calibration(config.calibration), config.safety, config.n_substeps,
                1.0 / mdl.TIMESTEP_S, config.ft_cutoff_hz)
        else:
            backend = MujocoBackend(peg_env.make_physics(self.mjcf_model), config.safety,
                                    config.n_substeps, config.ft_cutoff_hz, config.ft_sensor,
                                    config.tare)
        return HardwareEnv(backend, config, self.geometry.hole.inradius,
                           self.geometry.hole.circumradius, seed, observation)

    def expert(self, seed: int) -> Callable[[dm_env.Environment], np.ndarray] | None:
        """The scripted expert under this profile's action steps; none on a robot (record
        demonstrations by teleoperation: docs/real-robot.md)."""
        if self.config.backend == "ur":
            return None
        steps = (self.config.step_xy_m, self.config.step_xy_m, self.config.step_z_m)
        return ScriptedExpert(np.random.default_rng(seed), self.geometry.hole.circumradius,
                              self.config.expert_style, steps)

    def return_bounds(self, gamma: float) -> tuple[float, float]:
        """Force penalties may recur to the end; one out-of-bounds penalty ends the episode."""
        if gamma >= 1.0:
            return -math.inf, 1.0
        return -self.config.force_penalty / (1.0 - gamma) - self.config.out_of_bounds_penalty, 1.0


def make_hardware_task(config: PegInHoleHardwareConfig) -> PegInHoleHardwareTask:
    return PegInHoleHardwareTask(config)
