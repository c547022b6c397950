"""Expert demonstrations: generate them with a task's scripted expert, save and load them.

One `.npz` per episode, `episode_00000.npz`, ..., in the format of `symrl.episodes`, which
records them.  Files without `state` (written before every recording carried it) still load.
"""

from __future__ import annotations

import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from symrl import episodes
from symrl.errors import DataError


class Demo(NamedTuple):
    """One loaded episode; `state` is (L+1, 0) when the file has no state observations."""

    obs: np.ndarray
    state: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    discounts: np.ndarray
    expert: bool
    path: str


@dataclass(frozen=True)
class DemoSummary:
    """What `generate_demos` produced; `str()` is the line the CLI prints."""

    episodes: int
    successes: int
    lengths: tuple[int, ...]
    out_dir: str

    @property
    def mean_length(self) -> float:
        return float(np.mean(self.lengths)) if self.lengths else 0.0

    @property
    def std_length(self) -> float:
        return float(np.std(self.lengths)) if self.lengths else 0.0

    def __str__(self) -> str:
        return (f"{self.episodes} demos in {self.out_dir}: {self.successes}/{self.episodes} successful, "
                f"length {self.mean_length:.1f} ± {self.std_length:.1f} steps")


def generate_demos(task: Any, n: int, out_dir: str | Path, seed: int = 0, start: int = 0) -> DemoSummary:
    """Run the task's expert for n episodes, episodes start .. start + n - 1 (episode i: file
    `episode_<i>.npz`, env seed and expert seed seed + i).

    Every episode is saved, successful or not, so the summary's success count is honest; the
    runner decides what to load.  Each file is written atomically, so a kill leaves whole
    episodes only.  The state observation is read from the same simulation.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    lengths, successes = [], 0
    for i in range(start, start + n):
        env = task.make_env(seed + i, "pomdp")
        policy = task.expert(seed + i)
        if policy is None:
            raise DataError(f"task {type(task).__name__} has no scripted expert to record demos with")
        recording = episodes.rollout(env, lambda obs, prev: np.asarray(policy(env), np.float64))
        recording.save(out / f"episode_{i:05d}.npz")
        successes += recording.success
        lengths.append(recording.length)
    return DemoSummary(n, successes, tuple(lengths), str(out))


def load_demos(directory: str | Path, obs_dim: int, action_dim: int) -> list[Demo]:
    """Load every `*.npz` episode in `directory` (sorted by name), checked.

    Raises DataError naming the file and what is wrong (missing, truncated, wrong shapes, NaN).
    """
    path = Path(directory)
    if not path.is_dir():
        raise DataError(f"{path}: demonstration directory not found")
    files = sorted(path.glob("*.npz"))
    if not files:
        raise DataError(f"{path}: no demonstration files (*.npz)")
    return [_load_one(f, obs_dim, action_dim) for f in files]


def _load_one(file: Path, obs_dim: int, action_dim: int) -> Demo:
    try:
        with np.load(file, allow_pickle=False) as data:
            episode = {k: data[k] for k in data.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise DataError(f"{file}: not a readable .npz file (truncated or corrupt: {exc})") from None
    missing = [k for k in ("obs", "actions", "rewards", "discounts") if k not in episode]
    if missing:
        raise DataError(f"{file}: missing key(s) {', '.join(missing)} (has {', '.join(episode)})")
    obs, actions = episode["obs"], episode["actions"]
    length = actions.shape[0] if actions.ndim == 2 else -1
    checks = [
        (actions.ndim == 2 and actions.shape[1] == action_dim,
         f"actions has shape {actions.shape}, expected (L, {action_dim})"),
        (obs.ndim == 2 and obs.shape == (length + 1, obs_dim),
         f"obs has shape {obs.shape}, expected (L+1, {obs_dim}) with L = {length}"),
        ("state" not in episode or (episode["state"].ndim == 2
                                    and episode["state"].shape[0] == length + 1),
         f"state has shape {episode.get('state', np.zeros(0)).shape}, expected (L+1, state_dim) "
         f"with L = {length}"),
        (episode["rewards"].shape == (length,), f"rewards has shape {episode['rewards'].shape}, "
                                                f"expected ({length},)"),
        (episode["discounts"].shape == (length,), f"discounts has shape "
                                                  f"{episode['discounts'].shape}, expected ({length},)"),
        (length >= 1, "the episode has no steps"),
    ]
    for ok, message in checks:
        if not ok:
            raise DataError(f"{file}: {message}")
    for key in ("obs", "state", "actions", "rewards", "discounts"):
        if key in episode and not np.all(np.isfinite(episode[key])):
            raise DataError(f"{file}: {key} contains NaN or inf")
    state = episode.get("state", np.zeros((length + 1, 0)))
    return Demo(obs, state, actions, episode["rewards"], episode["discounts"],
                bool(episode.get("expert", True)), str(file))
