"""Exact group closure, shipped groups, and every malformed definition's one-line error."""

import numpy as np
import pytest
import sympy as sp

from symrl.errors import GroupError
from symrl.groups import group_from_mapping, load_group, shipped_group_names
from symrl.testing import assert_group

EXPECTED = {"trivial": 1, "Fx": 2, "Fy": 2, "Fxy": 4, "R2": 2, "R3": 3, "R4": 4, "R5": 5, "R6": 6,
            "FxR3": 6, "FyR3": 6, "FxyR4": 8, "FxR5": 10, "FyR5": 10, "FxyR6": 12, "Z2": 2, "D4z": 8}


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
    with pytest.raises(GroupError, match="not finite"):
        group_from_mapping(data, "g.yaml")


def test_unknown_name_suggests_the_closest():
    with pytest.raises(GroupError, match="did you mean 'FxyR4'"):
        load_group("FxyR44")
