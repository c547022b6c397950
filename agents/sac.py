"""SAC-State and SAC-Obs: Markov MLP actor and twin critics (128-128) on the current input.

The runner feeds either the privileged state (sac_state, with a trivial group) or the POMDP
observation (sac_obs).  Every valid step of the sampled windows is one transition; the
reference samples 64 transitions, which is the default here (64 windows of length 1).
"""

from dataclasses import dataclass, field
from typing import Literal

from symrl.api import Spaces
from symrl.agents.learner import LearnerSettings, SoftActorCritic
from symrl.agents.networks import build_networks, plain_types
from symrl.errors import SpecError
from symrl.registry import register_agent


@dataclass(frozen=True)
class SACConfig:
    batch_size: int = field(default=64, metadata={"min": 1})
    seq_len: int = field(default=1, metadata={"min": 1, "max": 200})
    lr: float = field(default=3e-4, metadata={"gt": 0.0})
    alpha_lr: float = field(default=1e-3, metadata={"gt": 0.0})
    gamma: float = field(default=0.9, metadata={"min": 0.0, "max": 1.0})
    tau: float = field(default=0.005, metadata={"min": 0.0, "max": 1.0})
    init_alpha: float = field(default=0.1, metadata={"gt": 0.0})
    hidden: tuple[int, ...] = (128, 128)
    squash: Literal["tanh", "radial"] = "radial"
    # Not in the paper: a behaviour-cloning pull towards the demonstrations (see docs/profiles.md)
    bc_weight: float = field(default=0.0, metadata={"min": 0.0})

    def __post_init__(self) -> None:
        if not self.hidden or min(self.hidden) < 1:
            raise SpecError(f"params.hidden: expected positive layer sizes, got {self.hidden}")


def settings_of(config) -> dict:
    """The learner numbers every SAC-family config shares."""
    return dict(lr=config.lr, alpha_lr=config.alpha_lr, gamma=config.gamma, tau=config.tau,
                init_alpha=config.init_alpha, squash=config.squash, bc_weight=config.bc_weight)


def make_sac(config: SACConfig, spaces: Spaces) -> SoftActorCritic:
    nets = build_networks(plain_types(spaces.obs_dim, spaces.action_dim), config.hidden, None)
    return SoftActorCritic(nets, spaces, LearnerSettings(**settings_of(config)))


register_agent("sac_state", SACConfig, make_sac,
               "SAC with MLPs on the privileged state (the runner passes the state spaces)",
               observation="state")
register_agent("sac_obs", SACConfig, make_sac, "SAC with MLPs on the current POMDP observation")
