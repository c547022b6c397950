"""The simulated robot: the peg-in-hole MuJoCo model behind the RobotBackend protocol.

The F/T sensor is the one before the wrist (`model.add_flange_ft_sensor`), or, as an ablation,
the default task's one after it (between the wrist and the peg).  It is sampled at every
physics step (500 Hz) and filtered in the hole frame; the filter's state is MuJoCo `userdata`,
so saving, restoring or transforming the physics state carries it.  A diverging simulation
raises dm_control's PhysicsError, as in the default task.
"""

from __future__ import annotations

import numpy as np

from symrl.tasks.peg_in_hole import env as peg_env, ft_filter, model as mdl
from symrl.tasks.peg_in_hole.safety import SafetyGuard, SafetyLimits


# the F/T site behind each `ft_sensor` setting (model.py names its sensors <site>_force, _torque)
SENSOR_SITES = {"before_wrist": "ft_flange", "after_wrist": "ft"}


class MujocoBackend:
    """A RobotBackend on one Physics of a model that has the flange F/T sensor.

    sensor: a key of SENSOR_SITES; tare: zero the reading at each reset, as the robot does.
    """

    def __init__(self, physics: peg_env.Physics, limits: SafetyLimits, n_substeps: int,
                 cutoff_hz: float, sensor: str = "before_wrist", tare: bool = True) -> None:
        self.physics = physics
        self.guard = SafetyGuard(limits, self.emergency_stop)
        self._n_substeps = n_substeps
        self._tare = tare
        m = physics.model
        site = SENSOR_SITES[sensor]
        self._site = m.name2id(site, "site")
        self._force_adr = m.sensor_adr[m.name2id(f"{site}_force", "sensor")]
        self._torque_adr = m.sensor_adr[m.name2id(f"{site}_torque", "sensor")]
        self._flange_qpos = m.jnt_qposadr[[m.name2id(j, "joint") for j in mdl.FLANGE_JOINTS]]
        self._filter = ft_filter.WrenchFilter(physics.data.userdata, cutoff_hz, 1.0 / m.opt.timestep)

    def reset(self, tip_m: np.ndarray) -> None:
        self.guard.check_target(tip_m)
        peg_env.place_arm(self.physics, tip_m)
        self._filter.start(self._sensor_wrench(), self._tare)
        self.guard.rearm()

    def move_tip(self, delta_m: np.ndarray) -> None:
        self.guard.check_running()
        self.guard.check_step(delta_m)
        target = self.physics.data.ctrl[:3] + delta_m
        self.guard.check_target(target)
        self.physics.data.ctrl[:3] = target
        for _ in range(self._n_substeps):
            self.physics.step()   # its sensors are those of the state it started from
            self._filter.update(self._sensor_wrench())
            self.guard.check_force(self._filter.read()[0])
        self.physics.forward()   # positions and sensors of the state reached

    def read_wrench(self) -> tuple[np.ndarray, np.ndarray]:
        force, torque = self._filter.read()
        return force.copy(), torque.copy()

    def read_tip(self) -> np.ndarray:
        return self.physics.site_pos("arm_tip")

    def emergency_stop(self) -> None:
        """Hold the flange where it is: its servo target becomes its position."""
        d = self.physics.data
        d.ctrl[:3] = d.qpos[self._flange_qpos]
        self.guard.stopped = True

    def _sensor_wrench(self) -> np.ndarray:
        d = self.physics.data
        rot = d.site_xmat[self._site].reshape(3, 3)
        return np.concatenate([rot @ d.sensordata[self._force_adr:self._force_adr + 3],
                               rot @ d.sensordata[self._torque_adr:self._torque_adr + 3]])
