"""Representations of a group on observation and action vectors, built from a field layout.

A task declares its observation and action as named fields, each with a transformation type
relative to the group's matrix g acting on physical space.  For every element the framework
builds ρ(g) once, as a stacked float array (|G|, d, d): augmentation is one einsum, the
auxiliary losses and the equivariant layers use the same arrays.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Literal

import numpy as np

from symrl.errors import SpecError
from symrl.groups import FiniteGroup

FieldKind = Literal["scalar", "pseudoscalar", "vector", "pseudovector"]
FIELD_KINDS: tuple[str, ...] = ("scalar", "pseudoscalar", "vector", "pseudovector")


@dataclass(frozen=True)
class Field:
    """One named block of a vector: `size` components transforming as `kind`.

    vector:       first n components (n = group dimension) map by g, the rest are invariant
                  (e.g. the z of a position under a planar group).
    pseudovector: det(g)·g on the first n components, trailing components × det(g)
                  (a torque or an angular velocity: τz flips sign under a planar reflection).
    scalar:       unchanged.   pseudoscalar: × det(g) (a signed angle under a reflection).
    """

    name: str
    kind: FieldKind
    size: int = 1

    def __post_init__(self) -> None:
        if self.kind not in FIELD_KINDS:
            raise SpecError(f"field {self.name!r}: unknown kind {self.kind!r} (expected one of "
                            f"{', '.join(FIELD_KINDS)})")
        if self.size < 1:
            raise SpecError(f"field {self.name!r}: size must be ≥ 1, got {self.size}")

    def block(self, g: np.ndarray) -> np.ndarray:
        """The (size, size) matrix by which this field transforms under the matrix g."""
        n = g.shape[0]
        det = float(np.round(np.linalg.det(g)))
        out = np.eye(self.size)
        if self.kind in ("vector", "pseudovector"):
            if self.size < n:
                raise SpecError(f"field {self.name!r}: a {self.kind} needs at least {n} "
                                f"components for a {n}-D group, it has {self.size}")
            out[:n, :n] = g
        if self.kind == "pseudovector":
            out *= det
        elif self.kind == "pseudoscalar":
            out *= det
        return out


@dataclass(frozen=True)
class Layout:
    """An ordered list of fields: the structure of an observation or an action vector."""

    fields: tuple[Field, ...]

    @classmethod
    def of(cls, spec: Iterable[tuple[str, str, int]]) -> "Layout":
        """Layout.of([("tip", "vector", 3), ("torque", "pseudovector", 3)])."""
        return cls(tuple(Field(name, kind, size) for name, kind, size in spec))

    @property
    def dim(self) -> int:
        return sum(f.size for f in self.fields)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.fields)

    def slices(self) -> dict[str, slice]:
        out, start = {}, 0
        for f in self.fields:
            out[f.name] = slice(start, start + f.size)
            start += f.size
        return out

    def matrix(self, g: np.ndarray) -> np.ndarray:
        """ρ(g) for one matrix g: the block-diagonal of the fields' blocks."""
        rho = np.zeros((self.dim, self.dim))
        for f, s in zip(self.fields, self.slices().values()):
            rho[s, s] = f.block(g)
        return rho


def representation(layout: Layout, group: FiniteGroup) -> np.ndarray:
    """ρ(g) for every element, stacked: (|G|, d, d) float64, element order as in `group`."""
    return np.stack([layout.matrix(g) for g in group.matrices])


def regular_representation(group: FiniteGroup) -> np.ndarray:
    """The regular representation (|G|, |G|, |G|): R(g) e_h = e_{gh}, from the Cayley table."""
    n = group.order
    reg = np.zeros((n, n, n))
    for g in range(n):
        reg[g, group.cayley[g], np.arange(n)] = 1.0
    return reg


def is_homomorphism(rho: np.ndarray, group: FiniteGroup, atol: float = 1e-12) -> bool:
    """ρ(g)ρ(h) = ρ(gh) for all pairs and ρ(e) = I."""
    prod = np.einsum("gij,hjk->ghik", rho, rho)
    return bool(np.allclose(prod, rho[group.cayley], atol=atol)
                and np.allclose(rho[group.identity], np.eye(rho.shape[-1]), atol=atol))

