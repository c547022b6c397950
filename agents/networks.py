"""The networks of every agent, written once over feature types (`symrl.equivariant`).

Every layer is an `EquiLinear` between feature types.  With the trivial group the types are
plain vectors and the layers are ordinary dense layers (SAC, RSAC); with the task's group the
same code builds RSAC-Equi: hidden features in the regular representation, pointwise
nonlinearities (they commute with permutation matrices), an equivariant recurrent cell whose
gates are regular features, Q invariant, the actor mean in ρ_act and a log-std tied to what
ρ_act allows.

The recurrent cell hoists its input projection out of the time loop (one matmul over every
step), so the scan body is one fused-gate matmul h·W_h plus elementwise gates.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, NamedTuple

import haiku as hk
import jax
import jax.numpy as jnp
import numpy as np

from symrl.api import Spaces
from symrl.equivariant import FeatureType, block_bases, equivariant_basis, \
    invariant_diagonal_basis, trivial_rep

LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0
OUTPUT_SCALE = 1e-3          # small last layers (rlkit-style): near-zero initial Q and mean


@dataclass(frozen=True, eq=False)
class NetTypes:
    """The feature types networks are built from, for one group (trivial for plain nets)."""

    obs: FeatureType
    act: FeatureType
    regular: np.ndarray            # (|G|, |G|, |G|)
    log_std_basis: np.ndarray      # (k, act_dim): the log-stds an equivariant Gaussian may have

    @property
    def order(self) -> int:
        return self.regular.shape[0]

    def hidden(self, channels: int) -> FeatureType:
        """`channels` hidden units as channels // |G| copies of the regular representation."""
        return self.obs.like(self.regular, max(channels // self.order, 1))

    def invariant(self, n: int) -> FeatureType:
        return self.obs.like(trivial_rep(self.order), n)


def plain_types(obs_dim: int, act_dim: int) -> NetTypes:
    """Types for unconstrained networks: the trivial group."""
    one = (0,)
    return NetTypes(FeatureType(((np.eye(obs_dim)[None], 1),), one),
                    FeatureType(((np.eye(act_dim)[None], 1),), one),
                    np.ones((1, 1, 1)), np.eye(act_dim))


def group_types(spaces: Spaces) -> NetTypes:
    """Types for equivariant networks on the task's group."""
    gens = tuple(spaces.group.generators)
    return NetTypes(FeatureType(((np.asarray(spaces.rho_obs), 1),), gens),
                    FeatureType(((np.asarray(spaces.rho_act), 1),), gens),
                    np.asarray(spaces.regular),
                    invariant_diagonal_basis(np.asarray(spaces.rho_act), gens))


class EquiLinear(hk.Module):
    """x ↦ x·W + b with W an equivariant map fin → fout and b an invariant vector of fout.

    W is assembled from per-block coefficients c (m_out, m_in, k) and the solved basis
    (k, d_out, d_in); the variance of W's entries is scale²/fin.dim, like a LeCun-normal layer.
    """

    def __init__(self, fin: FeatureType, fout: FeatureType, bias: bool = True,
                 scale: float = 1.0, name: str | None = None):
        super().__init__(name=name)
        self.fin, self.fout, self.use_bias, self.scale = fin, fout, bias, scale

    def weight(self) -> jax.Array:
        rows = []
        for i, ((rout, mout), bases) in enumerate(zip(self.fout.blocks, block_bases(self.fin, self.fout))):
            cols = []
            for j, ((rin, min_), basis) in enumerate(zip(self.fin.blocks, bases)):
                d_out, d_in = rout.shape[-1], rin.shape[-1]
                if basis.shape[0] == 0:
                    cols.append(jnp.zeros((mout * d_out, min_ * d_in)))
                    continue
                std = self.scale * np.sqrt(d_out * d_in / (basis.shape[0] * self.fin.dim))
                c = hk.get_parameter(f"w{i}_{j}", (mout, min_, basis.shape[0]),
                                     init=hk.initializers.RandomNormal(std))
                w = jnp.einsum("abk,kij->aibj", c, jnp.asarray(basis, c.dtype))
                cols.append(w.reshape(mout * d_out, min_ * d_in))
            rows.append(jnp.concatenate(cols, axis=1))
        return jnp.concatenate(rows, axis=0).T                      # (fin.dim, fout.dim)

    def bias(self) -> jax.Array:
        return invariant_vector(self.fout, "b", jnp.zeros)

    def __call__(self, x: jax.Array) -> jax.Array:
        y = x @ self.weight()
        return y + self.bias() if self.use_bias else y


def invariant_vector(ftype: FeatureType, prefix: str, init: Callable) -> jax.Array:
    """A learned vector of `ftype` that every group element fixes (per block: the invariant
    basis; for the trivial group, one free entry per feature)."""
    parts = []
    for i, (rep, mult) in enumerate(ftype.blocks):
        basis = equivariant_basis(trivial_rep(rep.shape[0]), rep, ftype.generators)[..., 0]
        if basis.shape[0] == 0:
            parts.append(jnp.zeros((mult * rep.shape[-1],)))
            continue
        c = hk.get_parameter(f"{prefix}{i}", (mult, basis.shape[0]), init=init)
        parts.append((c @ jnp.asarray(basis, c.dtype)).reshape(-1))
    return jnp.concatenate(parts)


class EquiLayerNorm(hk.Module):
    """Layer normalisation that commutes with the group: the mean and variance over all features
    are invariant under the permutation representations of hidden features, and the learned
    scale and offset are invariant vectors.  With the trivial group it is ordinary LayerNorm."""

    def __init__(self, ftype: FeatureType, eps: float = 1e-5, name: str | None = None):
        super().__init__(name=name)
        self.ftype, self.eps = ftype, eps

    def __call__(self, x: jax.Array) -> jax.Array:
        mean = jnp.mean(x, axis=-1, keepdims=True)
        var = jnp.var(x, axis=-1, keepdims=True)
        scale = invariant_vector(self.ftype, "scale", jnp.ones)
        offset = invariant_vector(self.ftype, "offset", jnp.zeros)
        return (x - mean) * jax.lax.rsqrt(var + self.eps) * scale + offset


class MLP(hk.Module):
    """ReLU layers between regular-feature types, then a linear output layer.

    layer_norm: normalise each hidden layer before its ReLU (RLPD's critic, Ball et al. 2023):
    it bounds how far the output can extrapolate to inputs the data never showed.
    """

    def __init__(self, types: NetTypes, fin: FeatureType, sizes: tuple[int, ...],
                 fout: FeatureType, layer_norm: bool = False, name: str | None = None):
        super().__init__(name=name)
        self.layers = []
        for n in sizes:
            fh = types.hidden(n)
            norm = EquiLayerNorm(fh) if layer_norm else (lambda x: x)
            self.layers.append((EquiLinear(fin, fh), norm))
            fin = fh
        self.out = EquiLinear(fin, fout, scale=OUTPUT_SCALE)

    def __call__(self, x: jax.Array) -> jax.Array:
        for layer, norm in self.layers:
            x = jax.nn.relu(norm(layer(x)))
        return self.out(x)


# ------------------------------------------------------------------ recurrent core

def _gate_affine(hidden: int) -> tuple[np.ndarray, np.ndarray]:
    """(s, 1 − s) with [σ(i) σ(f) tanh(g) σ(o)] = tanh(z·s)·s + (1 − s) over the whole 4H row,
    s = ½ on the sigmoid gates and 1 on g, since σ(x) = ½·tanh(x/2) + ½: one tanh instead of
    three sigmoids, four slices and a tanh (a forward-only scan takes 2.5 instead of 4.5 ms at
    16 × 65 steps on the AVX2 Zen 3)."""
    s = np.full(4 * hidden, 0.5, np.float32)
    s[2 * hidden:3 * hidden] = 1.0
    return s, 1.0 - s


def _lstm_gates(carry, xw_t, w_h, b):
    """One LSTM step on the input projection xw_t (bias b added here, where the step adds
    anyway, not over the whole (T, B, 4H) projection)."""
    h, c = carry
    s, t = _gate_affine(h.shape[-1])
    gates = jnp.tanh((xw_t + h @ w_h + b) * s) * s + t
    i, f, g, o = jnp.split(gates, 4, axis=-1)
    c = f * c + i * g
    h = o * jnp.tanh(c)
    return (h, c), (h, c, i, f, g, o)


@jax.custom_vjp
def lstm_scan(xw: jax.Array, w_h: jax.Array, b: jax.Array, h0: jax.Array, c0: jax.Array):
    """LSTM over input projections xw (T, B, 4H) without their bias b (4H,): returns
    (hs (T, B, H), (h_T, c_T)).

    Hand-written backward: the reverse scan only propagates dz_t and dh_{t−1} = dz_t·W_hᵀ; the
    weight gradient is one matmul over all steps afterwards (autodiff would accumulate a
    rank-B update of W_h inside every step, which dominated the update time).
    """
    (h, c), (hs, *_) = jax.lax.scan(lambda cr, x: _lstm_gates(cr, x, w_h, b), (h0, c0), xw)
    return hs, (h, c)


def _lstm_scan_fwd(xw, w_h, b, h0, c0):
    (h, c), saved = jax.lax.scan(lambda cr, x: _lstm_gates(cr, x, w_h, b), (h0, c0), xw)
    return (saved[0], (h, c)), (w_h, h0, c0, saved)


def _lstm_scan_bwd(res, cotangents):
    w_h, h0, c0, (hs, cs, i, f, g, o) = res
    d_hs, (d_h_last, d_c_last) = cotangents
    c_prev = jnp.concatenate([c0[None], cs[:-1]])
    h_prev = jnp.concatenate([h0[None], hs[:-1]])
    # The barriers keep XLA from folding these transposes into the dots: folded, the step's
    # dz·W_hᵀ repacks W_h every step and the weight gradient runs as a transposed-operand dot
    # off the fast kernels (together 1.5× the backward's time on the AVX2 Zen 3).
    w_h_t = jax.lax.optimization_barrier(w_h.T)

    def back(carry, t_slice):
        dh_next, dc_next = carry
        d_h_t, c_t, c_p, i_t, f_t, g_t, o_t = t_slice
        dh = d_h_t + dh_next
        tc = jnp.tanh(c_t)
        dc = dc_next + dh * o_t * (1.0 - tc ** 2)
        dz = jnp.concatenate([dc * g_t * i_t * (1.0 - i_t), dc * c_p * f_t * (1.0 - f_t),
                              dc * i_t * (1.0 - g_t ** 2), dh * tc * o_t * (1.0 - o_t)], -1)
        return (dz @ w_h_t, dc * f_t), dz

    (dh0, dc0), dz = jax.lax.scan(back, (d_h_last, d_c_last), (d_hs, cs, c_prev, i, f, g, o),
                                  reverse=True)
    steps = dz.shape[0] * dz.shape[1]
    h_prev_t = jax.lax.optimization_barrier(h_prev.reshape(steps, -1).T)
    d_w_h = jax.lax.optimization_barrier(h_prev_t @ dz.reshape(steps, -1))
    return dz, d_w_h, dz.sum((0, 1)), dh0, dc0


lstm_scan.defvjp(_lstm_scan_fwd, _lstm_scan_bwd)


def _gru_step(carry, xw_t, w_h, b_x, b_h):
    (h,) = carry
    xz, xr, xn = jnp.split(xw_t + b_x, 3, axis=-1)
    hz, hr, hn = jnp.split(h @ w_h + b_h, 3, axis=-1)
    z, r = jax.nn.sigmoid(xz + hz), jax.nn.sigmoid(xr + hr)
    h = (1.0 - z) * jnp.tanh(xn + r * hn) + z * h
    return (h,), h


class RecurrentCore(hk.Module):
    """LSTM or GRU over (B, T, d_in) with gates in `hidden`'s type; carry is a tuple of (B, H)."""

    def __init__(self, kind: str, fin: FeatureType, hidden: FeatureType, name: str | None = None):
        super().__init__(name=name)
        self.kind, self.hidden = kind, hidden
        n_gates = 4 if kind == "lstm" else 3
        gates = FeatureType(hidden.blocks * n_gates, hidden.generators)
        self.input = EquiLinear(fin, gates, name="input")
        self.recurrent = EquiLinear(hidden, gates, bias=kind == "gru", name="recurrent")

    def initial_state(self, batch: int) -> tuple[jax.Array, ...]:
        zeros = jnp.zeros((batch, self.hidden.dim))
        return (zeros, zeros) if self.kind == "lstm" else (zeros,)

    def __call__(self, x: jax.Array, carry: tuple[jax.Array, ...] | None
                 ) -> tuple[jax.Array, tuple[jax.Array, ...]]:
        if carry is None:
            carry = self.initial_state(x.shape[0])
        # time-major before the projection: the transpose then moves d_in-wide rows, not the
        # 4H-wide projections (that transpose and its copy cost as much as a whole scan); the
        # projection's bias is added inside the step
        xw = jnp.swapaxes(x, 0, 1) @ self.input.weight()
        b_x, w_h = self.input.bias(), self.recurrent.weight()
        if self.kind == "lstm":
            hs, carry = lstm_scan(xw, w_h, b_x, *carry)
        else:
            b_h = self.recurrent.bias()
            carry, hs = jax.lax.scan(lambda c, x_t: _gru_step(c, x_t, w_h, b_x, b_h), carry, xw)
        return jnp.swapaxes(hs, 0, 1), carry


class HistoryEncoder(hk.Module):
    """Per step concat(ReLU(embed(prev action)), ReLU(embed(obs))) → recurrent core."""

    def __init__(self, types: NetTypes, obs_embed: int, action_embed: int, rnn: str,
                 rnn_hidden: int, name: str | None = None):
        super().__init__(name=name)
        fo, fa = types.hidden(obs_embed), types.hidden(action_embed)
        self.embed_obs = EquiLinear(types.obs, fo, name="embed_obs")
        self.embed_act = EquiLinear(types.act, fa, name="embed_action")
        self.core = RecurrentCore(rnn, fa + fo, types.hidden(rnn_hidden), name="core")

    def __call__(self, obs: jax.Array, prev_action: jax.Array, carry: Any):
        x = jnp.concatenate([jax.nn.relu(self.embed_act(prev_action)),
                             jax.nn.relu(self.embed_obs(obs))], axis=-1)
        return self.core(x, carry)


class PolicyHead(hk.Module):
    """(encoding, obs) → pre-squash Gaussian (mean in ρ_act, invariant log-std)."""

    def __init__(self, types: NetTypes, f_encoding: FeatureType | None, shortcut: int,
                 sizes: tuple[int, ...], name: str | None = None):
        super().__init__(name=name)
        self.shortcut = EquiLinear(types.obs, types.hidden(shortcut), name="shortcut") \
            if f_encoding is not None else None
        fin = types.obs if f_encoding is None else f_encoding + types.hidden(shortcut)
        self.basis = types.log_std_basis
        fout = types.act + types.invariant(self.basis.shape[0])
        self.mlp = MLP(types, fin, sizes, fout, name="mlp")
        self.act_dim = types.act.dim

    def __call__(self, z: jax.Array | None, obs: jax.Array) -> tuple[jax.Array, jax.Array]:
        x = obs if self.shortcut is None else jnp.concatenate(
            [z, jax.nn.relu(self.shortcut(obs))], axis=-1)
        out = self.mlp(x)
        mean, coeff = out[..., :self.act_dim], out[..., self.act_dim:]
        log_std = coeff @ jnp.asarray(self.basis, coeff.dtype)
        return mean, jnp.clip(log_std, LOG_STD_MIN, LOG_STD_MAX)


class TwinQHead(hk.Module):
    """(encoding, obs, action) → (Q1, Q2), both invariant."""

    def __init__(self, types: NetTypes, f_encoding: FeatureType | None, shortcut: int,
                 sizes: tuple[int, ...], layer_norm: bool = False, name: str | None = None):
        super().__init__(name=name)
        f_oa = types.obs + types.act
        self.shortcut = EquiLinear(f_oa, types.hidden(shortcut), name="shortcut") \
            if f_encoding is not None else None
        fin = f_oa if f_encoding is None else f_encoding + types.hidden(shortcut)
        self.q1 = MLP(types, fin, sizes, types.invariant(1), layer_norm, name="q1")
        self.q2 = MLP(types, fin, sizes, types.invariant(1), layer_norm, name="q2")

    def __call__(self, z: jax.Array | None, obs: jax.Array, action: jax.Array):
        x = jnp.concatenate([obs, action], axis=-1)
        if self.shortcut is not None:
            x = jnp.concatenate([z, jax.nn.relu(self.shortcut(x))], axis=-1)
        return self.q1(x)[..., 0], self.q2(x)[..., 0]


class Networks(NamedTuple):
    """Pure functions of one network family, as the learner uses them.

    actor_encode(params, obs (N,T,do), prev_action (N,T,da), carry|None) -> (z, carry)
    actor_head(params, z, obs) -> (mean, log_std)
    critic_encode(params, obs, prev_action, carry|None) -> (z, carry)
    critic_q(params, z, obs, action) -> (q1, q2)
    init_actor(rng, obs, prev) / init_critic(rng, obs, prev, action) -> params
    initial_carry() -> the actor's carry for one acting episode
    """

    actor_encode: Callable
    actor_head: Callable
    critic_encode: Callable
    critic_q: Callable
    init_actor: Callable
    init_critic: Callable
    initial_carry: Callable


def build_networks(types: NetTypes, sizes: tuple[int, ...], recurrent: dict | None,
                   critic_layer_norm: bool = False) -> Networks:
    """Actor and critic as pure functions.  recurrent=None: Markov MLPs on the observation
    (the encoding is the observation itself); else dict(obs_embed, action_embed, rnn, rnn_hidden).
    critic_layer_norm: LayerNorm in the Q heads' hidden layers (see `MLP`)."""

    def encoder(name: str):
        if recurrent is None:
            return lambda obs, prev, carry: (obs, ())   # unused by the Markov heads
        return HistoryEncoder(types, recurrent["obs_embed"], recurrent["action_embed"],
                              recurrent["rnn"], recurrent["rnn_hidden"], name=name)

    f_enc = None if recurrent is None else types.hidden(recurrent["rnn_hidden"])
    short_pi = 0 if recurrent is None else recurrent["obs_embed"]
    short_q = 0 if recurrent is None else recurrent["obs_embed"] + recurrent["action_embed"]

    @hk.multi_transform
    def actor():
        enc = encoder("encoder")
        head = PolicyHead(types, f_enc, short_pi, sizes, name="policy")

        def init(obs, prev):
            z, _ = enc(obs, prev, None)
            return head(z, obs)
        return init, (enc, head)

    @hk.multi_transform
    def critic():
        enc = encoder("encoder")
        head = TwinQHead(types, f_enc, short_q, sizes, critic_layer_norm, name="q")

        def init(obs, prev, action):
            z, _ = enc(obs, prev, None)
            return head(z, obs, action)
        return init, (enc, head)

    def carry0():
        if recurrent is None:
            return ()
        h = types.hidden(recurrent["rnn_hidden"]).dim
        zeros = jnp.zeros((1, h))
        return (zeros, zeros) if recurrent["rnn"] == "lstm" else (zeros,)

    a_enc, a_head = actor.apply
    c_enc, c_q = critic.apply
    return Networks(
        actor_encode=lambda p, obs, prev, carry: a_enc(p, None, obs, prev, carry),
        actor_head=lambda p, z, obs: a_head(p, None, z, obs),
        critic_encode=lambda p, obs, prev, carry: c_enc(p, None, obs, prev, carry),
        critic_q=lambda p, z, obs, act: c_q(p, None, z, obs, act),
        init_actor=actor.init, init_critic=critic.init, initial_carry=carry0)
