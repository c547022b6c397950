"""Demonstration files: generation with the peg expert, loading, the run's cache, and clear
errors for bad files."""

from __future__ import annotations

import numpy as np
import pytest

from symrl import atomic_file
from symrl.demo_cache import cache_dir, demos_for_run
from symrl.demos import generate_demos, load_demos
from symrl.errors import DataError
from symrl.spec import build_task, load_spec
from symrl.tasks.peg_in_hole import PegInHoleConfig, make_task


@pytest.fixture(scope="module")
def demo_dir(tmp_path_factory):
    task = make_task(PegInHoleConfig(part="square", expert_style="fast"))
    out = tmp_path_factory.mktemp("demos")
    summary = generate_demos(task, 2, out, seed=5)
    return task, out, summary


def test_generate_and_load(demo_dir):
    task, out, summary = demo_dir
    assert summary.episodes == 2 and summary.successes == 2
    assert "2/2 successful" in str(summary)
    demos = load_demos(out, task.obs_layout.dim, task.action_layout.dim)
    assert len(demos) == 2
    for d, length in zip(demos, summary.lengths):
        assert d.obs.shape == (length + 1, 9) and d.state.shape == (length + 1, task.state_dim)
        assert d.actions.shape == (length, 3) and d.rewards.shape == d.discounts.shape == (length,)
        assert d.expert and d.discounts[-1] == 0.0 and d.rewards[-1] > 0.5
        assert np.all(d.discounts[:-1] == 1.0)


def test_truncated_file_is_a_data_error(demo_dir, tmp_path):
    task, out, _ = demo_dir
    raw = (out / "episode_00000.npz").read_bytes()
    (tmp_path / "episode_00000.npz").write_bytes(raw[: len(raw) // 2])
    with pytest.raises(DataError, match="episode_00000.npz: not a readable"):
        load_demos(tmp_path, 9, 3)


def test_a_write_killed_midway_leaves_no_episode_file(demo_dir, tmp_path, monkeypatch):
    def dies_midway(file, **arrays):
        file.write(b"PK\x03\x04 half an archive")
        raise KeyboardInterrupt

    monkeypatch.setattr(atomic_file.np, "savez", dies_midway)
    with pytest.raises(KeyboardInterrupt):
        generate_demos(demo_dir[0], 1, tmp_path, seed=5)
    assert list(tmp_path.iterdir()) == []


def test_the_cache_completes_a_generation_killed_part_way(tmp_path):
    spec = load_spec("square_FxyR4", overrides=["train.demos=2"])
    task = build_task(spec)
    first = demos_for_run(task, spec, "pomdp", tmp_path)
    files = sorted(cache_dir(spec, tmp_path).glob("*.npz"))
    assert len(first) == 2 and len(files) == 5          # 2 asked, 15 % and 2 spare
    for lost in files[3:]:                                # killed after 3 of 5 episodes
        lost.unlink()
    again = demos_for_run(task, spec, "pomdp", tmp_path)
    assert sorted(cache_dir(spec, tmp_path).glob("*.npz")) == files
    for a, b in zip(first, again):
        np.testing.assert_array_equal(a.obs, b.obs)
        np.testing.assert_array_equal(a.actions, b.actions)


def test_wrong_shapes_and_keys_are_named(tmp_path):
    np.savez(tmp_path / "a.npz", obs=np.zeros((4, 9)), actions=np.zeros((3, 2)),
             rewards=np.zeros(3), discounts=np.ones(3))
    with pytest.raises(DataError, match=r"a.npz: actions has shape \(3, 2\), expected \(L, 3\)"):
        load_demos(tmp_path, 9, 3)
    (tmp_path / "a.npz").unlink()
    np.savez(tmp_path / "b.npz", obs=np.zeros((4, 9)), actions=np.zeros((3, 3)))
    with pytest.raises(DataError, match="b.npz: missing key"):
        load_demos(tmp_path, 9, 3)


def test_missing_directory(tmp_path):
    with pytest.raises(DataError, match="not found"):
        load_demos(tmp_path / "nope", 9, 3)
    with pytest.raises(DataError, match="no demonstration files"):
        load_demos(tmp_path, 9, 3)
