"""Named budgets: `paper` is the paper's protocol, `cpu` and `quick` trade cost for time openly
(and `cpu` adds one measured fix, a layer-normalised critic).

A profile is a set of dotted overrides applied on top of the spec file (and under `--set`).
Keys under `agent.params.` apply only to agents that have that parameter (an MLP agent has no
recurrent window, for example).  Numbers for `cpu` were chosen by measurement: see
docs/profiles.md and benchmarks/results/.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Cap:
    """Lower a value to at most `limit`, keep a smaller one (quick never adds demos to a task
    that has none, or more warm-up than the spec asks for)."""

    limit: int


PROFILES: dict[str, dict[str, Any]] = {
    # The paper: 100k env steps, batch 32 whole episodes, all |G| copies, eval every 1000 steps.
    "paper": {},
    # Learns on one CPU core in about 35 min: 20k env steps, 8 windows of 64 steps, 2 of the |G|
    # group copies per batch (the identity and one drawn at random; RSAC-Aug-Aux, FxyR4: about
    # 0.07 s per update on one core, against 1.7 s on two for the paper's 32 × 200 × 8).  4
    # copies learned no faster in env steps at twice the cost.  10k steps were too few for 2 of 3
    # seeds.
    # LayerNorm in the critic (not in the paper): without it phase 1's critic diverged on 2 of 5
    # RSAC-Aug-Aux seeds and on RSAC-Equi, and those runs never learned (docs/profiles.md).
    # A cap: a spec that already asks for fewer steps (the 10k-step hardware setting) keeps them.
    "cpu": {
        "train.env_steps": Cap(20_000),
        "agent.params.batch_size": 8,
        "agent.params.seq_len": 64,
        "agent.params.group_samples": 2,
        "agent.params.critic_layer_norm": True,
    },
    # A first look and the tests: minutes.
    "quick": {
        "train.env_steps": 400,
        "train.demos": Cap(4),
        "train.warmup_steps": Cap(200),
        "train.eval_every": 200,
        "eval.episodes": 2,
        "agent.params.batch_size": 4,
        "agent.params.seq_len": 32,
        "agent.params.group_samples": 2,
    },
}
