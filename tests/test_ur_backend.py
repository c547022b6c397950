"""The UR backend against a fake RTDE interface that records every call (it has never run on a
robot): frames, the 500 Hz servo stream, the F/T path, each safety limit stopping the arm before
the fault, protective stops, calibration files, ur_rtde imported lazily, the task on top of it."""

from __future__ import annotations

import math
import subprocess
import sys
import types

import numpy as np
import pytest
import yaml

from symrl.errors import SpecError, SymrlError
from symrl.tasks.peg_in_hole import PegInHoleHardwareConfig, make_hardware_task, ur_backend
from symrl.tasks.peg_in_hole.safety import SafetyFault, SafetyLimits

THETA = math.radians(30.0)
ORIGIN = np.array([0.45, -0.12, 0.08])          # the hole's centre in the base frame
# The tool points down (a half turn about x) and is turned 30° about the base z axis: a half
# turn about the horizontal axis at 15°.  The hole frame is then the base frame turned by 30°.
HOLE_POSE = [float(v) for v in (*ORIGIN, math.pi * math.cos(THETA / 2), math.pi * math.sin(THETA / 2), 0.0)]
R_HOLE = np.array([[math.cos(THETA), -math.sin(THETA), 0.0], [math.sin(THETA), math.cos(THETA), 0.0],
                   [0.0, 0.0, 1.0]])
AT_REST = np.array([0.3, -0.2, 5.0, 0.01, 0.02, 0.0])   # base-frame offset the tare removes


class FakeRobot:
    """Both RTDE faces of one arm: the TCP tracks every command exactly; `wrench(n)` is the
    base-frame F/T reading after n servoL commands.  `calls` records (name, args) in order."""

    def __init__(self, tip_hole=(0.02, 0.01, -0.01)):
        self.calls: list[tuple[str, tuple]] = []
        self.pose = [*(ORIGIN + R_HOLE @ np.array(tip_hole)), *HOLE_POSE[3:]]
        self.wrench = lambda n: AT_REST
        self.protective_stop = False
        self.servo_commands = 0

    def _record(self, name, *args):
        self.calls.append((name, args))

    # RTDEControlInterface
    def moveL(self, pose, speed, acceleration):
        self._record("moveL", pose, speed, acceleration)
        self.pose = list(pose)
        return True

    def servoL(self, pose, speed, acceleration, time, lookahead_time, gain):
        self._record("servoL", pose, speed, acceleration, time, lookahead_time, gain)
        self.pose = list(pose)
        self.servo_commands += 1
        return True

    def servoStop(self, a=10.0):
        self._record("servoStop", a)

    def initPeriod(self):
        self._record("initPeriod")
        return len(self.calls)

    def waitPeriod(self, started):
        self._record("waitPeriod", started)

    # RTDEReceiveInterface
    def getActualTCPPose(self):
        return list(self.pose)

    def getActualTCPForce(self):
        self._record("getActualTCPForce")
        return list(self.wrench(self.servo_commands))

    def isProtectiveStopped(self):
        return self.protective_stop

    def isEmergencyStopped(self):
        return False

    def names(self, *keep):
        return [name for name, _ in self.calls if not keep or name in keep]


def make_backend(robot: FakeRobot, limits: SafetyLimits = SafetyLimits(), **kw) -> ur_backend.URBackend:
    return ur_backend.URBackend(robot, robot, HOLE_POSE, limits, 50, 500.0, 50.0, **kw)


def in_base(tip_hole) -> np.ndarray:
    return ORIGIN + R_HOLE @ np.asarray(tip_hole)


def test_rotation_vectors():
    np.testing.assert_allclose(ur_backend.rotation_matrix(np.array([math.pi, 0, 0])),
                               np.diag([1.0, -1.0, -1.0]), atol=1e-12)
    np.testing.assert_allclose(ur_backend.rotation_matrix(np.array(HOLE_POSE[3:])) @ ur_backend.TOOL_TO_HOLE,
                               R_HOLE, atol=1e-12)
    np.testing.assert_array_equal(ur_backend.rotation_matrix(np.zeros(3)), np.eye(3))


def test_the_tip_is_read_in_the_hole_frame():
    robot = FakeRobot(tip_hole=(0.02, 0.01, -0.01))
    np.testing.assert_allclose(make_backend(robot).read_tip(), [0.02, 0.01, -0.01], atol=1e-12)


