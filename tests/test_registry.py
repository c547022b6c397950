"""The registry: shipped plugins resolve, plugins never pull in the runner, broken ones are named."""

import subprocess
import sys

import pytest

from symrl import registry
from symrl.errors import SpecError


def test_shipped_plugins_are_registered():
    assert {"peg_in_hole", "cartpole"} <= set(registry.tasks())
    assert {"sac_state", "sac_obs", "rsac", "rsac_aug", "rsac_aux", "rsac_aug_aux",
            "rsac_equi"} <= set(registry.agents())
    assert registry.get_agent("sac_state").observation == "state"
    assert registry.get_agent("rsac_aug_aux").observation == "pomdp"


def test_loading_every_plugin_never_imports_the_runner():
    code = ("import sys, symrl.registry as r; r.tasks(); r.agents(); "
            "bad = [m for m in sys.modules if m in ('symrl.runner', 'symrl.cli', 'symrl.sweep')]; "
            "assert not bad, bad; assert not r._BROKEN, r._BROKEN")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_a_broken_plugin_is_quoted_when_its_name_is_asked_for(tmp_path, monkeypatch):
    (tmp_path / "broken_plugin.py").write_text("import does_not_exist\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("SYMRL_PLUGINS", "broken_plugin")
    monkeypatch.setattr(registry, "_LOADED", False)
    monkeypatch.setattr(registry, "_BROKEN", {})
    with pytest.raises(SpecError, match="plugin broken_plugin failed to import .*does_not_exist"):
        registry.get_task("my_task")
    assert "peg_in_hole" in registry.tasks()       # the others still load
