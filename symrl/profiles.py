"""Named budgets: `paper` is the paper's protocol, `cpu` and `quick` trade cost for time openly.

A profile is a set of dotted overrides applied on top of the spec file (and under `--set`).
Keys under `agent.params.` apply only to agents that have that parameter (an MLP agent has no
recurrent window, for example).  Numbers for `cpu` were chosen by measurement: see
docs/profiles.md and benchmarks/results/.
"""

from __future__ import annotations

from typing import Any

PROFILES: dict[str, dict[str, Any]] = {
    # The paper: 100k env steps, batch 32 whole episodes, all |G| copies, eval every 1000 steps.
    "paper": {},
    # Learns on 2 CPU cores in hours: shorter windows, smaller batch, K sampled group copies.
    "cpu": {
        "train.env_steps": 20_000,
        "agent.params.batch_size": 16,
        "agent.params.seq_len": 64,
        "agent.params.group_samples": 4,
    },
    # A first look and the tests: minutes.
    "quick": {
        "train.env_steps": 400,
        "train.demos": 4,
        "train.eval_every": 200,
        "eval.episodes": 2,
        "agent.params.batch_size": 4,
        "agent.params.seq_len": 32,
        "agent.params.group_samples": 2,
    },
}
