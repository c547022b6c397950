"""Every network family trains through the runner on the peg.

rsac_aug_aux runs on every shipped spec (tests/test_shipped_specs.py); rsac, rsac_aug and
rsac_aux are the same learner and networks with other flags (their losses, augmentation and
training on fake environments are in tests/test_agent_*.py), so the peg runs here cover what differs: the state observation
(sac_state), the MLP networks (sac_obs) and the equivariant networks (rsac_equi).
"""

import numpy as np
import pytest

from markers import slow_cases

from symrl.runner import Runner
from symrl.spec import load_spec

AGENTS = ["sac_state", "sac_obs", "rsac_equi"]
SMALL = ["agent.params.batch_size=2"]


@pytest.mark.parametrize("agent", slow_cases(AGENTS, ["sac_state", "rsac_equi"]))
def test_every_agent_trains_on_the_peg(agent, tmp_path):
    overrides = [*SMALL, "train.env_steps=20", "train.demos=1", "train.eval_every=20",
                 "eval.episodes=1", "train.updates_per_step=0.1"]
    spec = load_spec("square_FxyR4", overrides, profile="quick", agent=agent)
    runner = Runner(spec, run_dir=tmp_path / "r", runs_root=tmp_path, quiet=True)
    history = runner.run()
    assert runner.counters.phase1_updates > 0 and history[-1]["env_steps"] >= 20
    expected = 9 if agent != "sac_state" else runner.task.state_dim
    assert runner.buffer.obs.shape[-1] == expected
    assert all(np.isfinite(v) for k, v in history[-1].items() if k.startswith("train/"))
