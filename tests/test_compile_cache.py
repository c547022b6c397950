"""The command line's persistent compile cache: where it goes, and that the user's choice wins."""

from pathlib import Path

from symrl.machine.compile_cache import default_dir, enable_compile_cache


def test_default_folder_follows_the_cache_conventions(tmp_path):
    assert default_dir({"SYMRL_CACHE": str(tmp_path)}) == tmp_path / "jax"
    assert default_dir({"XDG_CACHE_HOME": str(tmp_path)}) == tmp_path / "symrl" / "jax"
    assert default_dir({}) == Path.home() / ".cache" / "symrl" / "jax"


def test_sets_jax_environment_unless_chosen_or_off(tmp_path):
    env = {"XDG_CACHE_HOME": str(tmp_path)}
    assert enable_compile_cache(env) == tmp_path / "symrl" / "jax"
    assert env["JAX_COMPILATION_CACHE_DIR"] == str(tmp_path / "symrl" / "jax")
    assert env["JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS"] == "1"
    chosen = {"JAX_COMPILATION_CACHE_DIR": "/elsewhere"}
    assert enable_compile_cache(chosen) == Path("/elsewhere")
    off = {"SYMRL_CACHE": "off"}
    assert enable_compile_cache(off) is None and "JAX_COMPILATION_CACHE_DIR" not in off
