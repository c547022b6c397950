"""Where a run's wall time goes: one named stopwatch that the runner and its rollouts share.

The totals live in the run's counters, so they are checkpointed and survive a resume, and every
evaluation row of metrics.csv carries them (`time/<part>_s`); `benchmarks/run_profile.py`
turns them into seconds per 1,000 env steps.
"""

from __future__ import annotations

import time
from contextlib import contextmanager
from typing import Iterator


class Stopwatch:
    """Accumulates wall seconds per named part into `totals` (a dict it updates in place)."""

    def __init__(self, totals: dict[str, float] | None = None):
        self.totals = {} if totals is None else totals

    @contextmanager
    def __call__(self, part: str) -> Iterator[None]:
        started = time.perf_counter()
        try:
            yield
        finally:
            self.totals[part] = self.totals.get(part, 0.0) + time.perf_counter() - started
