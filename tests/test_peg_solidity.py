"""No state that a solid cell could not reach (issue 45), on every shipped part and variant.

Blind pushes at the arm's force limit over a polar grid of tip offsets, and uniformly random
episodes: no contact deeper than MuJoCo's soft contact allows (solidity.MAX_DEPTH_M, why in
solidity.py), no part inside the plate or the table, and the peg never bent past 90°.  The
`pass_through` model, on which every run before 2026-12-24 ran, fails the same grid.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from symrl.tasks.peg_in_hole import PARTS, PegInHoleConfig, PegInHoleHardwareConfig, make_task
from symrl.tasks.peg_in_hole import probes, solidity
from symrl.tasks.peg_in_hole.variants import VARIANTS

GRID = probes.push_grid(directions=8, offsets_m=(0.01, 0.025, 0.04))
RANDOM_EPISODES = 10


@pytest.mark.parametrize("part,dynamics", list(itertools.product(PARTS, VARIANTS)))
def test_no_push_or_random_episode_leaves_a_solid_world(part, dynamics):
    env = make_task(PegInHoleConfig(part=part, dynamics=dynamics)).make_env(0)
    pushes = {tuple(np.round(xy, 3)): probes.blind_push(env, xy) for xy in GRID}
    assert {xy: why for xy, why in pushes.items() if why} == {}
    rng = np.random.default_rng(0)
    assert [why for _ in range(RANDOM_EPISODES) if (why := probes.random_episode(env, rng))] == []
    assert env.impossible_episodes == 0


@pytest.mark.parametrize("part", list(PARTS))
def test_the_hardware_profile_in_simulation_stays_in_a_solid_world(part):
    env = make_task(PegInHoleHardwareConfig(part=part)).make_env(0)
    rng = np.random.default_rng(0)
    assert [why for _ in range(RANDOM_EPISODES) if (why := probes.random_episode(env, rng))] == []
    down = [why for _ in range(RANDOM_EPISODES) if (why := _hardware_push(env))]
    assert down == [] and env.impossible_episodes == 0


def _hardware_push(env):
    """The protocol's full downward step (2.5 mm) for a whole episode, from its random start
    just above the plate, up to 5 cm off the axis."""
    timestep = env.reset()
    while not timestep.last():
        timestep = env.step(np.array([0.0, 0.0, -1.0]))
    return env.impossible


def test_the_pass_through_model_fails_the_grid_and_the_guard_counts_it():
    env = make_task(PegInHoleConfig(part="square", contact="pass_through")).make_env(0)
    reasons = [probes.blind_push(env, xy) for xy in GRID]
    failed = [why for why in reasons if why]
    assert len(failed) >= len(GRID) // 4
    assert any("bent" in why for why in failed)
    assert env.impossible_episodes == len(failed)
    env.reset()
    assert env.impossible is None


def test_inside_solid_is_the_plate_ring_and_the_table():
    depth, hole_r, plate_r = 0.04, 0.03, 0.09
    inside = [(0.05, 0.0, -0.02), (0.0, 0.0, -0.06), (0.2, 0.0, -0.06)]
    outside = [(0.0, 0.0, -0.02), (0.05, 0.0, 0.001), (0.12, 0.0, -0.02), (0.05, 0.0, -0.008)]
    assert all(solidity.inside_solid(np.array(p), depth, hole_r, plate_r) for p in inside)
    assert not any(solidity.inside_solid(np.array(p), depth, hole_r, plate_r) for p in outside)
