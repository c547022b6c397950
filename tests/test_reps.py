"""Representations from field layouts: homomorphisms, torques as pseudovectors, regular rep."""

import numpy as np
import pytest

from symrl.errors import SpecError
from symrl.groups import load_group
from symrl.reps import Field, Layout, is_homomorphism, regular_representation, representation

PEG = Layout.of([("tip", "vector", 3), ("force", "vector", 3), ("torque", "pseudovector", 3)])
ALL_KINDS = Layout.of([("s", "scalar", 2), ("p", "pseudoscalar", 1), ("v", "vector", 3),
                       ("w", "pseudovector", 3)])


@pytest.mark.parametrize("name", ["Fx", "Fxy", "R3", "R5", "FxyR4", "FxR3", "FyR5", "FxyR6"])
@pytest.mark.parametrize("layout", [PEG, ALL_KINDS], ids=["peg", "all_kinds"])
def test_every_field_type_gives_a_homomorphism(name, layout):
    group = load_group(name)
    rho = representation(layout, group)
    assert rho.shape == (group.order, layout.dim, layout.dim)
    assert is_homomorphism(rho, group)


def test_torque_under_the_reflection_y_to_minus_y():
    fx = load_group("Fx")
    rho = representation(PEG, fx)[1]
    torque = np.array([1.0, 2.0, 3.0])
    x = np.concatenate([[0.1, 0.2, 0.3], [4.0, 5.0, 6.0], torque])
    y = rho @ x
    np.testing.assert_allclose(y[:3], [0.1, -0.2, 0.3])      # position: a vector
    np.testing.assert_allclose(y[3:6], [4.0, -5.0, 6.0])     # force: a vector
    np.testing.assert_allclose(y[6:], [-1.0, 2.0, -3.0])     # torque: (-τx, τy, -τz)


def test_torque_under_a_rotation_is_a_rotated_vector():
    r4 = load_group("R4")
    rot90 = representation(PEG, r4)[1]
    np.testing.assert_allclose(rot90[6:, 6:] @ [1.0, 0.0, 1.0], [0.0, 1.0, 1.0], atol=1e-15)


def test_scalars_and_pseudoscalars():
    fx = load_group("Fx")
    rho = representation(Layout.of([("h", "scalar", 1), ("angle", "pseudoscalar", 1)]), fx)[1]
    np.testing.assert_allclose(rho, np.diag([1.0, -1.0]))


def test_line_group_acts_on_one_component():
    z2 = load_group("Z2")
    rho = representation(Layout.of([("x", "vector", 1), ("cos", "scalar", 1), ("sin", "pseudoscalar", 1)]), z2)
    np.testing.assert_allclose(rho[1], np.diag([-1.0, 1.0, -1.0]))


def test_regular_representation_is_a_permutation_homomorphism():
    group = load_group("FxyR4")
    reg = regular_representation(group)
    assert is_homomorphism(reg, group)
    assert np.allclose(reg.sum(axis=1), 1) and np.allclose(reg.sum(axis=2), 1)


def test_bad_fields():
    with pytest.raises(SpecError, match="unknown kind"):
        Field("tip", "axial")
    with pytest.raises(SpecError, match="needs at least 2"):
        representation(Layout.of([("v", "vector", 1)]), load_group("R4"))
