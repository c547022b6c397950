"""The numbers that define each variant of the peg-in-hole task (docs/task-variants.md).

`authors`: the arm's measured step response (second order, late and overshooting), the reset's
random lift, the preloaded wrist that does not compress, the peg end off the arm tip, the 3-D
step cap.  `damped`: symrl's first task, unchanged.  `hidden_state`: the hole off the frame the
robot believes in, found only by the privileged expert.  Both variants stay exactly symmetric.
"""

from __future__ import annotations

import numpy as np
import pytest

from symrl.tasks.peg_in_hole import PegInHoleConfig, make_task
from symrl.tasks.peg_in_hole import env as peg_env, model as mdl, variants
from symrl.tasks.peg_in_hole.probes import push_peg_end
from symrl.testing import assert_task_symmetry


def _task(**params):
    return make_task(PegInHoleConfig(part="square", **params))


def _impulse_response(dynamics: str, axis: int) -> np.ndarray:
    """Arm-tip displacement (fraction of the 1 cm step) after one full-scale action along
    `axis`, then zeros: control steps 1..5, the peg in free air."""
    env = _task(dynamics=dynamics).make_env(0)
    env.reset()
    start = np.array([0.0, 0.0, 0.08])
    peg_env.place_arm(env.physics, start)
    env.physics.forward()
    out = []
    for t in range(5):
        action = np.zeros(3)
        action[axis] = 1.0 if t == 0 else 0.0
        env.step(action)
        out.append((env.physics.site_pos("arm_tip")[axis] - start[axis]) / peg_env.ACTION_STEP_M)
    return np.array(out)


def test_the_authors_arm_arrives_late_and_overshoots_like_theirs():
    """Their simulator, a 1 cm target step: x 0.60, 1.07, 1.11; y 0.38, 1.00, 1.37 (our planar
    arm takes the joint fit, between the two); z 0.53, 1.09, 1.20."""
    x, y, z = (_impulse_response("authors", axis) for axis in range(3))
    np.testing.assert_allclose(x, y, atol=1e-6)   # isotropic in the plane
    assert 0.38 <= x[0] <= 0.6 and 1.0 <= x[1] <= 1.1 and 1.1 <= x.max() <= 1.37
    assert 0.45 <= z[0] <= 0.6 and 1.1 <= z.max() <= 1.3
    damped = _impulse_response("damped", 0)
    assert damped[0] > 0.7 and damped.max() < 1.01   # the first task's arm: no overshoot


def test_the_authors_reset_lifts_the_arm_with_one_random_action():
    env = _task().make_env(5)
    tips, moving = [], []
    for _ in range(30):
        ts = env.reset()
        tip = ts.observation[:3] * peg_env.POSITION_SCALE_M
        tips.append(tip)
        target = env.physics.data.ctrl[:3]
        moving.append(np.linalg.norm(target[:2] - tip[:2]))
        lifted = target[2] - variants.REST_HEIGHT_M
        assert -1e-9 <= lifted <= variants.RESET_STEPS * peg_env.ACTION_STEP_M + 1e-9
        assert np.hypot(*target[:2]) <= variants.RESET_STEPS * peg_env.ACTION_STEP_M + 1e-9
        assert np.allclose(ts.observation[3:], 0.0, atol=0.02)   # in free air
    angles = np.arctan2(np.array(tips)[:, 1], np.array(tips)[:, 0])
    assert np.ptp(angles) > np.pi          # every direction: the lift is rotation invariant
    assert np.median(moving) > 5e-4        # the arm is still on its way at the first observation


def test_the_lift_has_the_reference_spread_in_every_direction():
    rng = np.random.RandomState(0)
    lifts = np.array([peg_env.random_lift(rng) for _ in range(20000)])
    assert (lifts[:, 2] >= 0).all() and abs(np.mean(lifts[:, 2] == 0) - 0.5) < 0.02
    radius = np.hypot(lifts[:, 0], lifts[:, 1])
    box = np.hypot(*rng.uniform(-1, 1, (2, 20000)))
    assert abs(np.median(radius) - np.median(box)) < 0.02
    angle = np.arctan2(lifts[:, 1], lifts[:, 0])
    counts = np.histogram(angle, bins=8, range=(-np.pi, np.pi))[0]
    assert counts.min() > 0.9 * counts.mean()   # no preferred direction (the box has diagonals)


def test_the_peg_end_hangs_off_the_arm_tip_in_a_random_direction():
    env = _task().make_env(1)
    directions = []
    for _ in range(12):
        ts = env.reset()
        seen_tip = ts.observation[:2] * peg_env.POSITION_SCALE_M
        tip_to_hole = env.physics.site_pos("arm_tip")[:2] - env.physics.hole_pos()[:2]
        offset = tip_to_hole - seen_tip
        assert abs(np.linalg.norm(offset) - variants.TOOL_OFFSET_M) < 1e-9
        directions.append(np.arctan2(offset[1], offset[0]))
    assert np.ptp(directions) > np.pi
    damped = _task(dynamics="damped").make_env(1)
    damped.reset()
    np.testing.assert_array_equal(damped.physics.hole_pos(), 0.0)


def _compression_after_pressing(**params) -> tuple[float, float]:
    """(wrist compression m, |force| N) after pushing the tip 4 cm into the plate."""
    env = _task(**params).make_env(0)
    env.reset()
    peg_env.place_arm(env.physics, np.array([0.05, 0.0, 0.005]))   # the peg end just above the plate
    for _ in range(9):
        env.step(np.array([0.0, 0.0, -0.5]))
    return env.physics.named.data.qpos["wrist_z"][0], float(np.linalg.norm(env.physics.wrench_hole()[0]))


