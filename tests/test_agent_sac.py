"""The MLP SAC agent learns a one-step bandit; the config validates its fields."""

import jax
import numpy as np
import pytest

from symrl.agents.sac import SACConfig, make_sac
from symrl.agents.rsac import RSACAugConfig
from symrl.errors import SpecError
from fake_envs import Bandit, episodes_to_batch, run_episode, scalar_spaces


@pytest.mark.slow
def test_sac_learns_a_bandit():
    env, agent = Bandit(target=0.5), make_sac(SACConfig(lr=3e-3, hidden=(32, 32)), scalar_spaces(1, 1))
    state, key, episodes = agent.init(jax.random.PRNGKey(0)), jax.random.PRNGKey(1), []
    for it in range(300):
        key, k = jax.random.split(key)
        episodes.append(run_episode(env, agent, state, k))
        idx = np.random.default_rng(it).integers(0, len(episodes), 64)
        state, metrics = agent.update(state, episodes_to_batch([episodes[i] for i in idx], 1))
    action = run_episode(env, agent, state, key, deterministic=True)["actions"][0, 0]
    assert abs(action - 0.5) < 0.15, action
    assert set(metrics) >= {"critic_loss", "actor_loss", "critic_aux_loss", "actor_aux_loss",
                            "alpha", "entropy", "q_mean"}


def test_configs_reject_bad_values():
    with pytest.raises(SpecError, match="params.hidden"):
        SACConfig(hidden=())
    with pytest.raises(SpecError, match="params.group_samples"):
        RSACAugConfig(group_samples=1)


def test_every_agent_name_is_registered_with_paper_defaults():
    from symrl.registry import agents
    table = agents()
    for name in ("sac_state", "sac_obs", "rsac", "rsac_aug", "rsac_aux", "rsac_aug_aux", "rsac_equi"):
        assert name in table, name
    aug_aux = table["rsac_aug_aux"].config()
    assert (aug_aux.augment, aug_aux.critic_aux_weight, aug_aux.actor_aux_weight) == (True, 1.0, 1.0)
    assert table["rsac"].config().gamma == 0.9 and table["rsac"].config().rnn_hidden == 128
