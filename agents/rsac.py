"""RSAC and its symmetric variants: separate recurrent actor and critic (pomdp-baselines style).

Per step the RNN reads concat(ReLU(embed(prev action) 16), ReLU(embed(obs) 32)); the actor
head reads [h, ReLU(obs→32)], the critic's twin Q heads read [h, ReLU([obs, action]→48)];
heads 128-128.  RSAC-Aug, RSAC-Aux and RSAC-Aug-Aux are this one agent with other defaults
for `augment` and the two aux weights.  See `symrl.agents.learner` for the update.
"""

from dataclasses import dataclass, field
from typing import Literal

from symrl.api import Spaces
from symrl.agents.learner import SoftActorCritic, SoftActorCriticConfig
from symrl.agents.networks import NetTypes, build_networks, plain_types
from symrl.errors import SpecError
from symrl.registry import register_agent


@dataclass(frozen=True)
class RSACConfig(SoftActorCriticConfig):
    batch_size: int = field(default=32, metadata={"min": 1})
    seq_len: int = field(default=200, metadata={"min": 1, "max": 200})
    obs_embed: int = field(default=32, metadata={"min": 1})
    action_embed: int = field(default=16, metadata={"min": 1})
    rnn: Literal["lstm", "gru"] = "lstm"
    rnn_hidden: int = field(default=128, metadata={"min": 1})
    augment: bool = False
    group_samples: int = field(default=0, metadata={"min": 0})
    critic_aux_weight: float = field(default=0.0, metadata={"min": 0.0})
    actor_aux_weight: float = field(default=0.0, metadata={"min": 0.0})

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.group_samples == 1 and self.uses_symmetry:
            raise SpecError("params.group_samples: 1 keeps only the original history, so "
                            "augmentation and aux losses would do nothing; use 0 (all) or ≥ 2")

    @property
    def uses_symmetry(self) -> bool:
        return self.augment or self.critic_aux_weight > 0 or self.actor_aux_weight > 0

    def copies(self, order: int) -> int:
        """All |G| when group_samples is 0, else min(group_samples, |G|); 1 without symmetry."""
        if not self.uses_symmetry:
            return 1
        return order if self.group_samples == 0 else min(self.group_samples, order)


@dataclass(frozen=True)
class RSACAugConfig(RSACConfig):
    augment: bool = True


@dataclass(frozen=True)
class RSACAuxConfig(RSACConfig):
    critic_aux_weight: float = field(default=1.0, metadata={"min": 0.0})
    actor_aux_weight: float = field(default=1.0, metadata={"min": 0.0})


@dataclass(frozen=True)
class RSACAugAuxConfig(RSACAuxConfig):
    augment: bool = True


def make_recurrent(config: RSACConfig, spaces: Spaces, types: NetTypes) -> SoftActorCritic:
    """The recurrent learner on `types` (plain or equivariant)."""
    nets = build_networks(types, config.hidden, dict(
        obs_embed=config.obs_embed, action_embed=config.action_embed, rnn=config.rnn,
        rnn_hidden=config.rnn_hidden), critic_layer_norm=config.critic_layer_norm)
    return SoftActorCritic(nets, spaces, config)


def make_rsac(config: RSACConfig, spaces: Spaces) -> SoftActorCritic:
    return make_recurrent(config, spaces, plain_types(spaces.obs_dim, spaces.action_dim))


register_agent("rsac", RSACConfig, make_rsac, "recurrent SAC (separate LSTM actor and critic)")
register_agent("rsac_aug", RSACAugConfig, make_rsac, "RSAC trained on all g·h (augmentation)")
register_agent("rsac_aux", RSACAuxConfig, make_rsac,
               "RSAC with critic-invariance and actor-equivariance aux losses")
register_agent("rsac_aug_aux", RSACAugAuxConfig, make_rsac, "RSAC with augmentation and aux losses")
