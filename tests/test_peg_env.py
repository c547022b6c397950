"""Suite-style contract tests of the peg-in-hole env for every part: specs, determinism, bounds,
randomised starts, termination vs truncation, divergence handling, geometry and config errors."""

from __future__ import annotations

import dm_env
import numpy as np
import pytest

from symrl import registry
from symrl.errors import SpecError
from symrl.tasks.peg_in_hole import PegInHoleConfig, ShapeConfig, make_task
from symrl.tasks.peg_in_hole import env as peg_env, geometry, variants

SHAPES = ("triangle", "square", "pentagon", "hexagon", "round")


@pytest.fixture(scope="module")
def tasks():
    return {name: make_task(PegInHoleConfig(part=name)) for name in SHAPES}


def test_registered():
    plugin = registry.get_task("peg_in_hole")
    assert plugin.config is PegInHoleConfig
    assert plugin.factory(PegInHoleConfig()).obs_layout.dim == 9


@pytest.mark.parametrize("name", SHAPES)
def test_specs_and_layouts(tasks, name):
    task = tasks[name]
    assert task.obs_layout.names == ("tip", "force", "torque") and task.obs_layout.dim == 9
    assert task.action_layout.dim == 3 and task.state_dim == 9 and task.max_episode_steps == 200
    for kind, dim in (("pomdp", 9), ("state", task.state_dim)):
        env = task.make_env(0, kind)
        assert env.observation_spec().shape == (dim,)
        spec = env.action_spec()
        assert spec.shape == (3,) and np.all(spec.minimum == -1) and np.all(spec.maximum == 1)
        ts = env.reset()
        assert ts.first() and ts.observation.shape == (dim,) and ts.observation.dtype == np.float64
    with pytest.raises(SpecError, match="observation"):
        task.make_env(0, "pixels")


@pytest.mark.parametrize("name", SHAPES)
def test_deterministic_under_seed(tasks, name):
    actions = np.random.default_rng(0).uniform(-1, 1, (8, 3))

    def run(seed):
        env = tasks[name].make_env(seed)
        return np.stack([env.reset().observation] + [env.step(a).observation for a in actions])

    np.testing.assert_array_equal(run(3), run(3))
    assert not np.allclose(run(3)[0], run(4)[0])


def test_randomised_start_in_bounds():
    """The `damped` start (the authors' reset is tested in test_peg_dynamics.py)."""
    env = make_task(PegInHoleConfig(part="square", dynamics="damped")).make_env(11)
    starts = []
    for _ in range(40):
        ts = env.reset()
        tip = ts.observation[:3] * peg_env.POSITION_SCALE_M
        starts.append(tip)
        assert np.hypot(tip[0], tip[1]) <= variants.START_RADIUS_M + 1e-9
        assert variants.START_LIFT_M[0] - 1e-3 <= tip[2] <= variants.START_LIFT_M[1] + 1e-3
        assert np.allclose(ts.observation[3:], 0.0, atol=1e-3)   # at rest, sensor tared
    angles = np.arctan2(np.array(starts)[:, 1], np.array(starts)[:, 0])
    assert np.ptp(angles) > np.pi   # all directions, not one quadrant


def test_leaving_the_workspace_terminates(tasks):
    env = tasks["square"].make_env(0)
    ts = env.reset()
    steps = 0
    while not ts.last():
        ts = env.step(np.array([0.7, 0.7, 0.0]))
        steps += 1
    tip = ts.observation[:2] * peg_env.POSITION_SCALE_M
    assert ts.discount == 0.0 and ts.reward == 0.0 and steps < 30
    assert np.hypot(*tip) >= peg_env.WORKSPACE_RADIUS_M


def test_time_limit_truncates_with_discount_one():
    env = make_task(PegInHoleConfig(part="square", max_episode_steps=5)).make_env(0)
    env.reset()
    steps = [env.step(np.zeros(3)) for _ in range(5)]
    assert [s.step_type for s in steps[:-1]] == [dm_env.StepType.MID] * 4
    assert steps[-1].last() and steps[-1].discount == 1.0
    assert env.step(np.zeros(3)).first()


def test_force_penalty(tasks):
    env = tasks["square"].make_env(0)
    env.reset()
    peg_env.place_arm(env.physics, np.array([0.05, 0.0, 0.02]))
    rewards = []
    for _ in range(30):   # press down on the plate, far from the hole, ever harder
        ts = env.step(np.array([0.0, 0.0, -1.0]))
        rewards.append((ts.reward, ts.observation[5] * peg_env.FORCE_SCALE_N))
    pressed = [r for r, fz in rewards if abs(fz) >= 25.0]
    assert pressed and all(r == pytest.approx(-0.1) for r in pressed)


def test_divergence_ends_the_episode_cleanly(tasks):
    env = tasks["square"].make_env(0)
    env.reset()
    env.physics.data.qvel[:] = 1e30
    ts = env.step(np.zeros(3))
    assert ts.last() and ts.discount == 0.0 and ts.reward == 0.0
    assert env.diverged and env.divergences == 1 and np.all(np.isfinite(ts.observation))
    assert env.step(np.zeros(3)).first() and not env.diverged


@pytest.mark.parametrize("name", SHAPES)
def test_clearance_is_exactly_one_millimetre(tasks, name):
    geo = tasks[name].geometry
    assert geo.hole.inradius - geo.peg.inradius == pytest.approx(0.001, abs=1e-12)


def test_custom_outline_clearance_and_pieces():
    cross = ((0.008, 0.024), (-0.008, 0.024), (-0.008, 0.008), (-0.024, 0.008), (-0.024, -0.008),
             (-0.008, -0.008), (-0.008, -0.024), (0.008, -0.024), (0.008, -0.008), (0.024, -0.008),
             (0.024, 0.008), (0.008, 0.008))
    task = make_task(PegInHoleConfig(part="custom", shape=ShapeConfig(kind="outline", vertices=cross)))
    geo = task.geometry
    assert len(geo.peg_pieces) == 12 and len(geo.plate_pieces) == 12   # fan triangles, one per edge
    assert geo.hole.vertices[0] == (geometry.exact("0.009"), geometry.exact("0.025"))


@pytest.mark.parametrize("vertices, message", [
    (((0.0, 0.0), (0.01, 0.0)), "at least 3"),
    (((0.02, 0.02), (-0.02, -0.02), (-0.02, 0.02), (0.02, -0.02)), "self-intersecting"),
    (((-0.01, -0.01), (0.03, -0.01), (0.03, 0.0), (0.0, 0.0), (0.0, 0.03), (-0.01, 0.03)),
     "not star-shaped"),
])
def test_bad_outlines_are_spec_errors(vertices, message):
    with pytest.raises(SpecError, match=message):
        make_task(PegInHoleConfig(part="custom", shape=ShapeConfig(kind="outline", vertices=vertices)))


def test_config_cross_checks():
    with pytest.raises(SpecError, match="clearance_m"):
        PegInHoleConfig(clearance_m=0.0)
    with pytest.raises(SpecError, match="params.shape"):
        PegInHoleConfig(part="custom")
    with pytest.raises(SpecError, match="insertion_depth_m"):
        PegInHoleConfig(insertion_depth_m=0.05)
