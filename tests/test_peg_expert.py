"""The scripted expert succeeds on every part (small N here; 50 per part in benchmarks/results)."""

from __future__ import annotations

import numpy as np
import pytest

from symrl.tasks.peg_in_hole import PegInHoleConfig, ShapeConfig, make_task

RECTANGLE = ((0.03, 0.015), (-0.03, 0.015), (-0.03, -0.015), (0.03, -0.015))
CONFIGS = {p: PegInHoleConfig(part=p) for p in ("triangle", "square", "pentagon", "hexagon", "round")}
CONFIGS["rectangle"] = PegInHoleConfig(part="custom", shape=ShapeConfig(kind="outline", vertices=RECTANGLE))
EPISODES = 3


def _episode(task, seed):
    env, policy = task.make_env(seed), task.expert(seed)
    ts, actions = env.reset(), []
    while not ts.last():
        actions.append(policy(env))
        ts = env.step(actions[-1])
    return ts.discount == 0.0 and ts.reward > 0.5, np.array(actions)


@pytest.mark.parametrize("name", list(CONFIGS))
def test_expert_inserts(name):
    task = make_task(CONFIGS[name])
    results = [_episode(task, seed) for seed in range(EPISODES)]
    assert all(ok for ok, _ in results), f"{name}: expert failed in {[ok for ok, _ in results]}"
    a, b = results[0][1], results[1][1]
    assert len(a) != len(b) or not np.allclose(a, b), "episodes should differ"
    assert all(np.all(np.abs(acts) <= 1.0) for _, acts in results)


def test_fast_expert_is_faster():
    task = make_task(PegInHoleConfig(part="square", expert_style="fast"))
    ok, actions = _episode(task, 0)
    assert ok and len(actions) < 60
