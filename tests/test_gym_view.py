"""`GymView`: gymnasium's own checker passes, and dm_env's discount maps to terminated/truncated."""

import runpy
from pathlib import Path

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import fake_plugins
from symrl.gym_view import GymView
from symrl.tasks.cartpole import CartpoleConfig, CartpoleTask

TASKS = {"fake_point": lambda: fake_plugins.PointTask(fake_plugins.PointConfig()),
         "cartpole": lambda: CartpoleTask(CartpoleConfig(max_episode_steps=50))}


@pytest.mark.parametrize("name", list(TASKS))
@pytest.mark.parametrize("observation", ["pomdp", "state"])
def test_gymnasium_env_checker_passes(name, observation):
    view = GymView(TASKS[name](), seed=0, observation=observation)
    check_env(view, skip_render_check=True)
    obs, info = view.reset(seed=1)
    assert view.observation_space.contains(obs) and info == {}


def test_reaching_the_goal_terminates_and_the_time_limit_truncates():
    view = GymView(TASKS["fake_point"](), seed=0)
    obs, _ = view.reset(seed=5)
    for _ in range(30):
        obs, reward, terminated, truncated, _ = view.step(-obs[:2] / np.linalg.norm(obs[:2]))
        if terminated or truncated:
            break
    assert (terminated, truncated, reward) == (True, False, 1.0)
    view.reset()
    flags = [view.step(np.zeros(2))[2:4] for _ in range(30)]
    assert flags[-1] == (False, True) and all(f == (False, False) for f in flags[:-1])


def test_cartpole_view_is_seeded_and_truncates_at_the_limit():
    view = GymView(TASKS["cartpole"](), seed=0)
    first = [view.reset(seed=3)[0]] + [view.step(np.array([0.3], np.float32))[0] for _ in range(49)]
    again = [view.reset(seed=3)[0]] + [view.step(np.array([0.3], np.float32))[0] for _ in range(49)]
    assert np.array_equal(np.array(first), np.array(again))
    *_, terminated, truncated, _ = view.step(np.array([0.3], np.float32))
    assert (terminated, truncated) == (False, True)


def test_the_gymnasium_example_runs():
    example = runpy.run_path(str(Path(__file__).parents[1] / "examples" / "gym_view_cartpole.py"))
    returns = example["main"](["--episodes", "1"])
    assert len(returns) == 1 and 0.0 < returns[0] <= 250.0   # reward ≤ 1 per step, 250 steps
