"""The one episode recorder (symrl/episodes.py): the runner, `symrl demos` and teleoperation
record through it, with one success rule, the same fields (state included) and atomic writes."""

from __future__ import annotations

import numpy as np
import pytest

import fake_plugins
from fake_envs import Bandit
from symrl import atomic_file, demo_cache, demos, episodes, policy, runner
from symrl.errors import DataError
from symrl.spec import load_spec
from symrl.tasks.peg_in_hole import teleop

TASK = fake_plugins.PointTask(fake_plugins.PointConfig())
SPEC = """
task: {{name: fake_point}}
group: FxyR4
agent: {{name: sac_obs}}
train: {{env_steps: 100, demos: 2, demo_dir: {demo_dir}}}
"""


def toward_goal(obs: np.ndarray) -> np.ndarray:
    return -obs[:2] / max(float(np.linalg.norm(obs[:2])), 1e-9)


def saved_fields(path) -> set[str]:
    with np.load(path) as data:
        return set(data.files)


@pytest.mark.parametrize("rewards, discounts, success", [
    ([0.0, 1.0], [1.0, 0.0], True),      # inserted
    ([0.0, 0.4], [1.0, 0.0], True),      # inserted while pressing under a force penalty of 0.6
    ([0.0, -0.1], [1.0, 0.0], False),    # left the workspace while pressing
    ([0.0, 0.0], [1.0, 0.0], False),     # left the workspace, or diverged (reward 0, discount 0)
    ([0.9, 0.9], [1.0, 1.0], False),     # a shaped reward on a truncated step (cart-pole)
    ([], [], False),                     # no steps
])
def test_the_one_success_rule(rewards, discounts, success):
    assert episodes.succeeded(np.array(rewards), np.array(discounts)) is success


def test_the_three_callers_record_through_one_recorder_with_the_same_fields(tmp_path):
    demos.generate_demos(TASK, 1, tmp_path / "demos", seed=3)
    teleop.record_episode(TASK.make_env(3), toward_goal, tmp_path / "teleop" / "episode.npz")
    ran = runner.rollout(TASK.make_env(3), lambda obs, prev: toward_goal(obs).astype(np.float32))
    ran.save(tmp_path / "runner.npz")
    assert runner.rollout is episodes.rollout and policy.rollout is episodes.rollout
    fields = [saved_fields(tmp_path / "demos" / "episode_00000.npz"),
              saved_fields(tmp_path / "teleop" / "episode.npz"), saved_fields(tmp_path / "runner.npz")]
    assert fields == [set(episodes.FIELDS)] * 3
    for folder in ("demos", "teleop"):
        demo, = demos.load_demos(tmp_path / folder, 3, 2)
        assert demo.state.shape == (len(demo.actions) + 1, TASK.state_dim)


def test_every_caller_uses_the_one_success_rule(tmp_path, monkeypatch):
    """With the rule replaced by "always", every caller calls every episode a success: the
    recorder's callers, and the demonstration cache that keeps only successful ones."""
    monkeypatch.setattr(episodes, "succeeded", lambda rewards, discounts: True)
    stuck = TASK.make_env(0)
    assert teleop.record_episode(stuck, lambda obs: np.zeros(2), tmp_path / "t.npz").success
    assert runner.rollout(stuck, lambda obs, prev: np.zeros(2, np.float32)).success
    never = fake_plugins.PointTask(fake_plugins.PointConfig(step_size=1e-6, max_steps=2))
    assert demos.generate_demos(never, 2, tmp_path / "failed", seed=0).successes == 2
    spec_file = tmp_path / "point.yaml"
    spec_file.write_text(SPEC.format(demo_dir=tmp_path / "failed"))
    assert len(demo_cache.demos_for_run(never, load_spec(str(spec_file)), "pomdp", tmp_path)) == 2


def test_an_env_without_a_privileged_state_records_an_empty_one(tmp_path):
    """A robot (or a task whose env has no `state_observation`) still records `state`."""
    recording = episodes.rollout(Bandit(), lambda obs, prev: np.array([0.5], np.float32))
    assert recording.state.shape == (2, 0) and recording.success is False   # reward 0: no success
    recording.save(tmp_path / "episode.npz")
    demo, = demos.load_demos(tmp_path, 1, 1)
    assert demo.state.shape == (2, 0)


def test_a_file_without_state_still_loads(tmp_path):
    np.savez(tmp_path / "old.npz", obs=np.zeros((3, 3)), actions=np.zeros((2, 2)),
             rewards=np.array([0.0, 1.0]), discounts=np.array([1.0, 0.0]), expert=np.array(True))
    demo, = demos.load_demos(tmp_path, 3, 2)
    assert demo.state.shape == (3, 0) and episodes.succeeded(demo.rewards, demo.discounts)


def test_teleoperation_writes_atomically(tmp_path, monkeypatch):
    def dies_midway(file, **arrays):
        file.write(b"PK\x03\x04 half an archive")
        raise KeyboardInterrupt

    monkeypatch.setattr(atomic_file.np, "savez", dies_midway)
    with pytest.raises(KeyboardInterrupt):
        teleop.record_episode(TASK.make_env(0), toward_goal, tmp_path / "episode.npz")
    assert list(tmp_path.iterdir()) == []


def test_a_diverged_step_is_dropped_and_an_empty_episode_is_not_saved(tmp_path):
    env = fake_plugins.PointTask(fake_plugins.PointConfig(diverge_every=1)).make_env(0)
    recording = episodes.rollout(env, lambda obs, prev: np.zeros(2))
    assert recording.diverged and recording.length == 2 and not recording.success
    assert np.all(np.isfinite(recording.obs)) and recording.state.shape == (3, 3)
    empty = episodes.Recording(np.zeros((1, 3)), np.zeros((1, 0)), np.zeros((0, 2)),
                               np.zeros(0), np.zeros(0), diverged=True)
    with pytest.raises(DataError, match="diverged on its first step"):
        empty.save(tmp_path / "episode.npz")
