"""Exact group closure, shipped groups, and every malformed definition's one-line error."""

import time

import numpy as np
import pytest
import sympy as sp

from symrl import groups
from symrl.errors import GroupError
from symrl.groups import (FiniteGroup, group_from_generators, group_from_mapping, is_zero,
                          load_group, load_group_file, named, shipped_group_names)
from symrl.testing import assert_group

EXPECTED = {"trivial": 1, "Fx": 2, "Fy": 2, "Fxy": 4, "R2": 2, "R3": 3, "R4": 4, "R5": 5, "R6": 6,
            "FxR3": 6, "FyR3": 6, "FxyR4": 8, "FxR5": 10, "FyR5": 10, "FxyR6": 12, "Z2": 2, "D4z": 8}
BOUND_SECONDS = 10.0   # the bound on one proof (CPU time of one core), kept loose


def test_every_shipped_group_is_listed():
    assert set(shipped_group_names()) == set(EXPECTED)


@pytest.mark.parametrize("name,order", sorted(EXPECTED.items()))
def test_shipped_groups_satisfy_the_axioms(name, order):
    assert_group(name, order=order)


@pytest.mark.parametrize("name,order,abelian", [
    ("C4", 4, True), ("D4", 8, False), ("C1", 1, True), ("D1", 2, True), ("D6", 12, False),
    ("Fxy*R4", 8, False), ("Fx*Fy", 4, True), ("R3*Fx", 6, False), ("R2*Fx", 4, True)])
def test_aliases_and_composition(name, order, abelian):
    assert_group(name, order=order, abelian=abelian)


def test_composition_equals_the_shipped_dihedral_group():
    composed, shipped = load_group("Fxy*R4"), load_group("FxyR4")
    as_set = lambda g: {tuple(np.round(m, 9).ravel()) for m in g.matrices}
    assert as_set(composed) == as_set(shipped)


def _rotation(turns: sp.Expr) -> sp.Matrix:
    return sp.Matrix([[sp.cos(2 * sp.pi * turns), -sp.sin(2 * sp.pi * turns)],
                      [sp.sin(2 * sp.pi * turns), sp.cos(2 * sp.pi * turns)]])


def _mirror(degrees: int) -> sp.Matrix:
    c, s = sp.cos(sp.pi * degrees / 90), sp.sin(sp.pi * degrees / 90)
    return sp.Matrix([[c, s], [s, -c]])


@pytest.mark.parametrize("generators,name", [
    ([_mirror(45)], "D1 (mirror at 45°)"),
    ([_rotation(sp.Rational(1, 2)), _mirror(45)], "D2 (mirror at 45°)"),
    ([_rotation(sp.Rational(1, 7)), _mirror(20)], "D7 (mirror at 20°)"),
    ([_rotation(sp.Rational(1, 8))], "C8"),
    ([_rotation(sp.Rational(1, 8)), _mirror(0)], "D8"),
    ([_rotation(sp.Rational(1, 4)), _mirror(45)], "FxyR4"),       # shipped: its name
    ([_rotation(sp.Rational(1, 3)), _mirror(30)], "FyR3"),
    ([_mirror(90)], "Fy"),
])
def test_a_found_group_is_named_as_symrl_groups_would(generators, name):
    assert named(group_from_generators("found", generators)).name == name


def test_fx_is_the_reflection_across_the_x_axis():
    fx = load_group("Fx")
    assert fx.elements[1] == sp.Matrix([[1, 0], [0, -1]])
    assert "y→-y" in fx.label(1)


def test_elements_are_exact():
    r6 = load_group("R6")
    assert r6.elements[1] == sp.Matrix([[sp.Rational(1, 2), -sp.sqrt(3) / 2],
                                        [sp.sqrt(3) / 2, sp.Rational(1, 2)]])
    assert r6.matrices.dtype == np.float64 and r6.matrices.shape == (6, 2, 2)


def test_inverses_and_identity():
    g = load_group("FxyR6")
    assert g.identity == 0
    for i in range(g.order):
        assert np.allclose(g.matrices[i] @ g.matrices[g.inverses[i]], np.eye(2))


