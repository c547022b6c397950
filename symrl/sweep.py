"""Grids of runs (specs × agents × seeds) on a local process pool, or on Ray.

Both backends call the same `run_job`, so they write the same run directories; a rerun of a
sweep resumes every unfinished run and skips the finished ones (each run resumes on its own).
"""

from __future__ import annotations

import concurrent.futures as futures
import multiprocessing
import os
import re
from dataclasses import dataclass, replace
from typing import Any, Sequence

from symrl.check import prove_symmetry
from symrl.errors import SpecError
from symrl.machine.compile_cache import CACHE_ENV
from symrl.machine.cores import pin_worker, share_queue
from symrl.spec import Spec, build_task, load_spec


# what Ray workers must see too: plugins, the compile cache, malloc's huge pages
PASSED_ENV = ("SYMRL_PLUGINS", "PYTHONPATH", "MUJOCO_GL", *CACHE_ENV, "GLIBC_TUNABLES")


@dataclass(frozen=True)
class Job:
    spec: str
    agent: str | None
    seed: int
    profile: str | None
    overrides: tuple[str, ...]
    runs_root: str


def parse_seeds(text: str) -> list[int]:
    """'0-5' → 0..5, '1,3,7' → [1, 3, 7]."""
    seeds: list[int] = []
    for part in text.split(","):
        match = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", part)
        if not match:
            raise SpecError(f"--seeds {text}: expected N, N-M or a comma list, e.g. 0-5")
        lo, hi = int(match[1]), int(match[2] or match[1])
        if hi < lo:
            raise SpecError(f"--seeds {text}: empty range {lo}-{hi}")
        seeds += range(lo, hi + 1)
    return seeds


def jobs(specs: Sequence[str], agents: Sequence[str | None], seeds: Sequence[int],
         profile: str | None, overrides: Sequence[str], runs_root: str) -> list[Job]:
    return [Job(s, a, k, profile, tuple(overrides), runs_root)
            for s in specs for a in agents for k in seeds]


def job_spec(job: Job) -> Spec:
    """The spec one grid point runs: its file with the sweep's overrides and its own seed."""
    return load_spec(job.spec, [*job.overrides, f"train.seed={job.seed}"], profile=job.profile,
                     agent=job.agent)


def prove_grid(grid: Sequence[Job]) -> None:
    """Prove every grid point's group a symmetry of its task here, before any worker starts: a
    wrong group is then refused at once, not from a worker after the other runs have trained.
    The seed changes neither the task nor the group, so each point is proven once over seeds."""
    for job in dict.fromkeys(replace(job, seed=0) for job in grid):
        spec = job_spec(job)
        prove_symmetry(spec, build_task(spec))


def run_job(job: Job) -> dict[str, Any]:
    """Run (or resume) one grid point quietly; return its final evaluation."""
    from symrl.runner import Runner
    runner = Runner(job_spec(job), runs_root=job.runs_root, quiet=True)
    history = runner.run()
    last = history[-1] if history else {}
    return {"run_dir": str(runner.run_dir), "success_rate": last.get("success_rate"),
            "env_steps": last.get("env_steps")}


def run_local(grid: Sequence[Job], workers: int) -> list[dict[str, Any]]:
    """Each worker process on a share of the CPUs of its own (symrl/machine/cores.py): XLA would
    spread every run over all of them, and the runs would contend for each core."""
    context = multiprocessing.get_context("spawn")  # JAX and MuJoCo do not survive fork
    with futures.ProcessPoolExecutor(max_workers=workers, mp_context=context,
                                     initializer=pin_worker,
                                     initargs=(share_queue(context, workers),)) as pool:
        return list(pool.map(run_job, grid))


def run_ray(grid: Sequence[Job], address: str | None, workers: int) -> list[dict[str, Any]]:
    try:
        import ray
    except ImportError:
        raise SpecError("--backend ray needs Ray: pip install 'symrl[ray]'") from None
    started_here = not ray.is_initialized()
    if started_here:
        env_vars = {k: os.environ[k] for k in PASSED_ENV if k in os.environ}
        ray.init(address=address, num_cpus=None if address else workers,
                 include_dashboard=False, log_to_driver=False,
                 runtime_env={"env_vars": env_vars} if env_vars else None)
    try:
        remote = ray.remote(num_cpus=1)(run_job)
        return ray.get([remote.remote(job) for job in grid])
    finally:
        if started_here:
            ray.shutdown()
