"""Assertions for users' own pytest files: is my group a group, is my network equivariant.

    from symrl.testing import assert_group
    def test_my_group():
        assert_group("groups/my_part.yaml", order=8, abelian=False)
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from symrl.groups import FiniteGroup, load_group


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
