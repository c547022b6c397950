"""Cart-pole as a symmetric POMDP: the exact group check, the mirrored simulation, the env contract,
and the CI run of its spec end to end."""

import numpy as np
import pytest
from scipy import stats

from symrl.cli import main
from symrl.errors import SymmetryError
from symrl.groups import load_group
from symrl.reps import representation
from symrl.runner import build_spaces
from symrl.spec import build_task, load_spec
from symrl.tasks.cartpole import CartpoleConfig, CartpoleTask

SPECS = ["specs/cartpole_balance_Z2.yaml", "specs/cartpole_swingup_Z2.yaml"]
MIRROR = np.array([[-1.0]])


@pytest.mark.parametrize("spec", SPECS)
def test_symrl_check_proves_the_mirror(spec, capsys):
    assert main(["check", spec]) == 0
    assert "group Z2: order 2, proven a symmetry" in capsys.readouterr().out


@pytest.mark.parametrize("group, element", [("R4", "rotation by 90.0°"),
                                            ("Fx", "reflection across the line at 0.0°")])
def test_a_group_not_on_the_line_is_rejected_naming_the_element(group, element):
    with pytest.raises(SymmetryError, match=f"group {group} is not a symmetry of the cart-pole: "
                                            f"{element}.*2-D") as info:
        CartpoleTask(CartpoleConfig()).check_symmetry(load_group(group))
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("swing_up", [False, True])
def test_mirrored_initial_state_and_actions_give_mirrored_observations(swing_up):
    """Mirror the random initial state once, then drive both copies with a and −a for a whole
    trajectory (cart hitting its range limit included): ρ_obs(g)·o_t must match at every step."""
    task = CartpoleTask(CartpoleConfig(swing_up=swing_up, max_episode_steps=300))
    rho = representation(task.obs_layout, load_group("Z2"))[1]
    env, mirror = task.make_env(7), task.make_env(7)
    ts, ts_m = env.reset(), mirror.reset()
    task.transform_physics_state(mirror.physics, MIRROR)
    rng, worst, cart = np.random.default_rng(0), 0.0, []
    while not ts.last():
        action = np.clip(0.8 + 0.5 * rng.normal(size=1), -1, 1)   # drifts right into the limit
        ts, ts_m = env.step(action), mirror.step(-action)
        worst = max(worst, float(np.max(np.abs(mirror.task.get_observation(mirror.physics)
                                               - rho @ ts.observation))))
        cart.append(ts.observation[0])
    assert worst <= 1e-6 and ts_m.last()
    assert max(np.abs(cart)) > 1.7, "the trajectory should reach the slider's range limit (±1.8 m)"


@pytest.mark.parametrize("swing_up", [False, True])
def test_the_reset_distribution_is_mirror_symmetric(swing_up):
    env = CartpoleTask(CartpoleConfig(swing_up=swing_up)).make_env(0, "state")
    states = np.array([env.reset().observation for _ in range(400)])
    odd = states[:, [0, 2, 3, 4]]   # cart x, sin θ, both velocities change sign under the mirror
    for column in odd.T:
        assert stats.ks_2samp(column, -column).pvalue > 1e-3


def test_env_contract_seeded_truncated_positions_only():
    task = CartpoleTask(CartpoleConfig(max_episode_steps=25, action_repeat=2))
    assert task.expert(0) is None and task.state_dim == 5 and task.obs_layout.dim == 3
    runs = []
    for _ in range(2):
        env = task.make_env(3)
        assert isinstance(env.task.random, np.random.RandomState)
        ts, obs = env.reset(), []
        while not ts.last():
            ts = env.step(np.array([0.5]))
            obs.append(ts.observation)
        runs.append(np.array(obs))
    assert np.array_equal(runs[0], runs[1]) and runs[0].shape == (25, 3)
    assert ts.discount == 1.0, "the time limit truncates"
    assert np.allclose(runs[0][:, 1] ** 2 + runs[0][:, 2] ** 2, 1.0)
    assert task.make_env(3, "state").reset().observation.shape == (5,)
    assert env.action_spec().minimum == -1 and env.action_spec().maximum == 1


@pytest.mark.parametrize("name", ["cartpole_swingup_Z2", "square_FxyR4"])
def test_the_state_agent_gets_the_trivial_group_on_the_tasks_own_space(name):
    """SAC-State sees the full state, on which no group action is declared: the identity alone,
    on the line for cart-pole (its 1-component force), on the plane for the peg."""
    spec = load_spec(name, agent="sac_state")
    task = build_task(spec)
    spaces = build_spaces(task, spec)
    assert spaces.group.order == 1 and spaces.group.dim == spec.group.dim
    assert np.array_equal(spaces.rho_act, np.eye(task.action_layout.dim)[None])
    assert spaces.obs_dim == task.state_dim


@pytest.mark.slow
def test_quick_profile_runs_end_to_end(tmp_path, capsys):
    """What CI runs: the spec with the quick profile (shrunk: the profile's train.demos would
    ask cart-pole, which has no expert, for demonstrations, so it is set back to 0)."""
    assert main(["run", SPECS[0], "--profile", "quick", "--quiet", "--runs-root", str(tmp_path),
                 "--set", "train.demos=0", "--set", "train.warmup_steps=40",
                 "--set", "train.env_steps=80", "--set", "train.eval_every=40",
                 "--set", "task.params.max_episode_steps=40"]) == 0
    out = capsys.readouterr().out
    run = tmp_path / "cartpole_balance_Z2" / "rsac_aug_aux" / "seed0"
    assert "80 env steps" in out and (run / "learning_curve.png").exists()
    assert (run / "metrics.csv").read_text().count("\n") == 3   # header + evals at 40 and 80
