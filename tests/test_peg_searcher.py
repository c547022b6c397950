"""The observation-only searcher (tasks/peg_in_hole/searcher.py): it reads nothing but what the
robot reads, it inserts when the hole is where the robot believes it, its force-limited press
stays below the task's force penalty, and `demonstrator: searcher` (or
`force_limited_searcher`) records demonstrations with it (and is refused where it does not
apply).
benchmarks/results/hidden_search.md measures it over 100 episodes per shape."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from symrl.cli import main
from symrl.demos import load_demos
from symrl.errors import SpecError
from symrl.config import build
from symrl.tasks.peg_in_hole import PegInHoleConfig, PegInHoleHardwareConfig, make_task
from symrl.tasks.peg_in_hole.searcher import EnvSearcher, lattice

STEPS = 60


def _episode(env, policy, steps: int = STEPS) -> tuple[list, list, list]:
    """The observations and clock readings the policy was handed, and its actions."""
    ts, seen, clock, actions = env.reset(), [], [], []
    while not ts.last() and len(actions) < steps:
        seen.append(env.task.last_observation.copy())
        clock.append(float(env.physics.data.time))
        actions.append(policy(env))
        ts = env.step(actions[-1])
    return seen, clock, actions


@pytest.mark.parametrize("strategy", ["lattice", "spiral", "edge"])
def test_its_actions_depend_on_the_observations_alone(strategy):
    """The same observations with the true hole moved elsewhere: the same actions. And handed
    an env that has nothing but the clock and the observation, it acts the same again."""
    task = make_task(PegInHoleConfig(part="square", hidden_state=True))
    params = task.searcher_params(strategy=strategy)
    seen, clock, actions = _episode(task.make_env(3), EnvSearcher(params))
    moved, replay, bare = task.make_env(4), EnvSearcher(params), EnvSearcher(params)
    moved.reset()
    moved.physics.named.data.mocap_pos["hole"][:2] = [0.02, -0.01]
    for obs, t, action in zip(seen, clock, actions):
        moved.physics.data.time = t
        moved.task.last_observation = obs
        np.testing.assert_array_equal(replay(moved), action)
        stub = SimpleNamespace(physics=SimpleNamespace(data=SimpleNamespace(time=t)),
                               task=SimpleNamespace(last_observation=obs))
        np.testing.assert_array_equal(bare(stub), action)
    assert all(np.linalg.norm(a) <= 1.0 + 1e-9 for a in actions)


@pytest.mark.parametrize("part", ["square", "triangle", "round"])
def test_it_inserts_when_the_hole_is_where_the_robot_believes(part):
    task = make_task(PegInHoleConfig(part=part, hidden_state=True, hole_error_m=0.0,
                                     demonstrator="searcher"))
    for seed in range(2):
        env, policy = task.make_env(seed), task.expert(seed)
        ts = env.reset()
        while not ts.last():
            ts = env.step(policy(env))
        assert ts.discount == 0.0 and ts.reward > 0.0, f"{part} seed {seed}: not inserted"


def _penalised_steps(demonstrator: str, seeds: range) -> int:
    """Steps at or above the task's force threshold, over whole episodes from `seeds`."""
    task = make_task(PegInHoleConfig(part="square", hidden_state=True, demonstrator=demonstrator))
    count = 0
    for seed in seeds:
        env, policy = task.make_env(seed), task.expert(seed)
        ts = env.reset()
        while not ts.last():
            ts = env.step(policy(env))
            count += abs(env.physics.wrench_hole()[0][2]) >= task.config.force_threshold_n
    return count


def test_the_force_limited_press_keeps_below_the_force_penalty():
    """The position press earns the penalty on most of its search, the force-limited one on
    almost none of it (an overshoot of the arm's lag at most)."""
    limited, pressed = (_penalised_steps(name, range(1000, 1002))
                        for name in ("force_limited_searcher", "searcher"))
    assert limited <= 4 < 40 <= pressed, (limited, pressed)


def test_a_new_episode_restarts_the_search():
    """One searcher over two episodes acts in the second as a fresh one does."""
    task = make_task(PegInHoleConfig(part="square", hidden_state=True))
    reused = EnvSearcher(task.searcher_params())
    _episode(task.make_env(0), reused, 30)
    again, fresh = _episode(task.make_env(1), reused, 30)[2], _episode(task.make_env(1), EnvSearcher(task.searcher_params()), 30)[2]
    np.testing.assert_array_equal(np.array(again), np.array(fresh))


def test_the_lattice_covers_the_disk_from_its_centre():
    points = lattice(0.03, 0.01)
    distances = np.hypot(points[:, 0], points[:, 1])
    assert np.all(points[0] == 0.0) and distances.max() <= 0.03 + 1e-12
    assert np.allclose(distances[1:7], 0.01)   # then the first ring, the centre's neighbours
    pairs = np.linalg.norm(points[:, None] - points[None], axis=-1)[np.triu_indices(len(points), 1)]
    assert pairs.min() == pytest.approx(0.01)   # a hexagonal lattice of that pitch
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    assert np.median(steps) == pytest.approx(0.01)   # each ring walked round


def test_symrl_demos_records_the_searcher(tmp_path, capsys):
    out = tmp_path / "demos"
    assert main(["demos", "square_FxyR4_hidden", "-n", "2", "-o", str(out),
                 "--set", "task.params.demonstrator=searcher",
                 "--set", "task.params.hole_error_m=0.0"]) == 0
    assert "2/2 successful" in capsys.readouterr().out
    demos = load_demos(out, 9, 3)
    assert len(demos) == 2 and all(d.expert and d.rewards[-1] > 0.0 for d in demos)


@pytest.mark.parametrize("params, key", [
    ({"demonstrator": "searcher"}, "demonstrator"),
    ({"demonstrator": "force_limited_searcher"}, "demonstrator"),
    ({"demonstrator": "searcher", "hidden_state": True, "expert_style": "fast"}, "expert_style"),
])
def test_the_searcher_is_refused_where_it_does_not_apply(params, key):
    with pytest.raises(SpecError, match=f"params.{key}:"):
        PegInHoleConfig(part="square", **params)


def test_the_hardware_task_refuses_the_searcher():
    """Its reset puts the hole where the robot believes it, so it has no hidden hole to search."""
    with pytest.raises(SpecError, match="task.params.demonstrator: 'searcher' acts only"):
        build(PegInHoleHardwareConfig, {"demonstrator": "searcher"}, "task.params", "test")
