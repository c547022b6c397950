"""The run's demonstration cache gets enough successful episodes from a demonstrator that often
fails (as the hidden hole's observation-only searcher does, benchmarks/results/hidden_search.md),
and stops at its bound."""

from __future__ import annotations

import numpy as np
import pytest

import fake_plugins
from symrl.demo_cache import MOST, cache_dir, demos_for_run
from symrl.errors import DataError
from symrl.spec import load_spec

SPEC = """
task: {name: fake_point}
group: FxyR4
agent: {name: sac_obs}
train: {env_steps: 100, demos: 10}
"""


class Flaky(fake_plugins.PointTask):
    """The point task's expert, standing still on the seeds `fails(seed)` names."""

    def __init__(self, fails) -> None:
        super().__init__(fake_plugins.PointConfig())
        self.fails = fails

    def expert(self, seed: int):
        walk = super().expert(seed)
        return (lambda env: np.zeros(2, np.float32)) if self.fails(seed) else walk


@pytest.fixture
def spec(tmp_path):
    path = tmp_path / "point.yaml"
    path.write_text(SPEC)
    return load_spec(str(path))


def test_a_demonstrator_that_fails_half_the_time_gets_more_episodes(spec, tmp_path):
    task = Flaky(lambda seed: seed % 2 == 1)
    loaded = demos_for_run(task, spec, "pomdp", tmp_path)
    files = sorted(cache_dir(spec, tmp_path).glob("*.npz"))
    assert len(loaded) == 10 and 20 <= len(files) <= MOST * 10 + 2
    assert [f.name for f in files] == [f"episode_{i:05d}.npz" for i in range(len(files))]
    again = demos_for_run(task, spec, "pomdp", tmp_path)   # the cache is complete: reused
    assert sorted(cache_dir(spec, tmp_path).glob("*.npz")) == files
    np.testing.assert_array_equal(again[-1].actions, loaded[-1].actions)


def test_one_that_never_succeeds_stops_at_the_bound(spec, tmp_path):
    with pytest.raises(DataError, match="0 successful demonstrations, the spec asks for 10"):
        demos_for_run(Flaky(lambda seed: True), spec, "pomdp", tmp_path)
    assert len(list(cache_dir(spec, tmp_path).glob("*.npz"))) == MOST * 10 + 2
