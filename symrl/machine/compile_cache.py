"""jax's persistent compilation cache for the command line: a run's jitted update, acting and
evaluation compile once per machine and configuration, not once per run.

The seeds of a sweep, a resumed run and every later run of the same spec and profile then skip
XLA's compile: 23–26 s for the cpu-profile RSAC-Aug-Aux update alone on the AMD EPYC of
issue 32 (the other core training), 5.5 s with the cache (tracing and lowering remain).  The
key is the compiled program, the jax version and the device, so one cache serves every project
on the machine.  It is set through jax's environment variables, so a sweep's worker processes
inherit it.
"""

from __future__ import annotations

import os
from pathlib import Path

MIN_COMPILE_SECONDS = "1"   # cheaper compiles are not worth a file each
CACHE_ENV = ("JAX_COMPILATION_CACHE_DIR", "JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS")


def default_dir(environ: dict[str, str] | os._Environ = os.environ) -> Path:
    """$SYMRL_CACHE/jax, else $XDG_CACHE_HOME/symrl/jax, else ~/.cache/symrl/jax."""
    if environ.get("SYMRL_CACHE"):
        return Path(environ["SYMRL_CACHE"]) / "jax"
    base = environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "symrl" / "jax"


def enable_compile_cache(environ: dict[str, str] | os._Environ = os.environ) -> Path | None:
    """Point jax at the cache before it is imported, unless the user chose a folder with
    JAX_COMPILATION_CACHE_DIR or turned it off with SYMRL_CACHE=off; returns the folder in use."""
    if environ.get("SYMRL_CACHE") == "off":
        return None
    environ.setdefault("JAX_COMPILATION_CACHE_DIR", str(default_dir(environ)))
    environ.setdefault("JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS", MIN_COMPILE_SECONDS)
    return Path(environ["JAX_COMPILATION_CACHE_DIR"])
