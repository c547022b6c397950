"""The hardware profile of the peg task (the paper's §VI) on the simulated backend: its spec, the
action limits, the F/T sensor before the wrist (filtered, tared at each reset), rewards and
episode ends, the scripted expert under these limits, and one-step symmetry with the filter."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from symrl.cli import main
from symrl.spec import load_spec
from symrl.tasks.peg_in_hole import (PegInHoleConfig, PegInHoleHardwareConfig, env as peg_env,
                                     ft_filter, make_hardware_task, model as mdl)
from symrl.testing import assert_task_symmetry
from test_malformed_specs import test_every_malformed_variant_is_one_line_and_exit_2 as check_malformed

SPEC = "specs/square_FxyR4_hardware.yaml"


@pytest.fixture(scope="module")
def task():
    return make_hardware_task(PegInHoleHardwareConfig(part="square"))


def pressing(env, press_n: float = 20.0) -> np.ndarray:
    """Slide towards the hole while pressing the plate with about `press_n` (past the 10 N
    penalty, under the 40 N safety limit), circling a little: free motion, contact, sliding."""
    tip, (force, _) = env.backend.read_tip(), env.backend.read_wrench()
    r = np.hypot(tip[0], tip[1])
    inward = -tip[:2] / max(r, 1e-9)
    a_xy = inward * min(0.3, r / 0.01) + np.array([-inward[1], inward[0]]) * 0.1
    return np.array([*a_xy, np.clip(-0.1 * (press_n + force[2]), -1.0, 1.0)])


def test_the_spec_is_the_papers_section_vi_and_passes_check(capsys):
    assert main(["check", SPEC]) == 0
    assert "group FxyR4: order 8, proven a symmetry" in capsys.readouterr().out
    spec = load_spec(SPEC)
    p = spec.task.params
    assert (spec.task.name, p.backend, p.max_episode_steps) == ("peg_in_hole_hardware", "mujoco", 50)
    assert (p.step_xy_m, p.step_z_m, p.force_penalty, p.force_threshold_n) == (0.01, 0.0025, 0.1, 10.0)
    assert p.out_of_bounds_penalty == 5.0 and p.ft_cutoff_hz == 50.0 and p.n_substeps == 50
    assert (spec.train.demos, spec.train.eval_every, spec.eval.episodes) == (100, 500, 5)
    assert (spec.group.name, spec.agent.name) == ("FxyR4", "rsac_aug_aux")


def test_every_malformed_variant_of_the_spec_is_one_line(tmp_path):
    check_malformed(tmp_path, "square_FxyR4_hardware")


def test_the_default_task_keeps_its_params():
    """The hardware options live in their own task, so the default task's resolved params (and
    every run directory and demo cache keyed by them) are untouched."""
    default = {f.name for f in dataclasses.fields(PegInHoleConfig)}
    added = {f.name for f in dataclasses.fields(PegInHoleHardwareConfig)} - default
    assert added == {"backend", "calibration", "step_xy_m", "step_z_m", "allowed_distance_m",
                     "out_of_bounds_penalty", "start_radius_m", "start_height_m", "ft_cutoff_hz",
                     "ft_sensor", "tare", "safety"}
    assert PegInHoleConfig().max_episode_steps == 200


def test_steps_are_capped_at_1_cm_in_the_plane_and_2_5_mm_in_z(task):
    env = task.make_env(0)
    env.reset()
    for action, expected in (([1, 0, -1], [0.01, 0, -0.0025]), ([1, 1, 1], [0.00707, 0.00707, 0.0025]),
                             ([0, -3, 0.4], [0, -0.01, 0.001])):
        before = env.physics.data.ctrl[:3].copy()
        env.step(np.array(action, dtype=np.float64))
        np.testing.assert_allclose(env.physics.data.ctrl[:3] - before, expected, atol=1e-5)


def test_starts_just_above_the_plate_at_rest_and_tared(task):
    env = task.make_env(3)
    for _ in range(10):
        ts = env.reset()
        tip = ts.observation[:3] * peg_env.POSITION_SCALE_M
        assert np.hypot(tip[0], tip[1]) <= 0.05 + 1e-9 and 0.001 - 1e-6 <= tip[2] <= 0.003 + 1e-6
        np.testing.assert_array_equal(ts.observation[3:], 0.0)


def test_the_sensor_is_before_the_wrist(task):
    """At rest it carries the wrist, the F/T dummy and the peg (the peg's own sensor carries
    only the peg): its tare is their weight."""
    env = task.make_env(0)
    env.reset()
    hanging = mdl.WRIST_MASS_KG + mdl.FT_MASS_KG + mdl.PEG_MASS_KG
    tare_force = env.physics.data.userdata[6:9]
    np.testing.assert_allclose(tare_force, [0, 0, hanging * 9.81], atol=0.02)   # settled on its stop


def test_the_ablations_read_the_sensor_after_the_wrist_or_keep_the_static_load():
    """`ft_sensor: after_wrist` reads the default task's sensor, which carries only the F/T
    dummy and the peg; `tare: false` keeps the load at rest in every reading."""
    after = make_hardware_task(PegInHoleHardwareConfig(part="square", ft_sensor="after_wrist")).make_env(0)
    after.reset()
    np.testing.assert_allclose(after.physics.data.userdata[6:9],
                               [0, 0, (mdl.FT_MASS_KG + mdl.PEG_MASS_KG) * 9.81], atol=0.02)
    untared = make_hardware_task(PegInHoleHardwareConfig(part="square", tare=False)).make_env(0)
    ts = untared.reset()
    hanging = mdl.WRIST_MASS_KG + mdl.FT_MASS_KG + mdl.PEG_MASS_KG
    np.testing.assert_array_equal(untared.physics.data.userdata[6:], 0.0)
    np.testing.assert_allclose(ts.observation[3:6] * peg_env.FORCE_SCALE_N, [0, 0, hanging * 9.81],
                               atol=0.02)


def test_the_filter_is_a_50_hz_low_pass_at_500_hz():
    state = np.zeros(ft_filter.STATE_SIZE)
    f = ft_filter.WrenchFilter(state, cutoff_hz=50.0, rate_hz=500.0)
    f.start(np.zeros(6))
    step = np.array([10.0, 0, 0, 0, 0, 1.0])
    responses = []
    for _ in range(5):
        f.update(step)
        responses.append(f.read()[0][0])
    alpha = 1 - np.exp(-2 * np.pi * 50 / 500)
    np.testing.assert_allclose(responses, 10 * (1 - (1 - alpha) ** np.arange(1, 6)))
    f.start(np.full(6, 3.0))          # a reset at rest: the reading is zero whatever the offset
    assert np.all(np.concatenate(f.read()) == 0.0)


def test_each_reset_tares_the_drift_away(task):
    env = task.make_env(1)
    env.reset()
    for _ in range(3):
        ts = env.step(np.array([0.0, 0.0, -1.0]))
    assert not ts.last() and np.linalg.norm(ts.observation[3:6]) * peg_env.FORCE_SCALE_N > 5.0
    np.testing.assert_array_equal(env.reset().observation[3:], 0.0)


def test_pressing_above_10_n_costs_0_1_per_step(task):
    env = task.make_env(0)
    env.reset()
    seen = []
    for _ in range(12):
        ts = env.step(pressing(env))
        seen.append((ts.reward, np.linalg.norm(ts.observation[3:6]) * peg_env.FORCE_SCALE_N))
    assert any(f > 10 for _, f in seen) and any(f < 10 for _, f in seen)
    assert all(r == pytest.approx(-0.1 if f > 10 else 0.0) for r, f in seen)


def test_leaving_the_allowed_distance_costs_5_and_ends_the_episode(task):
    env = task.make_env(0)
    env.reset()
    for steps in range(1, 50):
        ts = env.step(np.array([0.0, 0.0, 1.0]))   # straight up, 2.5 mm a step
        if ts.last():
            break
    tip = ts.observation[:3] * peg_env.POSITION_SCALE_M
    assert ts.discount == 0.0 and ts.reward == pytest.approx(-5.0) and steps < 40
    assert np.linalg.norm(tip) > 0.08 and env.safety_stops == 0


def test_a_safety_stop_ends_the_episode_like_leaving_and_is_counted(task):
    env = task.make_env(0)
    env.reset()
    while not (ts := env.step(np.array([0.0, 0.0, -1.0]))).last():
        pass
    assert ts.discount == 0.0 and ts.reward == -5.0 and env.safety_stops == 1
    assert env.last_fault.startswith("safety limit max_force_n: |f| = ")
    assert env.step(np.zeros(3)).first() and not env.backend.guard.stopped


def test_fifty_steps_truncate_with_discount_one(task):
    env = task.make_env(0)
    env.reset()
    steps = [env.step(np.zeros(3)) for _ in range(50)]
    assert not any(s.last() for s in steps[:-1])
    assert steps[-1].last() and steps[-1].discount == 1.0


def test_a_diverging_simulation_ends_the_episode_cleanly(task):
    env = task.make_env(0)
    env.reset()
    env.physics.data.qvel[:] = 1e30
    ts = env.step(np.zeros(3))
    assert ts.last() and ts.discount == 0.0 and env.diverged and np.all(np.isfinite(ts.observation))
    assert env.step(np.zeros(3)).first() and not env.diverged


def test_the_scripted_expert_inserts_within_the_hardware_limits(task):
    """20 episodes (seeds 0-19): the expert moves at full speed ('fast'), its z commands capped
    at 2.5 mm; success is judged from the tip and the force, as on the robot."""
    successes, lengths = 0, []
    for seed in range(20):
        env, policy = task.make_env(seed), task.expert(seed)
        ts, n = env.reset(), 0
        while not ts.last():
            action = policy(env)
            assert np.all(np.abs(action) <= 1.0)
            ts, n = env.step(action), n + 1
        successes += int(ts.discount == 0.0 and ts.reward > 0.5)
        lengths.append(n)
        assert env.safety_stops == 0
    assert successes >= 19, f"{successes}/20"
    assert max(lengths) <= 50


def test_one_step_symmetry_with_the_filter_state_along_a_pressing_trajectory(task):
    worst = assert_task_symmetry(task, "FxyR4", seed=0, steps=50, every=1, policy=pressing, atol=1e-6)
    assert worst <= 1e-6


def test_the_filter_state_must_move_with_the_group(task, monkeypatch):
    """The filtered part forgets within one 0.1 s step (0.53^50 ≈ 1e-14), but the tare is kept
    all episode.  In simulation it is the weight (invariant); a robot's offset has drift in the
    plane.  With such an offset the step commutes with g only if the transform moves it."""
    def drifted(env):
        if env.physics.data.time == 0.0:
            env.physics.data.userdata[6:12] += [1.5, -1.0, 0.0, 0.02, 0.01, 0.0]
        return pressing(env)

    assert assert_task_symmetry(task, "FxyR4", steps=6, policy=drifted, atol=1e-6) <= 1e-6
    monkeypatch.setattr(ft_filter, "transform_state", lambda state, big, det: None)
    with pytest.raises(AssertionError, match="one-step symmetry error above 1e-06"):
        assert_task_symmetry(task, "FxyR4", steps=6, policy=drifted, atol=1e-6)


def test_state_observation_and_resumable_randomness(task):
    env = task.make_env(5, "state")
    assert env.reset().observation.shape == (task.state_dim,)
    assert isinstance(env.random, np.random.RandomState)
    assert env.observation_spec().shape == (9,) and env.action_spec().shape == (3,)
