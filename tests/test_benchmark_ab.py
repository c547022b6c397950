"""benchmarks/update_ab.py times a revision's networks and learner in the work tree's process:
the swap must reach the agent factories and must not outlive its block."""

import sys
from pathlib import Path

import pytest

from symrl.agents import rsac, sac

REPO = Path(__file__).parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))
import update_ab  # noqa: E402


@pytest.mark.skipif(not (REPO / ".git").exists(), reason="needs a git checkout")
def test_a_revision_replaces_networks_and_learner_in_the_agent_modules_until_the_block_ends():
    shipped = (rsac.build_networks, rsac.SoftActorCritic, sac.build_networks)
    with update_ab.revision_in_use("HEAD"):
        assert rsac.build_networks.__module__ == "symrl.agents.networks@HEAD"
        assert rsac.SoftActorCritic.__module__ == "symrl.agents.learner@HEAD"
        assert sac.build_networks is rsac.build_networks
    assert (rsac.build_networks, rsac.SoftActorCritic, sac.build_networks) == shipped
