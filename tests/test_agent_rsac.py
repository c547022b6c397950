"""RSAC learner behaviour: what the actor loss sees, invariance from aux losses, memory."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from symrl.agents import sac_losses as L
from symrl.agents.rsac import RSACAuxConfig, RSACConfig, make_rsac
from symrl.agents.squash import sample_and_log_prob
from symrl.api import Batch, Spaces
from symrl.errors import SpecError
from symrl.groups import load_group
from symrl.reps import Layout
from fake_envs import CueMemory, episodes_to_batch, run_episode, scalar_spaces

SMALL = dict(obs_embed=8, action_embed=8, rnn_hidden=16, hidden=(32, 32))


def _peg_like_batch(b=6, t=8, seed=0):
    rng = np.random.default_rng(seed)
    f32 = lambda x: np.asarray(x, np.float32)
    return Batch(f32(rng.normal(size=(b, t + 1, 9))), f32(rng.uniform(-1, 1, (b, t, 3))),
                 f32(rng.normal(size=(b, t))), np.ones((b, t), np.float32),
                 f32(np.arange(t)[None] < rng.integers(3, t + 1, (b, 1))))


def _peg_spaces():
    obs = Layout.of([("tip", "vector", 3), ("force", "vector", 3), ("torque", "pseudovector", 3)])
    return Spaces.build(obs, Layout.of([("delta", "vector", 3)]), load_group("FxyR4"))


@pytest.mark.slow
def test_actor_loss_uses_the_critic_before_its_step():
    agent = make_rsac(RSACConfig(**SMALL), _peg_spaces())
    state, batch = agent.init(jax.random.PRNGKey(0)), _peg_like_batch()
    new_state, metrics = agent.update(state, batch)
    _, _, k_policy = jax.random.split(state["rng"], 3)
    prev = jnp.concatenate([jnp.zeros_like(batch.actions[:, :1]), batch.actions], 1)
    z, _ = agent.nets.actor_encode(state["actor"], batch.obs, prev, None)
    mean, log_std = agent.nets.actor_head(state["actor"], z, batch.obs)
    action, log_prob = sample_and_log_prob(mean, log_std, agent.bijector, k_policy)

    def loss_with(critic):
        zc, _ = agent.nets.critic_encode(critic, batch.obs, prev, None)
        q1, q2 = agent.nets.critic_q(critic, zc[:, :-1], batch.obs[:, :-1], action[:, :-1])
        return float(L.actor_loss(q1, q2, log_prob[:, :-1], jnp.exp(state["log_alpha"]),
                                  batch.mask))

    before, after = loss_with(state["critic"]), loss_with(new_state["critic"])
    assert abs(before - after) > 1e-7                     # the critic did move
    np.testing.assert_allclose(float(metrics["actor_loss"]), before, rtol=1e-5, atol=1e-7)


@pytest.mark.slow
def test_aux_loss_makes_the_critic_invariant():
    spaces, batch = _peg_spaces(), _peg_like_batch()
    # fit a critic with a negligible aux weight (so it is measured but not enforced) ...
    loose = make_rsac(RSACAuxConfig(**SMALL, lr=3e-3, critic_aux_weight=1e-9), spaces)
    state = loose.init(jax.random.PRNGKey(0))
    for _ in range(150):
        state, metrics = loose.update(state, batch)
    start = float(metrics["critic_aux_loss"])
    # ... then switch the aux loss on: the same critic becomes invariant
    strict = make_rsac(RSACAuxConfig(**SMALL, lr=3e-3), spaces)
    for _ in range(150):
        state, metrics = strict.update(state, batch)
    assert float(metrics["critic_aux_loss"]) < start / 10.0, (start, metrics["critic_aux_loss"])


@pytest.mark.slow
def test_rsac_learns_to_remember_a_cue():
    env, agent = CueMemory(delay=2, seed=0), make_rsac(
        RSACConfig(**SMALL, lr=3e-3, seq_len=3, batch_size=32, gamma=0.9), scalar_spaces(2, 1))
    state, key, episodes = agent.init(jax.random.PRNGKey(0)), jax.random.PRNGKey(1), []
    for it in range(400):
        key, k = jax.random.split(key)
        episodes.append(run_episode(env, agent, state, k))
        idx = np.random.default_rng(it).integers(0, len(episodes), 32)
        state, _ = agent.update(state, episodes_to_batch([episodes[i] for i in idx], 3))
    returns = [run_episode(env, agent, state, jax.random.PRNGKey(i), True)["rewards"].sum()
               for i in range(20)]
    assert np.mean(returns) > 0.8, returns


@pytest.mark.slow
def test_behaviour_cloning_pulls_the_actor_to_demonstrated_actions_only():
    spaces, batch = _peg_spaces(), _peg_like_batch()
    batch = batch._replace(actions=0.5 * batch.actions)          # inside the action set
    demo = batch._replace(expert=np.ones(6, np.float32))
    own = batch._replace(expert=np.zeros(6, np.float32))
    plain, cloning = (make_rsac(RSACConfig(**SMALL, lr=3e-3, bc_weight=w), spaces)
                      for w in (0.0, 10.0))
    state = plain.init(jax.random.PRNGKey(0))
    # on the agent's own data the term is exactly absent ...
    a, _ = plain.update(state, own)
    b, _ = cloning.update(state, own)
    for x, y in zip(jax.tree_util.tree_leaves(a["actor"]), jax.tree_util.tree_leaves(b["actor"])):
        np.testing.assert_allclose(x, y, rtol=1e-6, atol=1e-7)
    # ... on demonstrations it drives the deterministic action to the demonstrated one
    first = None
    for _ in range(100):
        state, metrics = cloning.update(state, demo)
        first = float(metrics["bc_loss"]) if first is None else first
    assert float(metrics["bc_loss"]) < first / 3.0, (first, metrics["bc_loss"])


def _critic_loss_with_target_offset(offset, **options):
    """The critic loss of one update whose target critic outputs about `offset` everywhere."""
    agent = make_rsac(RSACConfig(**SMALL, **options), _peg_spaces_with_bounds())
    state = agent.init(jax.random.PRNGKey(0))
    target = jax.tree_util.tree_map(lambda x: x, state["target"])
    for head in ("q/~/q1/~/equi_linear_2", "q/~/q2/~/equi_linear_2"):
        target[head] = {**target[head], "b0": target[head]["b0"] + offset}
    _, metrics = agent.update({**state, "target": target}, _peg_like_batch())
    return float(metrics["critic_loss"])


def _peg_spaces_with_bounds():
    spaces = _peg_spaces()
    return Spaces.build(spaces.obs_layout, spaces.action_layout, spaces.group,
                        lambda gamma: (-1.0, 1.0))


@pytest.mark.slow
def test_td_clip_keeps_targets_inside_the_return_bounds():
    # Q ≈ 0 initially, so the loss is about 2·mean y²: with y clipped to [-1, 1] it is at most 2
    assert _critic_loss_with_target_offset(100.0, td_clip=True) <= 2.0 + 1e-3
    assert _critic_loss_with_target_offset(100.0) > 1000.0


def test_td_clip_needs_bounds_from_the_task():
    with pytest.raises(SpecError, match="td_clip"):
        make_rsac(RSACConfig(**SMALL, td_clip=True), _peg_spaces())


@pytest.mark.slow
def test_a_layer_normalised_critic_is_bounded_by_its_output_layer():
    """LayerNorm makes each hidden layer's norm independent of the input's scale, so Q cannot
    grow without bound as actions or observations move away from the data (RLPD's argument)."""
    agent = make_rsac(RSACConfig(**SMALL, critic_layer_norm=True), _peg_spaces())
    plain = make_rsac(RSACConfig(**SMALL), _peg_spaces())
    batch = _peg_like_batch()
    prev = jnp.concatenate([jnp.zeros_like(batch.actions[:, :1]), batch.actions], 1)

    def q_range(learner, scale):
        critic = learner.init(jax.random.PRNGKey(0))["critic"]
        z, _ = learner.nets.critic_encode(critic, batch.obs, prev, None)
        q1, _ = learner.nets.critic_q(critic, z[:, :-1], batch.obs[:, :-1], batch.actions * scale)
        return float(jnp.abs(q1).max())

    assert q_range(agent, 1e4) < 3 * q_range(agent, 1.0)
    assert q_range(plain, 1e4) > 100 * q_range(plain, 1.0)
