"""Demonstration files: generation with the peg expert, loading, and clear errors for bad files."""

from __future__ import annotations

import numpy as np
import pytest

from symrl.demos import generate_demos, load_demos
from symrl.errors import DataError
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
