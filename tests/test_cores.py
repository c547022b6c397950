"""Runs are confined to CPUs of their own: XLA's flags alone leave its thread pool on all of them."""

import concurrent.futures as futures
import multiprocessing
import os
import subprocess
import sys

import pytest

from symrl.machine import cores

pytestmark = pytest.mark.skipif(not hasattr(os, "sched_setaffinity"), reason="no CPU affinity")


@pytest.mark.parametrize("workers, shares", [
    (1, [set(range(8))]),
    (2, [{0, 1, 2, 3}, {4, 5, 6, 7}]),
    (3, [{0, 1}, {2, 3, 4}, {5, 6, 7}]),
    (10, [{k % 8} for k in range(10)]),
])
def test_the_cpus_are_dealt_out_in_disjoint_shares(monkeypatch, workers, shares):
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: set(range(8)))
    assert [set(share) for share in cores.core_shares(workers)] == shares


def test_a_pinned_process_and_the_threads_it_starts_stay_on_one_cpu():
    script = ("import os, threading; from symrl.machine.cores import pin_to_one_core\n"
              "core = pin_to_one_core(); seen = []\n"
              "t = threading.Thread(target=lambda: seen.append(os.sched_getaffinity(0))); t.start(); t.join()\n"
              "print(core, sorted(seen[0]), sorted(os.sched_getaffinity(0)))")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    first = min(os.sched_getaffinity(0))
    assert out.stdout.split() == [str(first), f"[{first}]", f"[{first}]"]


def test_each_pool_worker_takes_a_share_of_its_own():
    context = multiprocessing.get_context("spawn")
    queue = cores.share_queue(context, 2)
    shares = cores.core_shares(2)
    with futures.ProcessPoolExecutor(2, mp_context=context, initializer=cores.pin_worker,
                                     initargs=(queue,)) as pool:
        seen = {frozenset(s) for s in pool.map(os.sched_getaffinity, [0] * 8)}
    assert seen <= set(shares) and seen


def test_where_the_os_refuses_an_affinity_the_process_runs_on_as_it_was(monkeypatch):
    def refuse(pid, cpus):
        raise PermissionError("not allowed here")
    before = os.sched_getaffinity(0)
    monkeypatch.setattr(os, "sched_setaffinity", refuse)
    assert cores.confine({0}) is False and cores.pin_to_one_core() is None
    cores.pin_worker(None)
    assert os.sched_getaffinity(0) == before