def test_reset_lifts_the_peg_moves_over_the_start_descends_and_tares():
    robot = FakeRobot(tip_hole=(0.0, 0.0, -0.03))   # the last episode ended in the hole
    backend = make_backend(robot)
    start = np.array([0.03, -0.02, 0.002])
    backend.reset(start)
    assert robot.names("servoStop", "moveL")[:4] == ["servoStop", "moveL", "moveL", "moveL"]
    moves = [np.array(args[0]) for name, args in robot.calls if name == "moveL"]
    for pose, tip in zip(moves, ([0, 0, 0.052], [0.03, -0.02, 0.052], start)):
        np.testing.assert_allclose(pose[:3], in_base(tip), atol=1e-12)
        np.testing.assert_allclose(pose[3:], HOLE_POSE[3:])     # the tool keeps its orientation
    assert robot.names("getActualTCPForce").count("getActualTCPForce") == ur_backend.TARE_SAMPLES
    assert robot.names("initPeriod").count("initPeriod") == ur_backend.TARE_SAMPLES
    force, torque = backend.read_wrench()
    np.testing.assert_allclose(np.concatenate([force, torque]), 0.0, atol=1e-12)


def test_a_step_streams_servo_targets_along_delta_at_500_hz():
    robot = FakeRobot()
    backend = make_backend(robot)
    start = np.array([0.03, -0.02, 0.002])
    backend.reset(start)
    robot.calls.clear()
    delta = np.array([0.01, 0.0, -0.0025])
    backend.move_tip(delta)
    servo = [args for name, args in robot.calls if name == "servoL"]
    assert len(servo) == 50
    for k, (pose, speed, accel, dt, lookahead, gain) in enumerate(servo, start=1):
        np.testing.assert_allclose(pose[:3], in_base(start + delta * k / 50), atol=1e-12)
        assert (dt, lookahead, gain) == (0.002, 0.1, 300.0)
    assert robot.names()[:4] == ["initPeriod", "servoL", "getActualTCPForce", "waitPeriod"]
    np.testing.assert_allclose(backend.read_tip(), start + delta, atol=1e-12)


def test_the_wrench_is_rotated_into_the_hole_frame_filtered_and_tared():
    robot = FakeRobot()
    backend = make_backend(robot)
    backend.reset(np.array([0.03, -0.02, 0.002]))
    push_hole = np.array([2.0, -1.0, -8.0, 0.05, 0.1, -0.02])       # what the hole frame should see
    push_base = np.concatenate([R_HOLE @ push_hole[:3], R_HOLE @ push_hole[3:]])
    robot.wrench = lambda n: AT_REST + push_base * (n >= 1)
    backend.move_tip(np.zeros(3))
    force, torque = backend.read_wrench()          # 50 samples: the 50 Hz filter has settled
    np.testing.assert_allclose(np.concatenate([force, torque]), push_hole, atol=1e-9)


def test_a_user_supplied_ft_reader_replaces_the_robot_sensor():
    robot = FakeRobot()
    readings = []

    def external_sensor():
        readings.append(1)
        return [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]

    backend = make_backend(robot, ft_reader=external_sensor)
    backend.reset(np.array([0.03, -0.02, 0.002]))
    backend.move_tip(np.array([0.001, 0.0, 0.0]))
    assert "getActualTCPForce" not in robot.names() and len(readings) == ur_backend.TARE_SAMPLES + 50


def test_a_reader_with_the_wrong_shape_is_one_line():
    backend = make_backend(FakeRobot(), ft_reader=lambda: [1.0, 2.0])
    with pytest.raises(SymrlError, match=r"^ur: the F/T reader returned shape \(2,\), expected 6"):
        backend.reset(np.array([0.03, -0.02, 0.002]))


def test_pressing_too_hard_stops_the_servo_before_the_fault():
    robot = FakeRobot()
    backend = make_backend(robot)
    backend.reset(np.array([0.03, -0.02, 0.002]))
    robot.calls.clear()
    robot.wrench = lambda n: AT_REST + np.array([0, 0, -60.0, 0, 0, 0]) * (n >= 10)
    with pytest.raises(SafetyFault, match=r"^safety limit max_force_n: \|f\| = \d+\.\d N exceeds 40 N; "
                                          r"motion stopped$"):
        backend.move_tip(np.array([0.0, 0.0, -0.0025]))
    names = robot.names("servoL", "servoStop")
    # the filtered force passes 40 N at the second sample of the push (28 N, then 43 N): stopped there
    assert names[-1] == "servoStop" and names.count("servoL") == 11
    with pytest.raises(SafetyFault, match="reset it before moving again"):
        backend.move_tip(np.zeros(3))
    assert robot.names("servoL").count("servoL") == 11


@pytest.mark.parametrize("delta, limit", [([0.02, 0.0, 0.0], "max_step_m"),
                                          ([0.01, 0.0, 0.0], "workspace_radius_m")])
def test_step_and_workspace_limits_refuse_before_any_servo_command(delta, limit):
    robot = FakeRobot()
    backend = make_backend(robot, SafetyLimits(workspace_radius_m=0.04))
    backend.reset(np.array([0.03, -0.02, 0.002]))
    robot.calls.clear()
    with pytest.raises(SafetyFault, match=f"^safety limit {limit}: "):
        backend.move_tip(np.array(delta))
    assert robot.names() == ["servoStop"]