def test_groups_of_any_dimension():
    line = group_from_mapping({"name": "line", "generators": [[[-1]]]}, "inline")
    assert line.order == 2 and line.dim == 1
    assert_group(line)
    cube = group_from_mapping({"name": "oct", "generators": [
        [[0, -1, 0], [1, 0, 0], [0, 0, 1]], [[1, 0, 0], [0, 0, -1], [0, 1, 0]]]}, "inline")
    assert cube.order == 24  # rotations of the cube
    assert_group(cube)


BAD = [
    ({"name": "x", "generators": [[["cos(1)", "-sin(1)"], ["sin(1)", "cos(1)"]]]}, "not of finite order"),
    ({"name": "x", "generators": [[[2, 0], [0, 1]]]}, "not orthogonal"),
    ({"name": "x", "generators": [[[1, 1], [1, 1]]]}, "singular"),
    ({"name": "x", "generators": [[[1, 0], [0, -1]], [[-1]]]}, "mixed sizes"),
    ({"name": "x", "generators": [[[1, 0], [0]]]}, "not square"),
    ({"name": "x", "generators": [[[1, 0, 0], [0, 1, 0]]]}, "not square"),
    ({"name": "x", "generators": [[]]}, "non-empty"),
    ({"name": "x", "generators": []}, "empty"),
    ({"name": "x", "generators": [[["cos(pi/", 0], [0, 1]]]}, "cannot parse"),
    ({"name": "x", "generators": [[["y", 0], [0, 1]]]}, "unknown name"),
    ({"name": "x", "generators": [[["sqrt(-1)", 0], [0, 1]]]}, "not a real constant"),
    ({"name": "x", "generators": [[[True, 0], [0, 1]]]}, "expected a number"),
    ({"generators": [[[1]]]}, "missing key 'name'"),
    ({"name": "x"}, "missing key 'generators'"),
    ({"name": "x", "generators": [[[1]]], "gens": 1}, "unknown key 'gens'"),
]


@pytest.mark.parametrize("data,reason", BAD)
def test_malformed_groups_are_rejected_with_one_line(data, reason):
    with pytest.raises(GroupError) as info:
        group_from_mapping(data, "my_group.yaml")
    message = str(info.value)
    assert message.startswith("my_group.yaml") and reason in message and "\n" not in message


def test_the_error_names_the_generator():
    data = {"name": "x", "generators": [[[1, 0], [0, -1]], [[2, 0], [0, 1]]]}
    with pytest.raises(GroupError, match="generator 1: not orthogonal"):
        group_from_mapping(data, "g.yaml")


def test_two_reflections_at_an_irrational_angle_generate_an_infinite_group():
    data = {"name": "x", "generators": [[[1, 0], [0, -1]],
                                        [["cos(2)", "sin(2)"], ["sin(2)", "-cos(2)"]]]}
    start = time.thread_time()
    with pytest.raises(GroupError, match="not finite"):
        group_from_mapping(data, "g.yaml")
    assert time.thread_time() - start < BOUND_SECONDS


def test_unknown_name_suggests_the_closest():
    with pytest.raises(GroupError, match="did you mean 'FxyR4'"):
        load_group("FxyR44")


# ---------------------------------------------------------------- large plane groups, proved fast


def rotation(turns: sp.Rational) -> sp.Matrix:
    c, s = sp.cos(2 * sp.pi * turns), sp.sin(2 * sp.pi * turns)
    return sp.Matrix([[c, -s], [s, c]])


def timed(build) -> tuple[FiniteGroup, float]:
    start = time.thread_time()
    group = build()
    return group, time.thread_time() - start


def assert_exact_element(group: FiniteGroup, expected: sp.Matrix) -> None:
    """The element that floats say is `expected` is exactly it."""
    target = np.array(expected.evalf(17).tolist(), dtype=np.float64)
    i = int(np.argmin(np.abs(group.matrices - target).sum(axis=(1, 2))))
    assert isinstance(group.elements[i], sp.ImmutableMatrix)
    assert all(is_zero(x) for x in group.elements[i] - expected)


