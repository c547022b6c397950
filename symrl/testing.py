"""Assertions for users' own pytest files: is my group a group, is my network equivariant,
is my group a symmetry of my simulated task.

    from symrl.testing import assert_group
    def test_my_group():
        assert_group("groups/my_part.yaml", order=8, abelian=False)
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from symrl.groups import FiniteGroup, load_group
from symrl.reps import representation


def assert_group(group: FiniteGroup | str, order: int | None = None,
                 abelian: bool | None = None) -> FiniteGroup:
    """Check the group axioms on the Cayley table and that the matrices realise it.

    closure (every product is an element), identity, inverses, associativity, orthogonality,
    and matrices[cayley[i, j]] == matrices[i] @ matrices[j]; optionally the order and abelianness.
    """
    g = load_group(group) if isinstance(group, str) else group
    n, table, mats = g.order, g.cayley, g.matrices
    assert table.shape == (n, n) and table.min() >= 0 and table.max() < n, "not closed"
    assert all(sorted(row) == list(range(n)) for row in table), "a Cayley row is not a permutation"
    e = g.identity
    assert np.allclose(mats[e], np.eye(g.dim)), "element 0 is not the identity matrix"
    assert (table[e] == np.arange(n)).all() and (table[:, e] == np.arange(n)).all(), "identity"
    assert (table[np.arange(n), g.inverses] == e).all(), "inverses"
    assert _associative(table), "not associative"
    assert np.allclose(np.einsum("gij,hjk->ghik", mats, mats), mats[table], atol=1e-12), \
        "the matrices do not multiply as the Cayley table says"
    assert np.allclose(np.einsum("gji,gjk->gik", mats, mats), np.eye(g.dim), atol=1e-12), \
        "not orthogonal"
    if order is not None:
        assert n == order, f"{g.name}: order {n}, expected {order}"
    if abelian is not None:
        assert g.is_abelian == abelian, f"{g.name}: abelian is {g.is_abelian}, expected {abelian}"
    return g


def _associative(table: np.ndarray) -> bool:
    n = len(table)
    a, b, c = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
    return bool((table[table[a, b], c] == table[a, table[b, c]]).all())


def assert_equivariant(fn: Callable[[Any], Any], rho_in: np.ndarray, rho_out: np.ndarray,
                       inputs: np.ndarray, atol: float = 1e-5) -> float:
    """fn(ρ_in(g)·x) == ρ_out(g)·fn(x) for every g; inputs (..., d_in).  Returns the max error.

    Pass rho_out = identities for an invariant function (a critic).
    """
    reference = np.asarray(fn(inputs))
    worst = 0.0
    for g in range(len(rho_in)):
        moved = np.asarray(fn(inputs @ rho_in[g].T))
        expected = reference @ rho_out[g].T
        worst = max(worst, float(np.max(np.abs(moved - expected))))
    assert worst <= atol, f"equivariance error {worst:.3g} > {atol}"
    return worst


def assert_task_symmetry(task: Any, group: FiniteGroup | str, seed: int = 0, steps: int = 100,
                         every: int = 1, policy: Callable[[Any], np.ndarray] | None = None,
                         atol: float = 1e-6) -> float:
    """One simulated step commutes with every g: step(g·s, ρ_act(g)·a) == ρ_obs(g)·step(s, a).

    Rolls out `steps` control steps of task.make_env(seed) with `policy(env) -> action` (default:
    uniform random actions in [-1, 1]) and, for every `every`-th state s along it, moves the full
    MuJoCo state by each element g with task.transform_physics_state (symrl.api.PhysicsSymmetry),
    steps a second env once with ρ_act(g)·a and compares its observation with ρ_obs(g) applied to
    the original next observation.  This checks the declared field layouts, the state transform
    and the simulator together.  Returns the largest error; fails naming the elements above atol.
    """
    import mujoco

    from symrl.episodes import flat_obs

    if not callable(getattr(task, "transform_physics_state", None)):
        raise TypeError(f"{type(task).__name__} has no transform_physics_state(physics, g) "
                        "(see symrl.api.PhysicsSymmetry)")
    g = load_group(group) if isinstance(group, str) else group
    rho_obs, rho_act = representation(task.obs_layout, g), representation(task.action_layout, g)
    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    env, probe = task.make_env(seed), task.make_env(seed + 1)
    rng = np.random.default_rng(seed)
    ts, visited = env.reset(), []
    for t in range(steps):
        if ts.last():
            break
        action = (np.asarray(policy(env), np.float64) if policy is not None
                  else rng.uniform(-1.0, 1.0, task.action_layout.dim))
        m, d = env.physics.model.ptr, env.physics.data.ptr
        state = np.empty(mujoco.mj_stateSize(m, kind))
        mujoco.mj_getState(m, d, state, kind)
        ts = env.step(action)
        if t % every == 0:
            visited.append((state, action, flat_obs(ts.observation).astype(np.float64)))
    assert visited, "the rollout ended before its first step"
    worst = np.zeros(g.order)
    for state, action, next_obs in visited:
        for i in range(g.order):
            probe.reset()
            mujoco.mj_setState(probe.physics.model.ptr, probe.physics.data.ptr, state, kind)
            task.transform_physics_state(probe.physics, g.matrices[i])
            moved = flat_obs(probe.step(rho_act[i] @ action).observation).astype(np.float64)
            worst[i] = max(worst[i], float(np.max(np.abs(moved - rho_obs[i] @ next_obs))))
    bad = {g.label(i): f"{e:.2e}" for i, e in enumerate(worst) if e > atol}
    assert not bad, (f"{type(task).__name__}: one-step symmetry error above {atol} over "
                     f"{len(visited)} states: {bad}")
    return float(worst.max())
