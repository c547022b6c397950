"""Episode windows: alignment of observations and actions, masks, padding, ring overwrite."""

import numpy as np

from symrl.buffer import Episode, EpisodeBuffer


def episode(length, start=0.0, expert=False):
    t = np.arange(length + 1, dtype=np.float32)
    obs = np.stack([start + t, -t], axis=1)
    actions = (start + t[:-1, None]) * np.ones((1, 3), np.float32)
    rewards = np.zeros(length, np.float32)
    rewards[-1] = 1.0
    discounts = np.ones(length, np.float32)
    discounts[-1] = 0.0
    return Episode(obs, actions, rewards, discounts, expert)


def test_a_window_aligns_observations_actions_and_masks():
    buf = EpisodeBuffer(4, 10, 2, 3)
    buf.add(episode(5))
    batch = buf.sample(np.random.default_rng(0), 8, 8)
    assert batch.obs.shape == (8, 9, 2) and batch.actions.shape == (8, 8, 3)
    np.testing.assert_array_equal(batch.mask[0], [1] * 5 + [0] * 3)
    np.testing.assert_array_equal(batch.obs[0, :6, 0], np.arange(6))     # o_0 … o_5
    np.testing.assert_array_equal(batch.obs[0, 6:], 0)                   # padding
    np.testing.assert_array_equal(batch.actions[0, :5, 0], np.arange(5))
    np.testing.assert_array_equal(batch.discounts[0], [1, 1, 1, 1, 0, 0, 0, 0])
    np.testing.assert_array_equal(batch.rewards[0], [0, 0, 0, 0, 1, 0, 0, 0])


def test_shorter_windows_cover_every_step_equally_often():
    buf = EpisodeBuffer(4, 10, 2, 3)
    buf.add(episode(10))
    batch = buf.sample(np.random.default_rng(1), 20_000, 4)
    starts = batch.obs[:, 0, 0]
    assert set(starts) == set(range(10))
    valid = batch.mask.astype(bool)
    np.testing.assert_array_equal(valid, np.sort(valid, axis=1)[:, ::-1])   # a prefix of real steps
    steps = batch.actions[..., 0]
    np.testing.assert_array_equal(steps[valid], (starts[:, None] + np.arange(4))[valid])
    np.testing.assert_array_equal(batch.obs[:, 1:, 0][valid], steps[valid] + 1)  # o_{t+1}
    coverage = np.bincount(steps[valid].astype(int), minlength=10) / len(steps)
    np.testing.assert_allclose(coverage, 4 / 13, rtol=0.05)   # T / (L + T - 1) for every step
    last = valid & (steps == 9)
    np.testing.assert_array_equal(batch.rewards[last], 1.0)    # the reward step is not rare


def test_a_full_episode_window_keeps_its_last_observation():
    buf = EpisodeBuffer(2, 6, 2, 3)
    buf.add(episode(6))
    batch = buf.sample(np.random.default_rng(0), 1, 6)
    np.testing.assert_array_equal(batch.obs[0, :, 0], np.arange(7))


def test_the_ring_drops_the_oldest_episode_and_clears_its_slot():
    buf = EpisodeBuffer(2, 10, 2, 3)
    buf.add(episode(9, start=100))
    buf.add(episode(3, start=200))
    buf.add(episode(2, start=300))
    assert len(buf) == 2 and buf.count == 3 and buf.steps == 5
    assert set(buf.obs[:, 0, 0]) == {200.0, 300.0}
    np.testing.assert_array_equal(buf.obs[0, 3:], 0)     # the 9-step episode left no trace


def test_state_dict_round_trip():
    buf = EpisodeBuffer(3, 10, 2, 3)
    for k in range(4):
        buf.add(episode(k + 2, start=k, expert=k % 2 == 0))
    other = EpisodeBuffer(3, 10, 2, 3)
    other.load_state_dict(buf.state_dict())
    a = buf.sample(np.random.default_rng(5), 6, 4)
    b = other.sample(np.random.default_rng(5), 6, 4)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    np.testing.assert_array_equal(other.expert, buf.expert)


def test_windows_carry_their_episode_expert_flag():
    buf = EpisodeBuffer(4, 10, 2, 3)
    buf.add(episode(5, start=0.0, expert=True))
    buf.add(episode(5, start=100.0, expert=False))
    batch = buf.sample(np.random.default_rng(0), 32, 4)
    np.testing.assert_array_equal(batch.expert, (batch.obs[:, 0, 0] < 100).astype(np.float32))
