"""Teleoperation: keys and sticks map to δ, and a driven episode is saved as a demonstration the
runner's loader accepts (on the simulated backend; on a robot it is the same env)."""

from __future__ import annotations

import numpy as np
import pytest

from symrl.demos import load_demos
from symrl.tasks.peg_in_hole import PegInHoleHardwareConfig, make_hardware_task
from symrl.tasks.peg_in_hole.teleop import action_from_axes, action_from_keys, record_episode


@pytest.mark.parametrize("keys, expected", [
    ({"d"}, [0.5, 0, 0]), ({"a", "w"}, [-0.5, 0.5, 0]), ({"f"}, [0, 0, -0.5]),
    ({"a", "d"}, [0, 0, 0]), ({"q", " "}, [0, 0, 0]), (set(), [0, 0, 0])])
def test_keys_map_to_hole_frame_directions(keys, expected):
    np.testing.assert_allclose(action_from_keys(keys), expected)


def test_key_speed_is_clipped_to_the_largest_step():
    np.testing.assert_allclose(action_from_keys({"w", "r"}, speed=3.0), [0, 1, 1])


def test_sticks_have_a_dead_zone_and_reach_full_speed():
    np.testing.assert_allclose(action_from_axes([0.05, -0.08, 0.0]), 0.0)
    np.testing.assert_allclose(action_from_axes([1.0, -1.0, 0.55]), [1.0, -1.0, 0.5])
    np.testing.assert_allclose(action_from_axes([2.0, 0.0, 0.0]), [1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="expected 3 axes"):
        action_from_axes([0.2, 0.3])


def test_a_driven_episode_is_saved_as_a_loadable_demonstration(tmp_path):
    task = make_hardware_task(PegInHoleHardwareConfig(part="square"))
    env = task.make_env(4)
    expert = task.expert(4)      # standing in for the operator: any obs -> action callable works
    first = record_episode(env, lambda obs: expert(env), tmp_path / "demos" / "episode_00000.npz")
    keys = iter([{"f"}] * 3 + [set()] * 100)
    second = record_episode(env, lambda obs: action_from_keys(next(keys)),
                            tmp_path / "demos" / "episode_00001.npz")
    assert first.success and not second.success and second.length == 50
    demos = load_demos(tmp_path / "demos", task.obs_layout.dim, task.action_layout.dim)
    assert [len(d.actions) for d in demos] == [first.length, 50]
    assert demos[0].expert and demos[0].discounts[-1] == 0.0 and demos[0].rewards[-1] == 1.0
    assert demos[1].discounts[-1] == 1.0
    assert demos[0].state.shape == (first.length + 1, task.state_dim)   # simulated: privileged state
