"""The equivariant basis solver, the squashing bijectors and every RSAC-Equi network."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from markers import slow_cases
from symrl.agents.networks import build_networks, group_types, lstm_scan, _lstm_gates
from symrl.agents.squash import RadialTanh, radial_groups, squash_bijector
from symrl.api import Spaces
from symrl.equivariant import equivariant_basis, invariant_diagonal_basis
from symrl.groups import load_group
from symrl.reps import Layout, regular_representation, representation

OBS = Layout.of([("tip", "vector", 3), ("force", "vector", 3), ("torque", "pseudovector", 3)])
ACT = Layout.of([("delta", "vector", 3)])
GROUPS = ("FxyR4", "R3", "R5", "R6", "Fxy", "FxyR6")


@pytest.mark.parametrize("name", GROUPS)
def test_basis_commutes_with_every_element(name):
    group = load_group(name)
    rho_in, rho_out = representation(OBS, group), regular_representation(group)
    basis = equivariant_basis(rho_in, rho_out, group.generators)
    assert basis.shape[0] == OBS.dim      # dim Hom(V, regular) = dim V
    lhs = np.einsum("gij,kjl->gkil", rho_out, basis)
    rhs = np.einsum("kij,gjl->gkil", basis, rho_in)
    np.testing.assert_allclose(lhs, rhs, atol=1e-10)


def test_log_std_basis_ties_planar_pair_only_for_rotations():
    rot = invariant_diagonal_basis(representation(ACT, load_group("R3")), load_group("R3").generators)
    assert rot.shape[0] == 2                               # (σx = σy) and σz
    flips = load_group("Fxy")
    assert invariant_diagonal_basis(representation(ACT, flips), flips.generators).shape[0] == 3


def _check_equivariant(name, rnn, critic_layer_norm=False):
    jax.config.update("jax_enable_x64", True)
    try:
        group = load_group(name)
        spaces = Spaces.build(OBS, ACT, group)
        nets = build_networks(group_types(spaces), (24, 24), dict(
            obs_embed=12, action_embed=12, rnn=rnn, rnn_hidden=24), critic_layer_norm)
        rng = np.random.default_rng(0)
        obs = jnp.asarray(rng.normal(size=(3, 5, 9)))
        prev = jnp.asarray(rng.uniform(-1, 1, size=(3, 5, 3)))
        act = jnp.asarray(rng.uniform(-1, 1, size=(3, 5, 3)))
        pa = jax.jit(nets.init_actor)(jax.random.PRNGKey(0), obs, prev)
        pc = jax.jit(nets.init_critic)(jax.random.PRNGKey(1), obs, prev, act)
        # random (not near-zero) parameters so every layer matters
        noise = lambda p: jax.tree_util.tree_map(lambda x: rng.normal(size=x.shape) * 0.5, p)
        pa, pc = noise(pa), noise(pc)

        @jax.jit
        def outputs(o, p, a):
            za, _ = nets.actor_encode(pa, o, p, None)
            mean, log_std = nets.actor_head(pa, za, o)
            zc, _ = nets.critic_encode(pc, o, p, None)
            q1, q2 = nets.critic_q(pc, zc, o, a)
            return mean, log_std, q1, q2

        ro, ra = jnp.asarray(spaces.rho_obs), jnp.asarray(spaces.rho_act)
        move = lambda rho, x: jnp.einsum("gij,btj->gbti", rho, x).reshape((-1,) + x.shape[1:])
        # element 0 is the identity: one call gives the outputs on h and on every g·h
        m_g, s_g, q1_g, q2_g = (x.reshape((group.order, 3) + x.shape[1:])
                                for x in outputs(move(ro, obs), move(ra, prev), move(ra, act)))
        mean, log_std, q1, q2 = m_g[0], s_g[0], q1_g[0], q2_g[0]
        scale = max(float(jnp.abs(mean).max()), float(jnp.abs(q1).max()), 1e-3)
        for g in range(group.order):
            assert float(jnp.abs(m_g[g] - mean @ ra[g].T).max()) <= 1e-5 * scale, (name, g)
            assert float(jnp.abs(s_g[g] - log_std).max()) <= 1e-5, (name, g)
            assert float(jnp.abs(q1_g[g] - q1).max()) <= 1e-5 * scale, (name, g)
            assert float(jnp.abs(q2_g[g] - q2).max()) <= 1e-5 * scale, (name, g)
        # a Gaussian with these stds is equivariant: ρ diag(σ²) ρᵀ = diag(σ²)
        cov = np.diag(np.exp(2 * np.asarray(log_std[0, 0])))
        for r in spaces.rho_act:
            np.testing.assert_allclose(r @ cov @ r.T, cov, atol=1e-10)
    finally:
        jax.config.update("jax_enable_x64", False)


@pytest.mark.parametrize("name", slow_cases(GROUPS, set(GROUPS) - {"R3"}))
def test_every_equi_network_is_equivariant_lstm(name):
    _check_equivariant(name, "lstm")


@pytest.mark.slow
@pytest.mark.parametrize("name", ["FxyR4", "R3"])
def test_every_equi_network_is_equivariant_gru(name):
    _check_equivariant(name, "gru")


@pytest.mark.slow
@pytest.mark.parametrize("name", ["FxyR4", "R5"])
def test_a_layer_normalised_equi_critic_stays_invariant(name):
    _check_equivariant(name, "lstm", critic_layer_norm=True)


def test_lstm_custom_gradient_matches_autodiff():
    r = np.random.default_rng(0)
    xw, w = jnp.asarray(r.normal(size=(6, 3, 16))), jnp.asarray(r.normal(size=(4, 16)) * 0.5)
    h0, c0 = jnp.asarray(r.normal(size=(3, 4))), jnp.asarray(r.normal(size=(3, 4)))
    b = jnp.asarray(r.normal(size=(16,)))
    wt = jnp.asarray(r.normal(size=(6, 3, 4)))

    def autodiff(xw, w, b, h0, c0):
        (h, c), (hs, *_) = jax.lax.scan(lambda cr, x: _lstm_gates(cr, x, w, b), (h0, c0), xw)
        return (hs * wt).sum() + (h ** 2).sum() + (c ** 3).sum()

    def custom(xw, w, b, h0, c0):
        hs, (h, c) = lstm_scan(xw, w, b, h0, c0)
        return (hs * wt).sum() + (h ** 2).sum() + (c ** 3).sum()

    args = (xw, w, b, h0, c0)
    for auto, mine in zip(jax.grad(autodiff, range(5))(*args), jax.grad(custom, range(5))(*args)):
        np.testing.assert_allclose(auto, mine, rtol=1e-4, atol=1e-5)


def test_lstm_gates_are_the_textbook_cell():
    """The one-tanh gates equal σ, σ, tanh, σ of the four slices (the cell of Hochreiter and
    Schmidhuber with a forget gate)."""
    r = np.random.default_rng(1)
    xw, w = jnp.asarray(r.normal(size=(3, 16)) * 3), jnp.asarray(r.normal(size=(4, 16)))
    b, h, c = (jnp.asarray(r.normal(size=s)) for s in ((16,), (3, 4), (3, 4)))
    (h1, c1), _ = _lstm_gates((h, c), xw, w, b)
    i, f, g, o = jnp.split(xw + h @ w + b, 4, axis=-1)
    sig = jax.nn.sigmoid
    c_ref = sig(f) * c + sig(i) * jnp.tanh(g)
    np.testing.assert_allclose(c1, c_ref, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(h1, sig(o) * jnp.tanh(c_ref), rtol=1e-5, atol=1e-6)


def test_radial_log_det_matches_jacobian():
    bij = RadialTanh(radial_groups(ACT, 2))
    for x in ([0.3, -1.2, 0.7], [1e-6, 2e-6, -0.1], [2.5, 0.1, -3.0]):
        x = jnp.asarray(x)
        _, log_det = bij.forward_and_log_det(x)
        jac = jax.jacfwd(lambda u: bij.forward_and_log_det(u)[0])(x)
        assert float(log_det) == pytest.approx(float(jnp.linalg.slogdet(jac)[1]), abs=1e-4)


def test_radial_commutes_with_rotations_and_reaches_the_disk():
    group = load_group("R6")
    bij = squash_bijector("radial", ACT, 2)
    x = jnp.asarray(np.random.default_rng(0).normal(size=(50, 3)) * 3)
    y = bij.forward(x)
    assert float(jnp.linalg.norm(y[:, :2], axis=-1).max()) < 1.0
    for ra in representation(ACT, group):
        np.testing.assert_allclose(bij.forward(x @ ra.T), y @ ra.T, atol=1e-5)
    # the per-component tanh box is not R6-invariant: it breaks this identity
    tanh = squash_bijector("tanh", ACT, 2)
    ra = representation(ACT, group)[1]
    assert float(jnp.abs(tanh.forward(x @ ra.T) - tanh.forward(x) @ ra.T).max()) > 1e-2
