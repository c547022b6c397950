"""Squashed Gaussian policies whose action set respects the symmetry.

`tanh` squashes each component into [-1, 1]: the box is invariant only under the signed
permutations (D4), so for a 3- or 6-fold rotation the squashed policy cannot be equivariant
(docs/reference-simulator.md §9, item 14).  `radial` maps the planar part u of every vector / pseudovector action
field to tanh(|u|)·u/|u| (the open unit disk, invariant under every orthogonal map of the plane,
and the effective action set of the peg task's norm-clipped IK) and the other components by
tanh (they are invariant or flip sign, and tanh is odd).  Radial squashing commutes with ρ_act,
so an equivariant pre-squash Gaussian gives an equivariant policy, and the actor's
equivariance loss is exact on pre-squash means.
"""

from __future__ import annotations

import distrax
import jax
import jax.numpy as jnp
import numpy as np

from symrl.reps import Layout

_SMALL = 1e-4


def radial_groups(layout: Layout, plane_dim: int) -> np.ndarray:
    """An int label per action component: the same label ≥ 0 for the planar part of one
    vector field, -1 for components squashed by tanh."""
    labels, next_label = [], 0
    for f in layout.fields:
        if f.kind in ("vector", "pseudovector") and plane_dim >= 2:
            labels += [next_label] * plane_dim + [-1] * (f.size - plane_dim)
            next_label += 1
        else:
            labels += [-1] * f.size
    return np.array(labels)


def _log_sech2(x: jax.Array) -> jax.Array:
    """log(1 − tanh²x), stable for large |x|."""
    return 2.0 * (jnp.log(2.0) - x - jax.nn.softplus(-2.0 * x))


class RadialTanh(distrax.Bijector):
    """Per radial group u ↦ tanh(|u|)·u/|u|, per other component tanh; event_ndims 1.

    For an n-D group the Jacobian has eigenvalue sech²r radially and tanh(r)/r on the n−1
    tangential directions: log|det J| = log sech²r + (n−1)·log(tanh r / r).
    """

    def __init__(self, labels: np.ndarray):
        super().__init__(event_ndims_in=1)
        self._labels = np.asarray(labels)
        n = max(int(self._labels.max(initial=-1)) + 1, 0)
        self._member = jnp.asarray((self._labels[None, :] == np.arange(n)[:, None]), jnp.float32)
        self._radial = jnp.asarray(self._labels >= 0)
        self._sizes = self._member.sum(axis=1)

    def forward_and_log_det(self, x: jax.Array) -> tuple[jax.Array, jax.Array]:
        norm_sq = x ** 2 @ self._member.T                         # (..., n_groups)
        small = norm_sq < _SMALL ** 2
        r = jnp.sqrt(jnp.where(small, 1.0, norm_sq))
        r = jnp.where(small, 0.0, r)
        ratio = jnp.where(small, 1.0 - norm_sq / 3.0, jnp.tanh(r) / jnp.where(small, 1.0, r))
        log_ratio = jnp.where(small, -norm_sq / 3.0, jnp.log(ratio))
        scale = ratio @ self._member                              # tanh(r)/r per component
        y = jnp.where(self._radial, x * scale, jnp.tanh(x))
        log_det_radial = _log_sech2(r) + (self._sizes - 1.0) * log_ratio
        log_det = (jnp.sum(jnp.where(self._radial, 0.0, _log_sech2(x)), axis=-1)
                   + jnp.sum(log_det_radial, axis=-1))
        return y, log_det

    def inverse_and_log_det(self, y: jax.Array) -> tuple[jax.Array, jax.Array]:
        raise NotImplementedError("the policy only samples; log-probs come from the pre-image")


def squash_bijector(kind: str, layout: Layout, plane_dim: int) -> distrax.Bijector:
    """The bijector of `squash: kind` for an action layout on an n-D group."""
    if kind == "tanh":
        return distrax.Block(distrax.Tanh(), 1)
    labels = radial_groups(layout, plane_dim)
    return RadialTanh(labels)


def squashed_gaussian(mean: jax.Array, log_std: jax.Array,
                      bijector: distrax.Bijector) -> distrax.Distribution:
    return distrax.Transformed(distrax.MultivariateNormalDiag(mean, jnp.exp(log_std)), bijector)


def sample_and_log_prob(mean: jax.Array, log_std: jax.Array, bijector: distrax.Bijector,
                        key: jax.Array) -> tuple[jax.Array, jax.Array]:
    """Reparameterised sample and its log-density (shapes (..., d) and (...))."""
    return squashed_gaussian(mean, log_std, bijector).sample_and_log_prob(seed=key)


def mode(mean: jax.Array, bijector: distrax.Bijector) -> jax.Array:
    """The deterministic action: the squashed mean."""
    return bijector.forward(mean)
