"""Every registered task keeps the dm_env contract and symrl's Task protocol (symrl/api.py), for
both observations, whether or not a spec ships for it: dm_env's own contract tests
(`dm_env.test_utils`), then what the runner relies on beyond them."""

from __future__ import annotations

import unittest
from typing import Any

import numpy as np
import pytest
from dm_env import test_utils

from symrl import registry
from symrl.runner import env_random

# Every task registered from a package; a test double such as fake_point registers only when
# another test module imports it, so taking it would make the cases depend on collection order.
TASKS = sorted(name for name, plugin in registry.tasks().items()
               if plugin.factory.__module__.startswith("symrl."))
OBSERVATIONS = ("pomdp", "state")


def make_task(name: str) -> Any:
    plugin = registry.get_task(name)
    return plugin.factory(plugin.config())


class DmEnvContract(test_utils.EnvironmentTestMixin, unittest.TestCase):
    """dm_env's contract tests on one env; run by `test_the_dm_env_contract`, not collected."""

    __test__ = False
    task: Any = None
    observation = "pomdp"

    def make_object_under_test(self):
        return self.task.make_env(0, self.observation)

    def make_action_sequence(self):
        """Long enough to pass a time limit, so the episode's end and the next FIRST are checked."""
        for _ in range(self.task.max_episode_steps + 2):
            yield self.make_action()


def test_every_registered_task_is_covered():
    assert {"cartpole", "peg_in_hole", "peg_in_hole_hardware"} <= set(TASKS)


@pytest.mark.parametrize("observation", OBSERVATIONS)
@pytest.mark.parametrize("name", TASKS)
def test_the_dm_env_contract(name, observation):
    contract = type("Contract", (DmEnvContract,), {"task": make_task(name), "observation": observation})
    result = unittest.TestResult()
    unittest.defaultTestLoader.loadTestsFromTestCase(contract).run(result)
    assert result.testsRun == 4
    assert not result.failures and not result.errors, [text for _, text in result.failures + result.errors]


@pytest.mark.parametrize("observation", OBSERVATIONS)
@pytest.mark.parametrize("name", TASKS)
def test_the_task_protocol(name, observation):
    """Specs match the layouts, actions lie in [-1, 1], a seed fixes the episode, the runner can
    save the env's randomness, and an episode ends by `max_episode_steps` with discount 0 or 1."""
    task = make_task(name)
    dim = task.obs_layout.dim if observation == "pomdp" else task.state_dim
    env = task.make_env(0, observation)
    assert env.observation_spec().shape == (dim,)
    spec = env.action_spec()
    assert spec.shape == (task.action_layout.dim,)
    assert np.all(spec.minimum == -1.0) and np.all(spec.maximum == 1.0)
    assert env_random(env) is not None
    assert task.expert(0) is None or callable(task.expert(0))
    push = np.full(task.action_layout.dim, 0.3)

    def episode() -> tuple[np.ndarray, float]:
        env = task.make_env(7, observation)
        ts, seen = env.reset(), []
        while not ts.last():
            ts = env.step(push)
            seen.append(ts.observation)
            assert len(seen) <= task.max_episode_steps
        return np.array(seen), ts.discount

    (first, discount), (again, _) = episode(), episode()
    assert np.array_equal(first, again) and first.shape[1:] == (dim,)
    assert discount in (0.0, 1.0)
