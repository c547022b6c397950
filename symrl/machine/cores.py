"""One process per core: the only setting that keeps XLA's CPU runtime on one core.

The one-thread XLA_FLAGS of the brief (`--xla_cpu_multi_thread_eigen=false
intra_op_parallelism_threads=1`) do not: XLA's CPU runtime runs independent ops (the actor's
and the critic's LSTM scans, say) at once on a thread pool as large as the set of CPUs the
process may run on.  Unpinned on a 2-core Intel Xeon, a paper-profile RSAC update took 175 ms of
wall time and 288 ms of CPU time; confined to one CPU, 267 and 267
(benchmarks/results/update_vs_reference.md).  Pinned before jax starts its backend, the process
started fewer threads (17 against 22) and its CPU time equalled its wall time.
"""

from __future__ import annotations

import multiprocessing.context
import multiprocessing.queues
import os
from itertools import cycle, islice
from typing import Iterable


def confine(cpus: Iterable[int]) -> bool:
    """Keep this process, and every thread it starts from now on, on `cpus`; False where the OS
    has no CPU affinity (macOS) or refuses it (some sandboxes), and the process runs on as it was."""
    try:
        os.sched_setaffinity(0, set(cpus))
    except (AttributeError, OSError):
        return False
    return True


def pin_to_one_core(core: int | None = None) -> int | None:
    """Confine this process to one CPU: `core`, else the first one it may run on.  Returns that
    CPU, None where it could not be confined.  Call it before the first jax computation, which
    sizes XLA's thread pool."""
    if not hasattr(os, "sched_getaffinity"):
        return None
    chosen = min(os.sched_getaffinity(0)) if core is None else core
    return chosen if confine({chosen}) else None


def core_shares(workers: int) -> list[frozenset[int]] | None:
    """The CPUs this process may run on, dealt out to `workers` processes as disjoint shares of
    (nearly) equal size: one worker keeps them all, two on two CPUs get one each; with more
    workers than CPUs each gets one, in turn.  None where the OS has no CPU affinity."""
    if not hasattr(os, "sched_getaffinity"):
        return None
    cores = sorted(os.sched_getaffinity(0))
    if workers >= len(cores):
        return [frozenset({core}) for core in islice(cycle(cores), workers)]
    return [frozenset(cores[k * len(cores) // workers:(k + 1) * len(cores) // workers])
            for k in range(workers)]


def share_queue(context: multiprocessing.context.BaseContext,
                workers: int) -> multiprocessing.queues.Queue | None:
    """A queue of core_shares(workers), one for each pool worker to take as it starts."""
    shares = core_shares(workers)
    if shares is None:
        return None
    queue = context.Queue()
    for share in shares:
        queue.put(share)
    return queue


def pin_worker(queue: multiprocessing.queues.Queue | None) -> None:
    """A pool worker's initializer: take a share of the CPUs from `queue` and stay on it."""
    if queue is not None:
        confine(queue.get())
