"""SAC and symmetric losses against small hand-computed cases; augmentation field by field."""

import jax.numpy as jnp
import numpy as np
import pytest

from symrl.agents import sac_losses as L
from symrl.api import Batch, Spaces
from symrl.groups import load_group
from symrl.reps import Layout

MASK = jnp.array([[1.0, 1.0, 0.0]])


def test_masked_mean_ignores_padding():
    assert float(L.masked_mean(jnp.array([[2.0, 4.0, 100.0]]), MASK)) == pytest.approx(3.0)
    assert float(L.masked_mean(jnp.ones((1, 3)), jnp.zeros((1, 3)))) == 0.0


def test_soft_td_target():
    # r + γ d (min(q1, q2) − α logp): 1 + 0.9·1·(2 − 0.5·(−2)) = 3.7 ; terminated: 1
    y = L.soft_td_target(jnp.array([1.0, 1.0]), jnp.array([1.0, 0.0]), 0.9, jnp.array([2.0, 2.0]),
                         jnp.array([3.0, 3.0]), jnp.array([-2.0, -2.0]), 0.5)
    np.testing.assert_allclose(y, [3.7, 1.0], rtol=1e-6)


def test_critic_td_loss():
    q1, q2, y = jnp.array([[1.0, 2.0, 9.0]]), jnp.array([[0.0, 2.0, 9.0]]), jnp.array([[1.0, 1.0, 0.0]])
    # q1: (0² + 1²)/2 = 0.5 ; q2: (1² + 1²)/2 = 1
    assert float(L.critic_td_loss(q1, q2, y, MASK)) == pytest.approx(1.5)


def test_actor_loss():
    q1, q2, logp = jnp.array([[1.0, 4.0, 0.0]]), jnp.array([[2.0, 3.0, 0.0]]), jnp.array([[-1.0, 1.0, 5.0]])
    # α logp − min q: (0.5·−1 − 1 + 0.5·1 − 3)/2 = −2
    assert float(L.actor_loss(q1, q2, logp, 0.5, MASK)) == pytest.approx(-2.0)


def test_alpha_loss_gradient_sign():
    import jax
    logp = jnp.array([[1.0, 3.0, 0.0]])          # mean 2, target −3 → entropy too low… mean+H̄ = −1
    value, grad = jax.value_and_grad(L.alpha_loss)(jnp.log(0.1), logp, -3.0, MASK)
    assert float(value) == pytest.approx(-0.1 * (2.0 - 3.0))
    assert float(grad) == pytest.approx(0.1)     # descent lowers α when log π + H̄ < 0


def test_critic_invariance_loss():
    q1 = jnp.array([[[1.0, 1.0, 7.0]], [[2.0, 3.0, 9.0]]])     # (K=2, B=1, T=3)
    q2 = jnp.array([[[0.0, 0.0, 0.0]], [[0.0, 2.0, 0.0]]])
    # copy 1: ((1² + 0²) + (2² + 2²))/2 = 4.5 ; copy 0: 0 ; mean over copies 2.25
    assert float(L.critic_invariance_loss(q1, q2, MASK)) == pytest.approx(2.25)


def test_actor_equivariance_loss():
    flip = jnp.array([[1.0, 0.0], [0.0, -1.0]])
    rho = jnp.stack([jnp.eye(2), flip])
    mean = jnp.array([[[[1.0, 2.0]]], [[[1.0, -2.0 + 0.5]]]])   # (K=2, B=1, T=1, 2)
    # copy 1: ‖(1, −2) − (1, −1.5)‖² = 0.25 ; mean over 2 copies 0.125
    assert float(L.actor_equivariance_loss(mean, rho, jnp.ones((1, 1)))) == pytest.approx(0.125)


def test_sample_elements():
    import jax
    all_ = L.sample_elements(jax.random.PRNGKey(0), 8, 8)
    np.testing.assert_array_equal(all_, np.arange(8))
    some = np.asarray(L.sample_elements(jax.random.PRNGKey(1), 8, 4))
    assert some[0] == 0 and len(set(some.tolist())) == 4 and 0 not in some[1:]


def test_augment_equals_field_by_field_transform_with_pseudovector():
    group = load_group("FxyR4")
    obs_layout = Layout.of([("tip", "vector", 3), ("force", "vector", 3), ("torque", "pseudovector", 3)])
    spaces = Spaces.build(obs_layout, Layout.of([("delta", "vector", 3)]), group)
    rng = np.random.default_rng(0)
    batch = Batch(rng.normal(size=(2, 4, 9)), rng.normal(size=(2, 3, 3)), rng.normal(size=(2, 3)),
                  np.ones((2, 3)), np.array([[1, 1, 0], [1, 0, 0]], float))
    aug = L.augment(batch, jnp.asarray(spaces.rho_obs), jnp.asarray(spaces.rho_act))
    for k, g in enumerate(group.matrices):
        det = np.linalg.det(g)
        for b in range(2):
            o, a = batch.obs[b], batch.actions[b]
            expect_obs = np.concatenate([
                np.c_[o[:, 0:2] @ g.T, o[:, 2]], np.c_[o[:, 3:5] @ g.T, o[:, 5]],
                det * np.c_[o[:, 6:8] @ g.T, o[:, 8]]], axis=1)        # τz flips under reflections
            np.testing.assert_allclose(aug.obs[k * 2 + b], expect_obs, atol=1e-5)
            np.testing.assert_allclose(aug.actions[k * 2 + b], np.c_[a[:, :2] @ g.T, a[:, 2]],
                                       atol=1e-5)
            for name in ("rewards", "discounts", "mask"):
                np.testing.assert_allclose(getattr(aug, name)[k * 2 + b], getattr(batch, name)[b],
                                           rtol=1e-6)
    # a reflection y → −y: torque (τx, τy, τz) → (−τx, τy, −τz)
    flip = next(i for i, g in enumerate(group.matrices) if np.allclose(g, np.diag([1, -1])))
    np.testing.assert_allclose(aug.obs[flip * 2, 0, 6:9], batch.obs[0, 0, 6:9] * [-1, 1, -1])


def test_behaviour_cloning_counts_demonstration_steps_only():
    action = np.zeros((2, 3, 3))
    demo = np.ones((2, 3, 3))
    mask = np.array([[1, 1, 0], [1, 1, 1]], float)
    np.testing.assert_allclose(L.behaviour_cloning_loss(action, demo, mask, np.array([1.0, 0.0])), 3.0)
    assert float(L.behaviour_cloning_loss(action, demo, mask, np.zeros(2))) == 0.0


def test_augment_keeps_each_window_expert_flag():
    spaces = Spaces.build(Layout.of([("tip", "vector", 2)]), Layout.of([("delta", "vector", 2)]),
                          load_group("R4"))
    batch = Batch(np.zeros((2, 4, 2)), np.zeros((2, 3, 2)), np.zeros((2, 3)), np.ones((2, 3)),
                  np.ones((2, 3)), np.array([1.0, 0.0]))
    aug = L.augment(batch, jnp.asarray(spaces.rho_obs), jnp.asarray(spaces.rho_act))
    np.testing.assert_array_equal(aug.expert, [1, 0] * 4)
