"""SAC-State and SAC-Obs: Markov MLP actor and twin critics (128-128) on the current input.

The runner feeds either the privileged state (sac_state, with a trivial group) or the POMDP
observation (sac_obs).  Every valid step of the sampled windows is one transition; the
reference samples 64 transitions, which is the default here (64 windows of length 1).
"""

from dataclasses import dataclass, field

from symrl.api import Spaces
from symrl.agents.learner import SoftActorCritic, SoftActorCriticConfig
from symrl.agents.networks import build_networks, plain_types
from symrl.registry import register_agent


@dataclass(frozen=True)
class SACConfig(SoftActorCriticConfig):
    batch_size: int = field(default=64, metadata={"min": 1})
    seq_len: int = field(default=1, metadata={"min": 1, "max": 200})


def make_sac(config: SACConfig, spaces: Spaces) -> SoftActorCritic:
    nets = build_networks(plain_types(spaces.obs_dim, spaces.action_dim), config.hidden, None,
                          critic_layer_norm=config.critic_layer_norm)
    return SoftActorCritic(nets, spaces, config)


register_agent("sac_state", SACConfig, make_sac,
               "SAC with MLPs on the privileged state (the runner passes the state spaces)",
               observation="state")
register_agent("sac_obs", SACConfig, make_sac, "SAC with MLPs on the current POMDP observation")
