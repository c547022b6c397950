"""The test session compiles through jax's persistent cache, as `symrl run` does (the command
line sets it through the environment, which in-process tests import too late to read): the many
tests that train the same tiny agent on the same task compile its programs once per session,
and both xdist workers share them.  Each xdist worker also runs on CPUs of its own
(symrl/machine/cores.py): unpinned, every worker's XLA thread pool, and those of the `symrl`
processes the tests start, would spread over all of them."""

import os

import jax

from symrl.machine.cores import confine, core_shares

MAX_BYTES = 512 * 2 ** 20   # about 14 MB a session: the oldest entries go as code changes pile up


def pytest_configure(config) -> None:
    worker, workers = os.environ.get("PYTEST_XDIST_WORKER"), os.environ.get("PYTEST_XDIST_WORKER_COUNT")
    if worker and workers and (shares := core_shares(int(workers))):
        confine(shares[int(worker.removeprefix("gw"))])
    if getattr(config, "cache", None) is None:   # -p no:cacheprovider: compile as before
        return
    folder = config.cache.mkdir("jax-compile")   # .pytest_cache/d/jax-compile, git-ignored
    jax.config.update("jax_compilation_cache_dir", str(folder))
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 1.0)
    jax.config.update("jax_compilation_cache_max_size", MAX_BYTES)