def assert_plane_group(group: FiniteGroup, order: int, abelian: bool, given: list[sp.Matrix],
                       n: int) -> None:
    """The axioms (assert_group's, or for order > 200, whose associativity check is O(n³) in
    memory, distinct matrices that multiply as the table says), the given generators exactly at
    `generators`, and two of the n rotations exactly R(2π/n) and R(2πk/n)."""
    assert group.order == order and group.is_abelian == abelian
    if order <= 200:
        assert_group(group)
    else:
        mats, table = group.matrices, group.cayley
        assert np.allclose(mats[0], np.eye(2)) and len({m.round(9).tobytes() for m in mats}) == order
        assert np.allclose(np.einsum("gij,hjk->ghik", mats, mats), mats[table], atol=1e-12)
    for i, g in zip(group.generators, given):
        assert all(is_zero(x) for x in group.elements[i] - g)
    assert_exact_element(group, rotation(sp.Rational(1, n)))
    assert_exact_element(group, rotation(sp.Rational(n // 3, n)))


@pytest.mark.parametrize("name,order,abelian", [("C97", 97, True), ("D64", 128, False),
                                                ("C1024", 1024, True), ("D512", 1024, False)])
def test_large_aliases_are_proved_within_the_bound(name, order, abelian):
    group, seconds = timed(lambda: load_group.__wrapped__(name))   # not the cached one
    n = int(name[1:])
    given = [rotation(sp.Rational(1, n))] + ([sp.Matrix([[1, 0], [0, -1]])] if name[0] == "D" else [])
    assert_plane_group(group, order, abelian, given, n)
    assert seconds < BOUND_SECONDS, f"{name}: {seconds:.1f} s"


def test_rotations_by_pi_7_and_pi_11_generate_the_cyclic_group_of_order_154(tmp_path):
    path = tmp_path / "c154.yaml"
    path.write_text("name: c154\ngenerators:\n"
                    "  - [[cos(pi/7), -sin(pi/7)], [sin(pi/7), cos(pi/7)]]\n"
                    "  - [[cos(pi/11), -sin(pi/11)], [sin(pi/11), cos(pi/11)]]\n")
    group, seconds = timed(lambda: load_group_file(path))
    given = [rotation(sp.Rational(1, 14)), rotation(sp.Rational(1, 22))]
    assert_plane_group(group, 154, True, given, 154)
    assert seconds < BOUND_SECONDS


def test_a_dihedral_group_with_its_axes_at_an_irrational_angle():
    """Reflections across the lines at 1/2 rad and 1/2 rad + π/4 (F(1), F(1 + π/2)): D4 turned
    by an angle that is no rational multiple of π, still proved on the plane route."""
    group, seconds = timed(lambda: group_from_mapping({"name": "x", "generators": [
        [["cos(1)", "sin(1)"], ["sin(1)", "-cos(1)"]],
        [["-sin(1)", "cos(1)"], ["cos(1)", "sin(1)"]]]}, "g.yaml"))
    assert_group(group, order=8, abelian=False)
    assert_exact_element(group, rotation(sp.Rational(1, 4)))
    assert seconds < BOUND_SECONDS


@pytest.mark.parametrize("generators,reason", [
    # a rational point of the circle 5e-11 rad from R(2π/7): not identified, so the generic
    # closure decides, and finds R^7 ≈ I in floats but not exactly
    ([[["3070638383/4924921585", "-3850458744/4924921585"],
       ["3850458744/4924921585", "3070638383/4924921585"]]], "not finite"),
    # a rotation by 2π/600 with a reflection: 1200 elements
    ([[["cos(2*pi/600)", "-sin(2*pi/600)"], ["sin(2*pi/600)", "cos(2*pi/600)"]], [[1, 0], [0, -1]]],
     "more than 1024 elements"),
])
def test_infinite_or_too_large_plane_groups_are_refused_within_the_bound(generators, reason):
    start = time.thread_time()
    with pytest.raises(GroupError) as info:
        group_from_mapping({"name": "x", "generators": generators}, "g.yaml")
    message = str(info.value)
    assert message.startswith("g.yaml") and reason in message and "\n" not in message
    assert time.thread_time() - start < BOUND_SECONDS


def test_a_proof_past_the_deadline_is_refused_with_one_line(monkeypatch):
    monkeypatch.setattr(groups, "PROOF_SECONDS", 0.0)
    with pytest.raises(GroupError) as info:
        load_group_file(groups.shipped_group_dir() / "D4z.yaml")
    message = str(info.value)
    assert message.startswith(str(groups.shipped_group_dir() / "D4z.yaml"))
    assert "exact proof exceeded 0 s" in message and "\n" not in message
