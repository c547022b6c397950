"""A UR e-Series arm (the paper's UR5e) behind the RobotBackend protocol, through ur_rtde.

NOT RUN ON A ROBOT: it is tested only against a fake RTDE interface that records its calls
(tests/test_ur_backend.py).  Read docs/real-robot.md before switching it on.

ur_rtde (`pip install 'symrl[ur]'`) is imported only by `connect`, never at import time.  A
control step streams `servoL` targets along δ at the sensor rate (500 Hz, paced by
initPeriod/waitPeriod), reading the F/T wrench at every cycle: from the robot's own sensor
(`getActualTCPForce`, base frame) or from `ft_reader`, a callable that returns the same 6 numbers.
The tool keeps the orientation it had at calibration.  A reset lifts the peg clear of the plate,
moves over the start, descends to it with moveL, then tares from a short average.  The
emergency stop is `servoStop` at a high deceleration, so the next reset can go on by itself; a
protective or emergency stop of the robot's own safety system needs a person, and reset refuses
to move until it is cleared.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import yaml

from symrl.config import build
from symrl.errors import SpecError, SymrlError
from symrl.tasks.peg_in_hole import ft_filter
from symrl.tasks.peg_in_hole.safety import SafetyFault, SafetyGuard, SafetyLimits

# servoL's speed and acceleration arguments are unused by the controller (ur_rtde's docs); the
# lookahead time and gain are its examples' values, a gentle tracking of the streamed targets.
SERVO_SPEED, SERVO_ACCELERATION = 0.5, 0.5
SERVO_LOOKAHEAD_S, SERVO_GAIN = 0.1, 300.0
STOP_DECELERATION_M_S2 = 10.0
MOVE_SPEED_M_S, MOVE_ACCELERATION_M_S2 = 0.05, 0.3   # reset moves: slow, the peg near the plate
LIFT_M = 0.05               # reset: the peg end this far above the start before moving sideways
TARE_SAMPLES = 50           # reset: 0.1 s of readings at rest, averaged for the offset
# The hole frame's axes in the tool frame: tool z points down into the hole, hole z up.
TOOL_TO_HOLE = np.diag([1.0, -1.0, -1.0])


@dataclass(frozen=True)
class URCalibration:
    """The robot and where its hole is (docs/real-robot.md, "Frames and calibration").

    host: the controller's address.  hole_pose: the TCP pose [x, y, z, rx, ry, rz] (base frame,
    metres and a rotation vector) read with the TCP at the relaxed peg end, the peg end at the
    hole's centre on the plate's top surface, and the tool x axis along the hole frame's x axis.
    """

    host: str
    hole_pose: tuple[float, float, float, float, float, float]


def load_calibration(path: str | Path) -> URCalibration:
    """Read and validate a calibration YAML file; errors name the file and the key."""
    source = str(path)
    try:
        data = yaml.safe_load(Path(path).read_text())
    except OSError as exc:
        raise SpecError(f"{source}: cannot read the calibration file ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        raise SpecError(f"{source}: not valid YAML ({str(exc).splitlines()[0]})") from None
    missing = [key for key in ("host", "hole_pose") if not isinstance(data, dict) or key not in data]
    if missing:
        raise SpecError(f"{source}: {missing[0]}: missing (a calibration has host and hole_pose)")
    return build(URCalibration, data, "", source)


def connect(calibration: URCalibration, limits: SafetyLimits, samples_per_step: int,
            rate_hz: float, cutoff_hz: float) -> "URBackend":
    """Open the RTDE control and receive interfaces to the robot and wrap them."""
    try:
        import rtde_control
        import rtde_receive
    except ImportError:
        raise SymrlError("backend 'ur' needs ur_rtde, which is not installed: "
                         "pip install 'symrl[ur]'") from None
    try:
        control = rtde_control.RTDEControlInterface(calibration.host)
        receive = rtde_receive.RTDEReceiveInterface(calibration.host)
    except RuntimeError as exc:
        raise SymrlError(f"ur: cannot connect to {calibration.host} ({exc})") from None
    return URBackend(control, receive, calibration.hole_pose, limits, samples_per_step, rate_hz,
                     cutoff_hz)


class URBackend:
    """A RobotBackend on an RTDEControlInterface and an RTDEReceiveInterface (or fakes of them)."""

    def __init__(self, control: Any, receive: Any, hole_pose: Sequence[float], limits: SafetyLimits,
                 samples_per_step: int, rate_hz: float, cutoff_hz: float,
                 ft_reader: Callable[[], Sequence[float]] | None = None) -> None:
        self._control = control
        self._receive = receive
        self._origin = np.asarray(hole_pose[:3], dtype=np.float64)
        tool = rotation_matrix(np.asarray(hole_pose[3:], dtype=np.float64))
        self._hole = tool @ TOOL_TO_HOLE           # hole axes in the base frame (columns)
        self._tool_rotvec = [float(v) for v in hole_pose[3:]]
        self._samples = samples_per_step
        self._dt = 1.0 / rate_hz
        self._read_ft = ft_reader or receive.getActualTCPForce
        self._filter = ft_filter.WrenchFilter(np.zeros(ft_filter.STATE_SIZE), cutoff_hz, rate_hz)
        self.guard = SafetyGuard(limits, self.emergency_stop)
        self._target = np.zeros(3)

    def reset(self, tip_m: np.ndarray) -> None:
        if self._receive.isProtectiveStopped() or self._receive.isEmergencyStopped():
            raise SafetyFault("ur: the robot is in a protective or emergency stop; clear it on the "
                              "teach pendant, then rerun (training resumes from its checkpoint)")
        self._control.servoStop(STOP_DECELERATION_M_S2)
        here = self.read_tip()
        travel_z = max(here[2], tip_m[2] + LIFT_M)
        for waypoint in ([here[0], here[1], travel_z], [tip_m[0], tip_m[1], travel_z], tip_m):
            waypoint = np.asarray(waypoint, dtype=np.float64)
            self.guard.check_target(waypoint)
            self._control.moveL(self._pose(waypoint), MOVE_SPEED_M_S, MOVE_ACCELERATION_M_S2)
        self.guard.rearm()
        readings = []
        for _ in range(TARE_SAMPLES):
            started = self._control.initPeriod()
            readings.append(self._wrench_sample())
            self._control.waitPeriod(started)
        self._filter.start(np.mean(readings, axis=0))
        self._target = np.asarray(tip_m, dtype=np.float64).copy()

    def move_tip(self, delta_m: np.ndarray) -> None:
        self.guard.check_running()
        self.guard.check_step(delta_m)
        target = self._target + delta_m
        self.guard.check_target(target)
        for k in range(1, self._samples + 1):
            started = self._control.initPeriod()
            self._control.servoL(self._pose(self._target + delta_m * (k / self._samples)),
                                 SERVO_SPEED, SERVO_ACCELERATION, self._dt, SERVO_LOOKAHEAD_S,
                                 SERVO_GAIN)
            self._filter.update(self._wrench_sample())
            self.guard.check_force(self._filter.read()[0])
            self._control.waitPeriod(started)
        self._target = target

    def read_wrench(self) -> tuple[np.ndarray, np.ndarray]:
        force, torque = self._filter.read()
        return force.copy(), torque.copy()

    def read_tip(self) -> np.ndarray:
        position = np.asarray(self._receive.getActualTCPPose()[:3], dtype=np.float64)
        return self._hole.T @ (position - self._origin)

    def emergency_stop(self) -> None:
        self.guard.stopped = True
        self._control.servoStop(STOP_DECELERATION_M_S2)

    def _pose(self, tip_m: np.ndarray) -> list[float]:
        """The TCP pose (base frame) that puts the tip at `tip_m` (hole frame)."""
        return [*(self._origin + self._hole @ tip_m).tolist(), *self._tool_rotvec]

    def _wrench_sample(self) -> np.ndarray:
        wrench = np.asarray(self._read_ft(), dtype=np.float64)
        if wrench.shape != (6,):
            raise SymrlError(f"ur: the F/T reader returned shape {wrench.shape}, expected 6 numbers "
                             f"(fx, fy, fz, tx, ty, tz in the base frame)")
        return np.concatenate([self._hole.T @ wrench[:3], self._hole.T @ wrench[3:]])


def rotation_matrix(rotvec: np.ndarray) -> np.ndarray:
    """Rodrigues' formula: the rotation by |r| about r/|r| (UR poses use rotation vectors)."""
    angle = float(np.linalg.norm(rotvec))
    if angle < 1e-12:
        return np.eye(3)
    x, y, z = rotvec / angle
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)
