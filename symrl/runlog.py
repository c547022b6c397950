"""What a run tells its user: a progress bar on a terminal, TensorBoard events, one line per eval."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from tqdm import tqdm

from symrl.spec import Spec


class RunLogger:
    """Progress (steps/s, phase, last success rate) and namespaced TensorBoard scalars."""

    def __init__(self, run_dir: Path, spec: Spec, env_steps: int, quiet: bool):
        from tensorboardX import SummaryWriter  # heavy import: only when a run starts
        self.quiet = quiet
        self.writer = SummaryWriter(str(run_dir / "tb"))
        self.bar = tqdm(total=spec.train.env_steps, initial=min(env_steps, spec.train.env_steps),
                        desc=f"{spec.name}/{spec.agent.name}", unit="step", disable=quiet,
                        dynamic_ncols=True)
        self.success = float("nan")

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

    def phase1(self, done: int, total: int, metrics: dict[str, float]) -> None:
        self.bar.set_postfix_str(f"phase 1: {done}/{total} updates")
        self._scalars("phase1", metrics, done)

    def episode(self, counters: Any, result: Any, metrics: dict[str, float]) -> None:
        self.bar.update(min(counters.env_steps, self.bar.total) - self.bar.n)
        self.bar.set_postfix_str(f"phase 2, success {self.success:.2f}, ep len {result.length}")
        self._scalars("train", {**metrics, "episode_length": result.length,
                                "episode_return": result.ret}, counters.env_steps)

    def evaluation(self, row: dict[str, Any]) -> None:
        self.success = row["success_rate"]
        self._scalars("eval", {k: v for k, v in row.items() if not k.startswith("train/")},
                      int(row["env_steps"]))
        self.writer.flush()
        self.note(f"eval @ {row['env_steps']} steps: success {row['success_rate']:.2f}, "
                  f"length {row['mean_length']:.1f}, return {row['mean_return']:.2f}")
