"""The test session compiles through jax's persistent cache, as `symrl run` does (the command
line sets it through the environment, which in-process tests import too late to read): the many
tests that train the same tiny agent on the same task compile its programs once per session,
and both xdist workers share them."""

import jax

MAX_BYTES = 512 * 2 ** 20   # about 14 MB a session: the oldest entries go as code changes pile up


def pytest_configure(config) -> None:
    if getattr(config, "cache", None) is None:   # -p no:cacheprovider: compile as before
        return
    folder = config.cache.mkdir("jax-compile")   # .pytest_cache/d/jax-compile, git-ignored
    jax.config.update("jax_compilation_cache_dir", str(folder))
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 1.0)
    jax.config.update("jax_compilation_cache_max_size", MAX_BYTES)
