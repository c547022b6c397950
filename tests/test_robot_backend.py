"""The RobotBackend protocol and every safety limit, on the simulated backend: each limit stops
the robot before it raises a one-line SafetyFault naming the limit, the value and the bound;
a stopped robot refuses to move until reset.  Bad limits in a spec are one-line errors."""

from __future__ import annotations

import re

import numpy as np
import pytest
import yaml

from symrl.cli import main
from symrl.tasks.peg_in_hole import PegInHoleHardwareConfig, make_hardware_task
from symrl.tasks.peg_in_hole.backend import RobotBackend
from symrl.tasks.peg_in_hole.mujoco_backend import MujocoBackend
from symrl.tasks.peg_in_hole.safety import SafetyFault, SafetyLimits
from symrl.tasks.peg_in_hole import env as peg_env

START = np.array([0.03, -0.02, 0.002])


@pytest.fixture(scope="module")
def task():
    return make_hardware_task(PegInHoleHardwareConfig(part="square"))


@pytest.fixture
def backend(task):
    """A simulated backend whose emergency stops are recorded, in order with the faults."""
    robot = MujocoBackend(peg_env.make_physics(task.mjcf_model), SafetyLimits(), 50, 50.0)
    robot.events = []
    stop = robot.emergency_stop

    def recorded_stop():
        robot.events.append("stop")
        stop()

    robot.guard._stop = recorded_stop
    robot.reset(START)
    return robot


def flange_still(robot: MujocoBackend) -> bool:
    """After a stop the servo target is where the flange is: nothing pulls it any further."""
    d = robot.physics.data
    return np.allclose(d.ctrl[:3], d.qpos[:3])


def test_the_simulated_backend_has_every_method_of_the_protocol(backend):
    for name in RobotBackend.__dict__:
        if not name.startswith("_"):
            assert callable(getattr(backend, name)), name


def test_reset_move_and_read(backend):
    np.testing.assert_allclose(backend.read_tip(), START, atol=1e-9)
    force, torque = backend.read_wrench()
    np.testing.assert_array_equal(np.concatenate([force, torque]), 0.0)
    for _ in range(3):
        backend.move_tip(np.array([-0.004, 0.003, 0.002]))
    target = START + 3 * np.array([-0.004, 0.003, 0.002])
    np.testing.assert_allclose(backend.physics.data.ctrl[:3], target, atol=1e-12)
    np.testing.assert_allclose(backend.read_tip(), target, atol=2e-3)   # the servo lags a little
    assert backend.events == []


def test_reading_the_wrench_returns_copies(backend):
    force, _ = backend.read_wrench()
    force[:] = 99.0
    assert np.all(backend.read_wrench()[0] == 0.0)


def test_an_emergency_stop_holds_the_arm_and_refuses_moves_until_reset(backend):
    backend.move_tip(np.array([0.01, 0.0, 0.0]))
    backend.emergency_stop()
    assert flange_still(backend)
    with pytest.raises(SafetyFault, match="stopped by a safety limit; reset it"):
        backend.move_tip(np.array([0.001, 0.0, 0.0]))
    backend.reset(START)
    backend.move_tip(np.array([0.001, 0.0, 0.0]))


@pytest.mark.parametrize("delta, limit, text", [
    ([0.012, 0.003, 0.0], "max_step_m", "a step of 12.37 mm exceeds 12.00 mm"),
    ([np.nan, 0.0, 0.0], "max_step_m", "a step of nan mm exceeds 12.00 mm"),
])
def test_a_too_large_step_is_refused_before_moving(backend, delta, limit, text):
    before = backend.physics.data.ctrl[:3].copy()
    with pytest.raises(SafetyFault) as fault:
        backend.move_tip(np.array(delta))
    assert str(fault.value) == f"safety limit {limit}: {text}; motion stopped"
    assert backend.events == ["stop"] and backend.guard.stopped
    np.testing.assert_allclose(backend.physics.data.ctrl[:3], before)