def test_a_protective_stop_needs_a_person_and_reset_refuses_to_move():
    robot = FakeRobot()
    robot.protective_stop = True
    with pytest.raises(SafetyFault, match="protective or emergency stop; clear it on the teach pendant"):
        make_backend(robot).reset(np.array([0.03, -0.02, 0.002]))
    assert robot.names("moveL", "servoL") == []


def test_reset_checks_its_waypoints_against_the_workspace():
    robot = FakeRobot()
    backend = make_backend(robot, SafetyLimits(workspace_z_m=(-0.05, 0.03)))   # below the lift
    with pytest.raises(SafetyFault, match="workspace_z_m: a target at z = 52.0 mm"):
        backend.reset(np.array([0.03, -0.02, 0.002]))
    assert robot.names("moveL") == [] and robot.names("servoStop") == ["servoStop", "servoStop"]


def write_calibration(tmp_path, data) -> str:
    path = tmp_path / "hole.yaml"
    path.write_text(yaml.safe_dump(data) if isinstance(data, dict) else data)
    return str(path)


def test_a_calibration_file_is_read_and_checked(tmp_path):
    path = write_calibration(tmp_path, {"host": "192.168.1.10", "hole_pose": HOLE_POSE})
    calibration = ur_backend.load_calibration(path)
    assert calibration.host == "192.168.1.10" and calibration.hole_pose == tuple(HOLE_POSE)


@pytest.mark.parametrize("data, message", [
    ({"hole_pose": [0] * 6}, "host: missing"),
    ({"host": "h", "hole_pose": [0] * 5}, "hole_pose: expected a list of 6 items, got 5"),
    ({"host": "h", "hole_pose": [0] * 6, "tcp": 1}, "tcp: unknown key"),
    ("host: [", "not valid YAML"),
    ("- 1\n- 2\n", "host: missing"),
])
def test_calibration_errors_are_one_line_naming_file_and_key(tmp_path, data, message):
    path = write_calibration(tmp_path, data)
    with pytest.raises(SpecError) as error:
        ur_backend.load_calibration(path)
    assert str(error.value).startswith(f"{path}: ") and message in str(error.value)
    assert "\n" not in str(error.value)


def test_a_missing_calibration_file_is_one_line(tmp_path):
    with pytest.raises(SpecError, match=r"nope\.yaml: cannot read the calibration file"):
        ur_backend.load_calibration(tmp_path / "nope.yaml")


def test_connect_without_ur_rtde_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "rtde_control", None)    # import fails as if not installed
    with pytest.raises(SymrlError, match=r"^backend 'ur' needs ur_rtde, which is not installed: "
                                         r"pip install 'symrl\[ur\]'$"):
        ur_backend.connect(ur_backend.URCalibration("h", tuple(HOLE_POSE)), SafetyLimits(), 50, 500.0, 50.0)


def test_loading_symrl_and_its_plugins_never_imports_ur_rtde():
    code = ("import sys, symrl.registry as r; r.tasks(); import symrl.tasks.peg_in_hole.ur_backend; "
            "bad = [m for m in ('rtde_control', 'rtde_receive') if m in sys.modules]; assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.fixture
def fake_ur_rtde(monkeypatch):
    """ur_rtde's two modules, both interfaces backed by one FakeRobot (the hosts recorded)."""
    robot, hosts = FakeRobot(), []

    def interface(host):
        hosts.append(host)
        return robot

    monkeypatch.setitem(sys.modules, "rtde_control", types.SimpleNamespace(RTDEControlInterface=interface))
    monkeypatch.setitem(sys.modules, "rtde_receive", types.SimpleNamespace(RTDEReceiveInterface=interface))
    return robot, hosts


def test_the_hardware_task_runs_on_the_ur_backend(tmp_path, fake_ur_rtde):
    robot, hosts = fake_ur_rtde
    path = write_calibration(tmp_path, {"host": "10.0.0.7", "hole_pose": HOLE_POSE})
    task = make_hardware_task(PegInHoleHardwareConfig(part="square", backend="ur", calibration=path))
    env, eval_env = task.make_env(0), task.make_env(10_000)
    assert env.backend is eval_env.backend and hosts == ["10.0.0.7", "10.0.0.7"]   # one connection
    assert task.expert(0) is None
    ts = env.reset()
    np.testing.assert_array_equal(ts.observation[3:], 0.0)
    ts = env.step(np.array([1.0, 0.0, -1.0]))
    assert ts.mid() and ts.observation.shape == (9,)
    np.testing.assert_allclose(env.backend.read_tip() - ts.observation[:3] * 0.15, 0.0, atol=1e-12)
    with pytest.raises(SpecError, match="no privileged 'state' observation"):
        task.make_env(1, "state")
