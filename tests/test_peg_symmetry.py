"""Proven symmetry of the peg-in-hole task: exact outline proofs and one-step simulation equivariance.

The simulation test takes states along contact-rich expert trajectories (free motion, first
touch, sliding on the plate, partial insertion), maps the full physical state and the action by
every group element g, steps once, and compares with ρ_obs(g) applied to the original next
observation.  Treating torque as a polar vector must fail under a reflection.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from symrl.errors import SymmetryError
from symrl.groups import load_group
from symrl.reps import representation
from symrl.tasks.peg_in_hole import PegInHoleConfig, ShapeConfig, make_task
from symrl.tasks.peg_in_hole import env as peg_env
from symrl.tasks.peg_in_hole.symmetry import transform_physics_state
from symrl.testing import assert_task_symmetry

CROSS = ((0.008, 0.024), (-0.008, 0.024), (-0.008, 0.008), (-0.024, 0.008), (-0.024, -0.008),
         (-0.008, -0.008), (-0.008, -0.024), (0.008, -0.024), (0.008, -0.008), (0.024, -0.008),
         (0.024, 0.008), (0.008, 0.008))
RECTANGLE = ((0.03, 0.015), (-0.03, 0.015), (-0.03, -0.015), (0.03, -0.015))
L_SHAPE = ((-0.01, -0.01), (0.03, -0.01), (0.03, 0.005), (0.005, 0.005), (0.005, 0.03), (-0.01, 0.03))
LARGEST = {"triangle": "FxR3", "square": "FxyR4", "pentagon": "FxR5", "hexagon": "FxyR6",
           "round": "FxyR4"}   # the round's is D24; FxyR4 is the part of it floats keep exact
PARTS = {name: (PegInHoleConfig(part=name), LARGEST[name]) for name in LARGEST}
PARTS["cross"] = (PegInHoleConfig(part="custom", shape=ShapeConfig(kind="outline", vertices=CROSS)),
                  "FxyR4")
PARTS["rectangle"] = (PegInHoleConfig(part="custom",
                                      shape=ShapeConfig(kind="outline", vertices=RECTANGLE)), "Fxy")
TOL = 1e-3
STATE_EVERY = 4          # states sampled along the trajectory (every 4th control step)


@pytest.fixture(scope="module")
def tasks():
    return {name: make_task(cfg) for name, (cfg, _) in PARTS.items()}


@pytest.mark.parametrize("name", list(PARTS))
def test_declared_group_is_proven(tasks, name):
    tasks[name].check_symmetry(load_group(PARTS[name][1]))


@pytest.mark.parametrize("name, group, element", [
    ("hexagon", "R4", "rotation by 90.0°"),
    ("triangle", "Fxy", "reflection across the line at 90.0°"),
    ("pentagon", "Fxy", "reflection across the line at 90.0°"),
    ("square", "R3", "rotation by 120.0°"),
])
def test_wrong_group_names_the_element(tasks, name, group, element):
    with pytest.raises(SymmetryError, match=f"group {group} is not a symmetry of the {name}.*{element}"):
        tasks[name].check_symmetry(load_group(group))


@pytest.mark.parametrize("group", ["Fx", "Fy", "R2", "R4", "FxyR4"])
def test_l_shape_has_only_the_trivial_symmetry(group):
    task = make_task(PegInHoleConfig(part="custom", shape=ShapeConfig(kind="outline", vertices=L_SHAPE)))
    task.check_symmetry(load_group("trivial"))
    with pytest.raises(SymmetryError, match="maps vertex"):
        task.check_symmetry(load_group(group))


def test_non_planar_group_is_rejected(tasks):
    with pytest.raises(SymmetryError, match="planar"):
        tasks["square"].check_symmetry(load_group("D4z"))


def _trajectory(task, seed: int, min_force_n: float = 2.0):
    """(state, action, next observation, contacts) at every control step of the first successful
    expert episode from `seed` on that presses the peg on the plate harder than `min_force_n`
    (the expert often inserts without touching)."""
    for trial in range(seed, seed + 30):
        env, out = _expert_episode(task, trial)
        forces = [np.linalg.norm(o[3:6]) * peg_env.FORCE_SCALE_N for _, _, o, _ in out]
        if max(forces) > min_force_n:
            return env, out
    raise AssertionError("no contact-rich expert episode in 30 seeds")


def _expert_episode(task, seed: int):
    env = task.make_env(seed)
    policy = task.expert(seed)
    m, d = env.physics.model._model, env.physics.data._data
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    ts = env.reset()
    out = []
    while not ts.last():
        action = policy(env)
        state = np.empty(mujoco.mj_stateSize(m, spec))
        mujoco.mj_getState(m, d, state, spec)
        ts = env.step(action)
        out.append((state, action, ts.observation.copy(), env.physics.data.ncon))
    assert ts.reward > 0.5, "the expert episode used for the test should succeed"
    return env, out


def _step_from(env, state: np.ndarray, g: np.ndarray, action: np.ndarray) -> np.ndarray:
    """One control step from g·state with the given action; returns the next observation."""
    physics = env.physics
    mujoco.mj_setState(physics.model._model, physics.data._data, state,
                       mujoco.mjtState.mjSTATE_INTEGRATION)
    transform_physics_state(physics, g)
    env.task.before_step(action, physics)
    physics.step(env._n_sub_steps)
    env.task.after_step(physics)
    return peg_env.pomdp_observation(physics)


@pytest.mark.parametrize("name", list(PARTS))
def test_one_step_equivariance_along_contact_rich_trajectory(tasks, name):
    task = tasks[name]
    group = load_group(PARTS[name][1])
    rho_obs = representation(task.obs_layout, group)
    rho_act = representation(task.action_layout, group)
    env, traj = _trajectory(task, seed=3)
    contacts = np.array([n for *_, n in traj])
    forces = np.array([np.linalg.norm(o[3:6]) * peg_env.FORCE_SCALE_N for _, _, o, _ in traj])
    assert (contacts == 0).any() and (contacts > 0).any() and forces.max() > 1.0, \
        "the trajectory must include free motion and contact"
    worst = np.zeros(group.order)
    for state, action, next_obs, _ in traj[::STATE_EVERY] + traj[-3:]:
        for i in range(group.order):
            got = _step_from(env, state, group.matrices[i], rho_act[i] @ action)
            worst[i] = max(worst[i], np.max(np.abs(got - rho_obs[i] @ next_obs)))
    bad = {group.label(i): f"{e:.1e}" for i, e in enumerate(worst) if e > TOL}
    assert not bad, f"{name}: one-step equivariance error above {TOL}: {bad}"


def test_torque_as_polar_vector_fails_under_reflection(tasks):
    task = tasks["hexagon"]
    group = load_group("Fx")
    wrong = make_task(PegInHoleConfig(part="hexagon", torque_kind="vector")).obs_layout
    assert [f.kind for f in wrong.fields] == ["vector", "vector", "vector"]
    rho_right = representation(task.obs_layout, group)[1]
    rho_wrong = representation(wrong, group)[1]
    env, traj = _trajectory(task, seed=3, min_force_n=5.0)   # torques well above the tolerance
    err_right = err_wrong = 0.0
    for state, action, next_obs, _ in traj[::STATE_EVERY]:
        got = _step_from(env, state, group.matrices[1], representation(task.action_layout, group)[1] @ action)
        err_right = max(err_right, np.max(np.abs(got - rho_right @ next_obs)))
        err_wrong = max(err_wrong, np.max(np.abs(got - rho_wrong @ next_obs)))
    assert err_right < TOL
    assert err_wrong > 10 * TOL, f"polar-vector torque should fail under y→-y, error {err_wrong:.2e}"


@pytest.mark.parametrize("name", ["square", "hexagon", "cross", "triangle"])
def test_one_step_equivariance_under_heavy_pressing(tasks, name):
    """Press the peg onto the plate (up to ~190 N) and drag it sideways: far beyond the 25 N
    penalty threshold, the one-step map is still equivariant for every element."""
    task = tasks[name]
    group = load_group(PARTS[name][1])
    rho_obs = representation(task.obs_layout, group)
    rho_act = representation(task.action_layout, group)
    env = task.make_env(2)
    env.reset()
    m, d = env.physics.model._model, env.physics.data._data
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    plan = [np.array([0.1, 0.3, -0.6])] * 25 + [np.array([0.4, -0.2, -0.3])] * 10
    worst, peak = 0.0, 0.0
    for t, action in enumerate(plan):
        state = np.empty(mujoco.mj_stateSize(m, spec))
        mujoco.mj_getState(m, d, state, spec)
        ts = env.step(action)
        next_obs = ts.observation.copy()
        peak = max(peak, np.linalg.norm(next_obs[3:6]) * peg_env.FORCE_SCALE_N)
        if t >= 15 and t % 3 == 0:
            for i in range(group.order):
                got = _step_from(env, state, group.matrices[i], rho_act[i] @ action)
                worst = max(worst, np.max(np.abs(got - rho_obs[i] @ next_obs)))
            mujoco.mj_setState(m, d, state, spec)
            env.step(action)   # back on the original trajectory
        if ts.last():
            break
    assert peak > 50.0, f"the test should reach heavy contact, peak |f| = {peak:.1f} N"
    assert worst < TOL, f"{name}: one-step error {worst:.2e} under heavy pressing"


@pytest.mark.parametrize("name,expected,order", [
    ("triangle", "FxR3", 6), ("square", "FxyR4", 8), ("pentagon", "FxR5", 10),
    ("hexagon", "FxyR6", 12), ("round", "D24", 48), ("cross", "FxyR4", 8),
    ("rectangle", "Fxy", 4)])
def test_the_largest_symmetry_group_of_each_part_is_found(tasks, name, expected, order):
    group = tasks[name].symmetry_group()
    assert (group.name, group.order) == (expected, order)
    tasks[name].check_symmetry(group)


def test_an_l_shape_has_only_its_diagonal_mirror():
    task = make_task(PegInHoleConfig(part="custom", shape=ShapeConfig(kind="outline", vertices=L_SHAPE)))
    group = task.symmetry_group()
    assert (group.name, group.order) == ("D1 (mirror at 45°)", 2)
    np.testing.assert_array_equal(group.matrices[group.generators[0]], [[0, 1], [1, 0]])


@pytest.mark.slow
def test_the_star_spec_is_exactly_symmetric_under_fxr5_only(capsys):
    from symrl.cli import main
    assert main(["check", "star_FxR5"]) == 0
    out = capsys.readouterr().out
    assert "group FxR5: order 10, proven" in out and "largest symmetry group: FxR5, order 10" in out
    assert main(["check", "star_FxR5", "--set", "group=FyR5"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "star_FxR5.yaml" in err and "not a symmetry" in err
    assert main(["symmetries", "star_FxR5"]) == 0
    assert capsys.readouterr().out.startswith("largest symmetry group: FxR5, order 10")


def test_a_symmetric_shape_is_its_piece_expanded_by_the_group():
    star = ShapeConfig(kind="symmetric", group="R4", vertices=((0.02, 0.0), ("0.01", "0.01")))
    outline = make_task(PegInHoleConfig(part="custom", shape=star)).geometry.peg
    np.testing.assert_allclose(outline.points, [[-0.01, -0.01], [0, -0.02], [0.01, -0.01], [0.02, 0],
                                                [0.01, 0.01], [0, 0.02], [-0.01, 0.01], [-0.02, 0]])


@pytest.mark.parametrize("shape,message", [
    ({"kind": "symmetric", "vertices": [[0.02, 0]]}, "needs a group"),
    ({"kind": "symmetric", "group": "Nope", "vertices": [[0.02, 0]]}, "task.params.shape.group"),
    ({"kind": "symmetric", "group": "R4", "vertices": [["0.02*x", 0]]}, "vertices[0][0]"),
    ({"kind": "outline", "group": "R4", "vertices": [[0.02, 0], [0, 0.02], [-0.02, 0]]}, "shape.group"),
])
def test_a_bad_symmetric_shape_is_one_line(tmp_path, capsys, shape, message):
    import yaml
    from symrl.cli import main
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({"task": {"name": "peg_in_hole", "params": {"part": "custom", "shape": shape}},
                                    "group": "trivial", "agent": {"name": "rsac"}}))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and str(path) in err and message in err


@pytest.mark.parametrize("part", ["square", "cross"])
def test_signed_permutation_symmetries_commute_with_the_simulator_to_rounding(part):
    """Pressing into the plate beside the hole, then sliding over it and into the hole (up to
    about 1,800 N): one step from g·s equals g·(one step from s) to 1e-9 for every quarter turn
    and mirror.  The round peg does not, nor does any shape jammed above 200 N on other
    trajectories (benchmarks/results/symmetry_one_step.md)."""
    config = PARTS[part][0]
    task = make_task(config)
    press = iter([np.array([0.6, 0.3, -1.0])] * 25 + [np.array([-0.5, -0.2, -1.0])] * 25
                 + [np.array([0.0, 0.0, -1.0])] * 50)
    worst = assert_task_symmetry(task, "FxyR4", steps=100, every=3, policy=lambda env: next(press),
                                 atol=1e-9)
    assert worst <= 1e-9
