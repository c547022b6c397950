"""`symrl.testing.assert_task_symmetry` on cart-pole: the right layout passes exactly, wrong ones fail."""

import numpy as np
import pytest

from symrl.reps import Layout
from symrl.tasks.cartpole import CartpoleConfig, CartpoleTask
from symrl.testing import assert_task_symmetry


@pytest.mark.parametrize("swing_up", [False, True])
def test_cartpole_mirror_commutes_with_a_step(swing_up):
    task = CartpoleTask(CartpoleConfig(swing_up=swing_up, action_repeat=4))
    assert assert_task_symmetry(task, "Z2", steps=150, atol=1e-6) <= 1e-6


class SinAsScalar(CartpoleTask):
    obs_layout = Layout.of([("cart", "vector", 1), ("cos", "scalar", 1), ("sin", "scalar", 1)])


class ForgetsVelocities(CartpoleTask):
    @staticmethod
    def transform_physics_state(physics, g):
        physics.data.qpos[:] = float(g[0, 0]) * physics.data.qpos
        physics.forward()


@pytest.mark.parametrize("task_cls", [SinAsScalar, ForgetsVelocities])
def test_a_wrong_layout_or_transform_fails_naming_the_element(task_cls):
    with pytest.raises(AssertionError, match=r"one-step symmetry error above 1e-06.*'reflection"):
        assert_task_symmetry(task_cls(CartpoleConfig(action_repeat=4)), "Z2", steps=60)


def test_a_task_without_a_state_transform_is_a_clear_error():
    class NoTransform:
        obs_layout, action_layout = CartpoleTask.obs_layout, CartpoleTask.action_layout

    with pytest.raises(TypeError, match="transform_physics_state"):
        assert_task_symmetry(NoTransform(), "Z2")


def test_every_subsamples_and_policy_is_used():
    task = CartpoleTask(CartpoleConfig(max_episode_steps=20))
    calls = []

    def push_right(env):
        calls.append(env.physics.data.time)
        return np.ones(1)
    assert_task_symmetry(task, "Z2", steps=50, every=5, policy=push_right)
    assert len(calls) == 20   # the rollout stops at the episode's end
