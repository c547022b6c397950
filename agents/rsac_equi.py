"""RSAC-Equi: the RSAC networks with every layer an equivariant map for the task's group.

Hidden sizes become channels // |G| copies of the regular representation (at least one), the
recurrent cell's gates are regular features, Q is invariant, the actor mean lies in ρ_act and
the log-std is tied where ρ_act demands (so the Gaussian itself is equivariant, unlike the
reference §7.15; there are no peephole weights).  Symmetry holds by construction, so the
default has no augmentation and no aux losses.
"""

from dataclasses import dataclass

from symrl.api import Spaces
from symrl.agents.learner import SoftActorCritic
from symrl.agents.networks import group_types
from symrl.agents.rsac import RSACConfig, make_recurrent
from symrl.registry import register_agent


@dataclass(frozen=True)
class RSACEquiConfig(RSACConfig):
    pass


def make_rsac_equi(config: RSACEquiConfig, spaces: Spaces) -> SoftActorCritic:
    return make_recurrent(config, spaces, group_types(spaces))


register_agent("rsac_equi", RSACEquiConfig, make_rsac_equi,
               "RSAC with equivariant recurrent actor and invariant critic")
