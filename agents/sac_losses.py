"""SAC losses and the symmetric pieces (augmentation, invariance and equivariance losses), once.

Shapes: N histories (batch × copies), T steps.  Every loss is a masked mean over valid steps;
`mask` is 1 on real steps and 0 on padding.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from symrl.api import Batch


def masked_mean(x: jax.Array, mask: jax.Array) -> jax.Array:
    """Σ x·mask / Σ mask (0 when the mask is empty)."""
    return jnp.sum(x * mask) / jnp.maximum(jnp.sum(mask), 1.0)


def soft_td_target(rewards: jax.Array, discounts: jax.Array, gamma: float, next_q1: jax.Array,
                   next_q2: jax.Array, next_log_prob: jax.Array, alpha: jax.Array) -> jax.Array:
    """y = r + γ·d·(min(Q1', Q2') − α·log π(ã'|h')); d = 0 on termination.  Not differentiated."""
    soft_v = jnp.minimum(next_q1, next_q2) - alpha * next_log_prob
    return jax.lax.stop_gradient(rewards + gamma * discounts * soft_v)


def critic_td_loss(q1: jax.Array, q2: jax.Array, target: jax.Array, mask: jax.Array) -> jax.Array:
    """Twin-Q regression: mean (Q1 − y)² + mean (Q2 − y)²."""
    return masked_mean((q1 - target) ** 2, mask) + masked_mean((q2 - target) ** 2, mask)


def actor_loss(q1: jax.Array, q2: jax.Array, log_prob: jax.Array, alpha: jax.Array,
               mask: jax.Array) -> jax.Array:
    """mean α·log π(ã|h) − min(Q1, Q2)(h, ã), ã reparameterised."""
    return masked_mean(alpha * log_prob - jnp.minimum(q1, q2), mask)


def behaviour_cloning_loss(action: jax.Array, demo_action: jax.Array, mask: jax.Array,
                           expert: jax.Array) -> jax.Array:
    """mean ‖π(h) − a‖² over the demonstration steps: the deterministic action against the
    demonstrator's (expert (N,) flags whole windows)."""
    return masked_mean(jnp.sum((action - demo_action) ** 2, axis=-1), mask * expert[:, None])


def alpha_loss(log_alpha: jax.Array, log_prob: jax.Array, target_entropy: float,
               mask: jax.Array) -> jax.Array:
    """−α·(mean log π + H̄): raises α while the entropy is below the target H̄."""
    mean_log_prob = jax.lax.stop_gradient(masked_mean(log_prob, mask))
    return -jnp.exp(log_alpha) * (mean_log_prob + target_entropy)


def sample_elements(key: jax.Array, order: int, copies: int) -> jax.Array:
    """`copies` element indices: the identity (0) first, then distinct non-identity elements
    drawn uniformly; copies = order gives the whole group in its own order."""
    if copies == order:
        return jnp.arange(order)
    others = 1 + jax.random.permutation(key, order - 1)[:copies - 1]
    return jnp.concatenate([jnp.zeros((1,), others.dtype), others])


def augment(batch: Batch, rho_obs: jax.Array, rho_act: jax.Array) -> Batch:
    """The K transformed copies g·h of every history, stacked copy-major: (K·B, …).

    rho_obs (K, d_o, d_o), rho_act (K, d_a, d_a): ρ of the chosen elements.  Observations and
    actions transform by one einsum each; rewards, discounts and masks are copied.
    """
    k = rho_obs.shape[0]
    obs = jnp.einsum("kij,btj->kbti", rho_obs, batch.obs)
    act = jnp.einsum("kij,btj->kbti", rho_act, batch.actions)
    tile = lambda x: None if x is None else jnp.broadcast_to(x, (k,) + x.shape).reshape(
        (-1,) + x.shape[1:])
    return Batch(obs.reshape((-1,) + obs.shape[2:]), act.reshape((-1,) + act.shape[2:]),
                 tile(batch.rewards), tile(batch.discounts), tile(batch.mask), tile(batch.expert))


def critic_invariance_loss(q1: jax.Array, q2: jax.Array, mask: jax.Array) -> jax.Array:
    """mean over copies g of mean (Q(h, a) − Q(g·h, g·a))², both heads summed.

    q1, q2: (K, B, T) with copy 0 the identity; mask (B, T).  Q(h, a) is not detached (as the
    paper): both sides move toward each other.
    """
    diff = (q1 - q1[:1]) ** 2 + (q2 - q2[:1]) ** 2
    return jnp.mean(jax.vmap(masked_mean, (0, None))(diff, mask))


def actor_equivariance_loss(mean: jax.Array, rho_act: jax.Array, mask: jax.Array) -> jax.Array:
    """mean over copies g of mean ‖ρ(g)·μ(h) − μ(g·h)‖².

    mean: (K, B, T, d_a) pre-squash Gaussian means of the K copies (copy 0 = identity);
    rho_act (K, d_a, d_a).  Pre-squash is where equivariance is exact for radial squashing.
    """
    moved = jnp.einsum("kij,btj->kbti", rho_act, mean[0])
    sq = jnp.sum((moved - mean) ** 2, axis=-1)
    return jnp.mean(jax.vmap(masked_mean, (0, None))(sq, mask))
