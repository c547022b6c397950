"""The critic's two Q evaluations of one update in one call (networks.TwinQHead.with_policy):
the same values as two calls, and gradients only where the learner wants them."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from symrl.agents.networks import build_networks, group_types, plain_types
from symrl.api import Spaces
from symrl.groups import load_group
from symrl.reps import Layout

RECURRENT = dict(obs_embed=8, action_embed=8, rnn="lstm", rnn_hidden=16)


def _spaces():
    obs = Layout.of([("tip", "vector", 3), ("force", "vector", 3), ("torque", "pseudovector", 3)])
    return Spaces.build(obs, Layout.of([("delta", "vector", 3)]), load_group("FxyR4"))


def _networks(kind):
    spaces = _spaces()
    if kind == "markov":
        return build_networks(plain_types(9, 3), (32, 32), None, critic_layer_norm=True)
    types = group_types(spaces) if kind == "equivariant" else plain_types(9, 3)
    return build_networks(types, (32, 32), RECURRENT, critic_layer_norm=kind == "plain")


@pytest.mark.parametrize("kind", ["plain", "equivariant", "markov"])
def test_q_with_policy_is_two_q_calls_with_the_second_frozen(kind):
    nets = _networks(kind)
    rng = np.random.default_rng(0)
    obs = jnp.asarray(rng.normal(size=(3, 5, 9)), jnp.float32)
    act, pi_act = (jnp.asarray(rng.uniform(-1, 1, (3, 5, 3)), jnp.float32) for _ in range(2))
    critic = nets.init_critic(jax.random.PRNGKey(1), obs, act, act)
    z, _ = nets.critic_encode(critic, obs, act, None)

    (q1, q2), (pq1, pq2) = nets.critic_q_with_policy(critic, z, obs, act, pi_act)
    for got, want in zip((q1, q2, pq1, pq2), (*nets.critic_q(critic, z, obs, act),
                                              *nets.critic_q(critic, z, obs, pi_act))):
        np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-6)

    # a loss of both pairs: the critic and z learn from the data actions' Q alone, the policy's
    # actions from their own Q with the critic as it is
    weights = jnp.asarray(rng.normal(size=(4, 3, 5)), jnp.float32)

    def both(critic, z, pi_act):
        (q1, q2), (pq1, pq2) = nets.critic_q_with_policy(critic, z, obs, act, pi_act)
        return sum(jnp.sum(w * q) for w, q in zip(weights, (q1, q2, pq1, pq2)))

    def data_only(critic, z):
        return sum(jnp.sum(w * q) for w, q in zip(weights, nets.critic_q(critic, z, obs, act)))

    def policy_only(pi_act):
        return sum(jnp.sum(w * q) for w, q in zip(weights[2:], nets.critic_q(critic, z, obs, pi_act)))

    got = jax.grad(both, argnums=(0, 1, 2))(critic, z, pi_act)
    want = (*jax.grad(data_only, argnums=(0, 1))(critic, z), jax.grad(policy_only)(pi_act))
    for g, w in zip(jax.tree_util.tree_leaves(got), jax.tree_util.tree_leaves(want)):
        np.testing.assert_allclose(g, w, rtol=1e-4, atol=1e-6)