@pytest.mark.parametrize("direction, steps, limit, text", [
    ([1.0, 0.0, 0.0], 12, "workspace_radius_m", "from the hole axis exceeds 100.0 mm"),
    ([0.0, 0.0, 1.0], 12, "workspace_z_m", "is outside [-50.0, 100.0] mm"),
])
def test_leaving_the_workspace_is_refused_before_moving(task, direction, steps, limit, text):
    robot = MujocoBackend(peg_env.make_physics(task.mjcf_model), SafetyLimits(), 50, 50.0)
    robot.reset(START)
    pattern = f"^safety limit {limit}: a target .*{re.escape(text)}; motion stopped$"
    with pytest.raises(SafetyFault, match=pattern):
        for _ in range(steps):
            robot.move_tip(0.01 * np.array(direction))
    assert robot.guard.stopped and flange_still(robot)


def test_the_workspace_floor_is_a_limit_too(task):
    limits = SafetyLimits(workspace_z_m=(-0.004, 0.1), max_force_n=500.0)
    robot = MujocoBackend(peg_env.make_physics(task.mjcf_model), limits, 50, 50.0)
    robot.reset(START)
    with pytest.raises(SafetyFault, match=r"workspace_z_m: a target at z = -5\.5 mm is outside "
                                          r"\[-4\.0, 100\.0\] mm"):
        for _ in range(4):
            robot.move_tip(np.array([0.0, 0.0, -0.0025]))


def test_pressing_too_hard_stops_the_arm_mid_step(backend):
    with pytest.raises(SafetyFault, match=r"^safety limit max_force_n: \|f\| = 40\.\d N exceeds "
                                          r"40 N; motion stopped$"):
        for _ in range(20):
            backend.move_tip(np.array([0.0, 0.0, -0.0025]))
    assert backend.events == ["stop"] and flange_still(backend)
    assert 40.0 < np.linalg.norm(backend.read_wrench()[0]) < 42.0   # caught at the sample it crossed


def test_a_start_outside_the_workspace_is_refused(backend):
    with pytest.raises(SafetyFault, match="workspace_radius_m"):
        backend.reset(np.array([0.2, 0.0, 0.002]))


@pytest.mark.parametrize("params, message", [
    ({"safety": {"max_step_m": 0.005}}, "task.params.safety.max_step_m: 0.005 m is below the largest "
                                        "action step"),
    ({"allowed_distance_m": 0.095}, "task.params.allowed_distance_m: 0.095 m plus one step"),
    ({"safety": {"workspace_z_m": [0.01, 0.1]}}, "task.params.safety.workspace_z_m: expected [low, "
                                                  "high] with low < 0 < high"),
    ({"safety": {"workspace_z_m": [-0.02, 0.1]}}, "task.params.safety.workspace_z_m: its low end"),
    ({"start_radius_m": 0.09}, "task.params.start_radius_m: starts up to 0.09 m"),
    ({"start_height_m": [0.003, 0.001]}, "task.params.start_height_m: expected [low, high]"),
    ({"backend": "ur"}, "task.params.calibration: backend 'ur' needs a calibration file"),
    ({"backend": "ur", "calibration": "c.yaml", "ft_sensor": "after_wrist"},
     "task.params.ft_sensor: a robot's F/T sensor is where it is mounted"),
    ({"backend": "ur", "calibration": "c.yaml", "tare": False},
     "task.params.tare: the UR backend always tares at reset"),
    ({"ft_sensor": "peg"}, "task.params.ft_sensor"),
    ({"safety": {"max_force": 30}}, "task.params.safety.max_force: unknown key, did you mean "
                                    "'max_force_n'?"),
])
def test_bad_hardware_params_are_one_line(tmp_path, capsys, params, message):
    path = tmp_path / "hw.yaml"
    path.write_text(yaml.safe_dump({"task": {"name": "peg_in_hole_hardware",
                                             "params": {"part": "square", **params}},
                                    "group": "FxyR4", "agent": {"name": "rsac"}}))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and err.startswith(f"symrl: {path}: ") and message in err, err
