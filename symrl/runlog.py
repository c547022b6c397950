"""What a run tells its user: a progress bar on a terminal, plain lines in a log, TensorBoard.

On a terminal the bar shows progress and each evaluation prints a line under it.  Without one
(`symrl run ... > run.log 2>&1`, a batch job, CI) there is no bar, so phase 1 also prints a line
at each tenth: a log then tells a working run from a stuck one.  `quiet` silences both.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

from tqdm import tqdm

from symrl import eta
from symrl.spec import Spec

PHASE1_LINES = 10     # without a bar, phase 1 prints a line at each tenth of its updates


def next_phase1_line(done: int, total: int) -> int:
    """The first update count after `done` that reaches phase 1's next tenth: the runner stops
    there, so that every tenth gets its line even when checkpoints are further apart."""
    return -(-(done * PHASE1_LINES // total + 1) * total // PHASE1_LINES)


def wants_bar() -> bool:
    """A bar only redraws on a terminal; in a file or CI log it is noise."""
    return sys.stderr.isatty() and not os.environ.get("CI")


class RunLogger:
    """Progress (steps/s, phase, last success rate), one line per evaluation, and namespaced
    TensorBoard scalars."""

    def __init__(self, run_dir: Path, spec: Spec, env_steps: int, quiet: bool):
        from tensorboardX import SummaryWriter  # heavy import: only when a run starts
        self.quiet = quiet
        self.lines_only = not quiet and not wants_bar()
        self.writer = SummaryWriter(str(run_dir / "tb"))
        self.bar = tqdm(total=spec.train.env_steps, initial=min(env_steps, spec.train.env_steps),
                        desc=f"{spec.name}/{spec.agent.name}", unit="step",
                        disable=quiet or self.lines_only, dynamic_ncols=True)
        self.success = float("nan")
        self.phase1_tenths = 0

    def __enter__(self) -> "RunLogger":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.bar.close()
        self.writer.close()

    def note(self, text: str) -> None:
        if not self.quiet:
            tqdm.write(text, file=sys.stderr)

    def _scalars(self, prefix: str, values: dict[str, Any], step: int) -> None:
        for key, value in values.items():
            if isinstance(value, (int, float)):
                self.writer.add_scalar(key if "/" in key else f"{prefix}/{key}", value, step)

    def estimate(self, total_s: float, phase1_s: float, phase2_s: float, untimed_steps: bool,
                 paper_on_cpu: bool) -> None:
        """The one line that says what the whole run will cost on this machine."""
        untimed = "; its env steps not timed (not a simulation)" if untimed_steps else ""
        cpu = ("; the paper profile on a CPU: --profile cpu is the protocol at a CPU's budget "
               "(docs/profiles.md)") if paper_on_cpu else ""
        self.note(f"estimated wall time of the whole run on this machine: {eta.duration(total_s)} "
                  f"(phase 1 {eta.duration(phase1_s)} to go, phase 2 {eta.duration(phase2_s)})"
                  f"{untimed}{cpu}")

    def phase1(self, done: int, total: int, metrics: dict[str, float], wall_time_s: float,
               eta_s: float | None = None) -> None:
        self.bar.set_postfix_str(f"phase 1: {done}/{total} updates{_eta(eta_s)}")
        self._scalars("phase1", metrics, done)
        tenths = done * PHASE1_LINES // total
        if self.lines_only and tenths > self.phase1_tenths:
            self.note(f"phase 1: {done}/{total} updates ({100 * tenths // PHASE1_LINES} %), "
                      f"{wall_time_s:.0f} s{_eta(eta_s)}")
        self.phase1_tenths = tenths

    def episode(self, counters: Any, result: Any, metrics: dict[str, float],
                eta_s: float | None = None) -> None:
        self.bar.update(min(counters.env_steps, self.bar.total) - self.bar.n)
        self.bar.set_postfix_str(f"phase 2, success {self.success:.2f}, ep len {result.length}"
                                 f"{_eta(eta_s)}")
        self._scalars("train", {**metrics, "episode_length": result.length,
                                "episode_return": result.ret}, counters.env_steps)

    def evaluation(self, row: dict[str, Any], eta_s: float | None = None) -> None:
        self.success = row["success_rate"]
        self._scalars("eval", {k: v for k, v in row.items() if not k.startswith("train/")},
                      int(row["env_steps"]))
        self.writer.flush()
        self.note(f"eval @ {row['env_steps']} env steps: success {row['success_rate']:.2f}, "
                  f"length {row['mean_length']:.1f}, return {row['mean_return']:.2f}, "
                  f"{row['wall_time_s']:.0f} s{_eta(eta_s)}{_impossible(row)}")


def _impossible(row: dict[str, Any]) -> str:
    """Episodes whose physics reached a state its world could not (env.impossible), if any."""
    n = row.get("impossible_episodes") or 0
    return f"; {n:.0f} episodes reached a state out of the physics' reach" if n else ""


def _eta(seconds: float | None) -> str:
    return "" if seconds is None else f", ETA {eta.duration(seconds)}"