def _rest_in_stop(**params) -> float:
    env = _task(**params).make_env(0)
    env.reset()
    peg_env.place_arm(env.physics, np.array([0.05, 0.0, 0.05]))
    for _ in range(3):
        env.step(np.zeros(3))
    return env.physics.named.data.qpos["wrist_z"][0]


def test_the_wrist_rests_on_its_stop_and_is_stiff_in_compression():
    """Their adapter rests on the flange (about 0.7 mm into the contact, 5.8 N).  The solid
    cell's stop is the adapter's contact with the arm, as stiff as the cell's contacts: the
    preloaded `authors` wrist rests less than 0.3 mm into it (pass_through's MuJoCo-default stop,
    0.6 mm).  Under a push, every stopped wrist gives far less than the bare 4000 N/m springs
    of pass_through's `damped`, which has no stop."""
    assert 0.0 < _rest_in_stop() < 0.3e-3
    assert 0.3e-3 < _rest_in_stop(contact="pass_through") < 1e-3
    soft, soft_force = _compression_after_pressing(dynamics="damped", contact="pass_through")
    assert soft_force > 40.0
    for params in ({}, {"dynamics": "damped"}, {"contact": "pass_through"}):
        stiff, force = _compression_after_pressing(**params)
        assert force > 40.0
        assert stiff / force < 0.5 * soft / soft_force, params   # 86 against 223 µm/N when written


def _tilt_deg_under_1_n_sideways(**params) -> float:
    """The peg's tilt after a 1 N sideways push at its end, the flange held in free air."""
    env = _task(**params).make_env(0)
    env.reset()
    return push_peg_end(env, np.array([1.0, 0.0, 0.0]))[1]


def test_the_wrist_bend_stiffness_sets_the_tilt_and_a_stiffer_one_tilts_like_the_reference():
    """2·k·r² of the reference's springs tilts the peg 13.6°/N; their simulator's preloaded
    adapter tilts it 1-4°/N, which 2.8 N·m/rad reaches (the hardware ablation's value)."""
    assert 12.0 < _tilt_deg_under_1_n_sideways() < 15.0
    assert 1.0 < _tilt_deg_under_1_n_sideways(wrist_bend_nm_per_rad=2.8) < 4.0


def test_the_authors_arm_pushes_at_most_its_force_limit():
    env = _task().make_env(0)
    env.reset()
    peg_env.place_arm(env.physics, np.array([0.05, 0.0, 0.0]))   # beside the hole, on the plate
    forces = []
    for _ in range(30):   # drive the target 30 cm into the plate
        env.step(np.array([0.0, 0.0, -1.0]))
        forces.append(np.linalg.norm(env.physics.wrench_hole()[0]))
    assert env.physics.data.actuator_force[2] == pytest.approx(-variants.AUTHORS_ARM_FORCE_LIMIT_N)
    assert np.mean(forces[-10:]) < 1.5 * variants.AUTHORS_ARM_FORCE_LIMIT_N


def test_the_step_cap_is_the_authors_ball_or_the_planar_disk():
    assert {name: v.step_cap for name, v in variants.VARIANTS.items()} == {"authors": "ball",
                                                                        "damped": "disk"}
    np.testing.assert_allclose(peg_env.effective_action([1, 1, -2], "disk"), [2 ** -0.5, 2 ** -0.5, -1])
    np.testing.assert_allclose(peg_env.effective_action([1, 1, -2], "ball"),
                               [3 ** -0.5, 3 ** -0.5, -3 ** -0.5])
    np.testing.assert_allclose(peg_env.effective_action([0.3, -0.4, 0.5], "ball"), [0.3, -0.4, 0.5])


def test_the_hidden_state_variant_moves_the_hole_and_only_the_expert_knows():
    config = PegInHoleConfig(part="square", hidden_state=True)
    task = make_task(config)
    env = task.make_env(3)
    errors = []
    for seed in range(6):
        ts = env.reset()
        hole = env.physics.hole_pos()
        errors.append(np.linalg.norm(hole[:2]))
        assert np.linalg.norm(hole[:2]) <= config.hole_error_m + variants.TOOL_OFFSET_M + 1e-9
        np.testing.assert_allclose(ts.observation[:3] * peg_env.POSITION_SCALE_M,
                                   env.physics.site_pos("arm_tip"))   # the believed frame
        state = env.state_observation()[:3] * peg_env.POSITION_SCALE_M
        np.testing.assert_allclose(state, env.physics.site_pos("peg_end") - hole)   # the true one
    assert max(errors) > 0.01
    hysteresis = make_task(PegInHoleConfig(part="square", hidden_state=True, wrist_friction_nm=0.01))
    assert hysteresis.mjcf_model.find("joint", mdl.WRIST_BALL).frictionloss == 0.01
    env, policy = task.make_env(0), task.expert(0)
    ts = env.reset()
    while not ts.last():
        ts = env.step(policy(env))
    assert ts.reward > 0.5 and ts.discount == 0.0   # the expert reads where the hole really is


@pytest.mark.parametrize("params", [{}, {"hidden_state": True}], ids=["authors", "hidden_state"])
def test_each_variant_is_exactly_symmetric(params):
    """Transformed transitions are ones the simulator produces: the hole's true position, the
    lagging servo and the preloaded wrist move with the group."""
    task = make_task(PegInHoleConfig(part="square", **params))
    worst = assert_task_symmetry(task, "FxyR4", steps=60, every=4, policy=task.expert(2), atol=1e-3)
    assert worst < 1e-3
