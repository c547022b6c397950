"""What a run will cost: its whole wall time, estimated from its first updates, and an ETA.

A run's time is its gradient updates (phase 1's and one per env step in phase 2, about 94 % of a
`cpu`-profile run, benchmarks/results/run_profile.md) plus its env steps with the policy acting,
in training and in the evaluations.  Both rates are measured on this machine early in the run:
the update from a stretch of phase 1 after the first (which compiles), the env step from a
probe episode on an env of its own, so that the run's random streams are untouched.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Rates:
    """Seconds per gradient update, and per env step with the policy acting."""

    update_s: float
    step_s: float


@dataclass(frozen=True)
class Work:
    """What is left of a run, counted in updates and env steps."""

    phase1_updates: int
    phase2_env_steps: int
    updates_per_step: float
    evaluations: int
    eval_episodes: int
    max_episode_steps: int

    def seconds(self, rates: Rates) -> tuple[float, float]:
        """(phase 1, phase 2) wall seconds at these rates; evaluations count whole episodes,
        an upper bound, since a success ends one early."""
        phase1 = self.phase1_updates * rates.update_s
        eval_steps = self.evaluations * self.eval_episodes * self.max_episode_steps
        phase2 = (self.phase2_env_steps * self.updates_per_step * rates.update_s
                  + (self.phase2_env_steps + eval_steps) * rates.step_s)
        return phase1, phase2


def evaluations_left(next_eval: int, budget: int, eval_every: int) -> int:
    """Evaluations still to run: at `next_eval`, at every multiple of `eval_every` after it,
    and at the budget (Runner._schedule_next_eval)."""
    return 0 if next_eval > budget else math.ceil((budget - next_eval) / eval_every) + 1


def duration(seconds: float) -> str:
    """'2 h 05 min', '22 min', '40 s': what a person reads at a glance."""
    if seconds >= 3600:
        hours, rest = divmod(round(seconds / 60), 60)
        return f"{hours} h {rest:02d} min"
    if seconds >= 60:
        return f"{round(seconds / 60)} min"
    return f"{max(0, round(seconds))} s"
