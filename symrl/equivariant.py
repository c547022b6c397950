"""Equivariant linear maps between group representations, solved numerically (emlp-style).

A feature space is a `FeatureType`: a direct sum of blocks, each `mult` copies of one
representation ρ given as stacked matrices (|G|, d, d).  The linear maps W with
ρ_out(g)·W = W·ρ_in(g) for every generator g form a subspace; its basis is the null space
of the stacked constraint, found once by SVD per pair of representations (not per copy),
and a layer is a learned combination of basis matrices.  Nothing here knows which group it
is: rotations, reflections and the trivial group (ordinary dense layers) are all the same code.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

_NULL_TOL = 1e-8
_CACHE: dict[tuple, np.ndarray] = {}


def equivariant_basis(rho_in: np.ndarray, rho_out: np.ndarray, generators: tuple[int, ...],
                      ) -> np.ndarray:
    """Orthonormal basis (k, d_out, d_in) of {W : ρ_out(g) W = W ρ_in(g) for g in generators}.

    rho_in (|G|, d_in, d_in), rho_out (|G|, d_out, d_out).  Row-major vec(W):
    vec(ρ_out W) = (ρ_out ⊗ I) vec W and vec(W ρ_in) = (I ⊗ ρ_inᵀ) vec W; the generators suffice
    because every element is a product of them.
    """
    key = (rho_in.tobytes(), rho_in.shape, rho_out.tobytes(), rho_out.shape, tuple(generators))
    if key not in _CACHE:
        d_in, d_out = rho_in.shape[-1], rho_out.shape[-1]
        constraint = np.concatenate([
            np.kron(rho_out[g], np.eye(d_in)) - np.kron(np.eye(d_out), rho_in[g].T)
            for g in generators])
        _, s, vt = np.linalg.svd(constraint)
        rank = int(np.sum(s > _NULL_TOL * max(1.0, s.max(initial=0.0))))
        _CACHE[key] = vt[rank:].reshape(-1, d_out, d_in)
    return _CACHE[key]


def trivial_rep(order: int, dim: int = 1) -> np.ndarray:
    """The trivial representation of dimension `dim`: identity for every element."""
    return np.broadcast_to(np.eye(dim), (order, dim, dim)).copy()


@dataclass(frozen=True, eq=False)
class FeatureType:
    """A feature vector's layout: blocks of `mult` copies of a representation (|G|, d, d).

    Channels are ordered block by block, copy by copy: [block0 copy0 (d dims), block0 copy1, …].
    """

    blocks: tuple[tuple[np.ndarray, int], ...]
    generators: tuple[int, ...]

    @property
    def dim(self) -> int:
        return sum(rho.shape[-1] * mult for rho, mult in self.blocks)

    @property
    def order(self) -> int:
        return self.blocks[0][0].shape[0]

    def __add__(self, other: "FeatureType") -> "FeatureType":
        """Direct sum: the type of concat([x, y], -1)."""
        return FeatureType(self.blocks + other.blocks, self.generators)

    def like(self, rho: np.ndarray, mult: int) -> "FeatureType":
        """A type on the same group with one block."""
        return FeatureType(((rho, mult),), self.generators)

    @cached_property
    def matrices(self) -> np.ndarray:
        """ρ(g) of the whole type, block diagonal: (|G|, dim, dim).  For tests and augmentation."""
        out = np.zeros((self.order, self.dim, self.dim))
        start = 0
        for rho, mult in self.blocks:
            d = rho.shape[-1]
            for _ in range(mult):
                out[:, start:start + d, start:start + d] = rho
                start += d
        return out


def block_bases(fin: FeatureType, fout: FeatureType) -> list[list[np.ndarray]]:
    """bases[i][j]: the basis (k, d_out_i, d_in_j) between out block i and in block j."""
    return [[equivariant_basis(rin, rout, fin.generators) for rin, _ in fin.blocks]
            for rout, _ in fout.blocks]


def invariant_diagonal_basis(rho: np.ndarray, generators: tuple[int, ...]) -> np.ndarray:
    """Basis (k, d) of vectors s with ρ(g)·diag(s)·ρ(g)ᵀ = diag(s): the diagonal covariances
    (log-stds) a ρ-equivariant Gaussian may have.  For a rotated planar pair it ties the two
    stds together; for sign flips and permutation-free fields it leaves them free."""
    d = rho.shape[-1]
    eye = np.eye(d)
    # column j of the constraint: vec(ρ e_j e_jᵀ ρᵀ − e_j e_jᵀ), the effect of s_j.
    constraint = np.concatenate([
        np.stack([np.outer(rho[g][:, j], rho[g][:, j]).ravel() - np.outer(eye[j], eye[j]).ravel()
                  for j in range(d)], axis=1)
        for g in generators])
    _, s, vt = np.linalg.svd(constraint)
    rank = int(np.sum(s > _NULL_TOL * max(1.0, s.max(initial=0.0))))
    return vt[rank:]
