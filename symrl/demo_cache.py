"""Where a run's demonstrations come from: a folder the spec names, or a cache made on first use.

The cache lives under `<runs root>/demos/<task>-<hash of its params>/` and is shared by every
agent and seed of the same task (as the paper's human demos were).  Generation holds a file
lock, so a sweep's parallel runs neither race nor duplicate work.  A cache with fewer episodes
than a generation makes (one killed part-way) is completed: the expert is seeded per episode,
so the episodes it adds are those the killed generation would have made.  A demonstrator that
fails more often than the spare allows (the hidden hole's observation-only searcher) gets as
many more episodes as its success so far says, up to MOST per demonstration asked.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from symrl import demos, episodes
from symrl.buffer import Episode
from symrl.config import to_plain
from symrl.errors import DataError
from symrl.spec import Spec

DEMO_SEED = 0
SPARE = 1.15   # generate this many more than asked: only successful episodes are used
MOST = 4       # ... and at most this many per demonstration asked


def cache_dir(spec: Spec, runs_root: Path) -> Path:
    params = json.dumps({"task": spec.task.name, "params": to_plain(spec.task.params)}, sort_keys=True)
    digest = hashlib.sha256(params.encode()).hexdigest()[:12]
    return Path(runs_root) / "demos" / f"{spec.task.name}-{digest}"


def demos_for_run(task: Any, spec: Spec, observation: str, runs_root: Path) -> list[Episode]:
    """`spec.train.demos` expert episodes, as buffer episodes of the agent's observation kind."""
    n = spec.train.demos
    if spec.train.demo_dir:
        folder = Path(spec.train.demo_dir)
        loaded = successful(task, folder)
    else:
        folder = cache_dir(spec, runs_root)
        folder.mkdir(parents=True, exist_ok=True)
        with open(folder / ".lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            loaded = fill(task, spec, folder, n)
    if len(loaded) < n:
        raise DataError(f"{folder}: {len(loaded)} successful demonstrations, the spec asks for {n} "
                        "(train.demos)")
    obs_dim = task.state_dim if observation == "state" else task.obs_layout.dim
    out = []
    for demo in loaded[:n]:
        obs = demo.state if observation == "state" else demo.obs
        if obs.shape[-1] != obs_dim:
            raise DataError(f"{folder}: demonstrations have {obs.shape[-1]}-D {observation} "
                            f"observations, expected {obs_dim}")
        out.append(Episode(np.asarray(obs, np.float32), np.asarray(demo.actions, np.float32),
                           np.asarray(demo.rewards, np.float32),
                           np.asarray(demo.discounts, np.float32), expert=True))
    return out


def successful(task: Any, folder: Path) -> list[demos.Demo]:
    """The folder's episodes that count as demonstrations: the successful ones."""
    return [d for d in demos.load_demos(folder, task.obs_layout.dim, task.action_layout.dim)
            if episodes.succeeded(d.rewards, d.discounts)]


def fill(task: Any, spec: Spec, folder: Path, n: int) -> list[demos.Demo]:
    """Generate episodes into the cache until n of them succeed: n·SPARE + 2 first, then as many
    more as the success so far says, up to MOST·n + 2 in all; the successful ones."""
    wanted, most = math.ceil(n * SPARE) + 2, MOST * n + 2
    while True:
        made = len(list(folder.glob("*.npz")))
        if made < wanted:
            if task.expert(DEMO_SEED) is None:
                raise DataError(f"{spec.source}: train.demos: task {spec.task.name!r} has no "
                                "expert; set train.demos: 0 and train.warmup_steps, or demo_dir")
            demos.generate_demos(task, wanted - made, folder, seed=DEMO_SEED, start=made)
            made = wanted
        loaded = successful(task, folder)
        if len(loaded) >= n or made >= most:
            return loaded
        success_rate = max(len(loaded), 1) / made     # none yet: as if one had succeeded
        missing = n - len(loaded)
        wanted = min(most, made + math.ceil(missing * SPARE / success_rate))
