"""One soft actor-critic learner for every agent: MLP or recurrent, plain, augmented, with
auxiliary symmetry losses, or equivariant — the networks and the flags differ, the update is this.

Update order and reuse (why it is fast):
  * one actor pass over o_0…o_T gives the Gaussian at every step; its samples at t+1 feed the
    TD target and its samples at t feed the actor loss (same encoding, same sample);
  * one critic pass encodes the histories; the critic loss uses it with the data actions and
    the actor loss uses the same encoding (stop-gradient) with the policy's actions.
    So the actor loss sees the critic *before* this update's critic step (the reference steps
    the critic first); `tests/test_agent_rsac.py` pins this;
  * one jitted function computes both losses, one gradient, then Adam on actor and critic,
    Polyak on the target critic, and the α step from the same log-probs.
Augmentation stacks the K copies g·h along the batch axis (one einsum), so copies cost batch
size, not Python loops; the aux losses read the copies' Q values and means from the same passes.
The optional behaviour-cloning term (`bc_weight`, not in the paper) reads the same actor pass.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal, Mapping

import jax
import jax.numpy as jnp
import optax

from symrl.api import Batch, Spaces
from symrl.agents import sac_losses as L
from symrl.agents.networks import Networks
from symrl.agents.squash import mode, sample_and_log_prob, squash_bijector
from symrl.errors import SpecError


@dataclass(frozen=True)
class SoftActorCriticConfig:
    """The spec parameters every SAC-family agent shares, at the paper's values; the learner
    reads them from here.  Each agent's config adds its batch shape and networks, and may turn
    the symmetry below (properties: a plain SAC learns from the original histories) into
    options of its own."""

    lr: float = field(default=3e-4, metadata={"gt": 0.0})
    alpha_lr: float = field(default=1e-3, metadata={"gt": 0.0})
    gamma: float = field(default=0.9, metadata={"min": 0.0, "max": 1.0})
    tau: float = field(default=0.005, metadata={"min": 0.0, "max": 1.0})
    init_alpha: float = field(default=0.1, metadata={"gt": 0.0})
    hidden: tuple[int, ...] = (128, 128)
    squash: Literal["tanh", "radial"] = "radial"
    # Not in the paper (docs/profiles.md): a behaviour-cloning pull of the actor towards the
    # demonstrated actions, LayerNorm in the critic's hidden layers, TD targets clipped to the
    # task's return bounds
    bc_weight: float = field(default=0.0, metadata={"min": 0.0})
    critic_layer_norm: bool = False
    td_clip: bool = False

    def __post_init__(self) -> None:
        if not self.hidden or min(self.hidden) < 1:
            raise SpecError(f"params.hidden: expected positive layer sizes, got {self.hidden}")

    @property
    def augment(self) -> bool:
        """TD and actor losses over all K copies, not over the original only."""
        return False

    @property
    def critic_aux_weight(self) -> float:
        return 0.0

    @property
    def actor_aux_weight(self) -> float:
        return 0.0

    def copies(self, order: int) -> int:
        """K histories per sampled history, on a group of `order` elements (1: the original)."""
        return 1


class SoftActorCritic:
    """The Agent protocol (symrl.api.Agent) over a `Networks` family."""

    def __init__(self, nets: Networks, spaces: Spaces, config: SoftActorCriticConfig):
        self.nets, self.spaces, self.config = nets, spaces, config
        self.copies = config.copies(spaces.group.order)
        self.bijector = squash_bijector(config.squash, spaces.action_layout, spaces.group.dim)
        self.rho_obs = jnp.asarray(spaces.rho_obs, jnp.float32)
        self.rho_act = jnp.asarray(spaces.rho_act, jnp.float32)
        self.target_entropy = -float(spaces.action_dim)
        if config.td_clip and spaces.return_bounds is None:
            raise SpecError("params.td_clip: the task declares no return_bounds(gamma) to clip to")
        self.td_range = spaces.return_bounds(config.gamma) if config.td_clip else None
        self.actor_opt = optax.adam(config.lr)
        self.critic_opt = optax.adam(config.lr)
        self.alpha_opt = optax.adam(config.alpha_lr)
        self.act = jax.jit(self._act, static_argnames="deterministic")
        self.update = jax.jit(self._update)

    # ------------------------------------------------------------------ protocol
    def init(self, rng: jax.Array) -> dict[str, Any]:
        k_actor, k_critic, k_state = jax.random.split(rng, 3)
        obs = jnp.zeros((1, 1, self.spaces.obs_dim))
        act = jnp.zeros((1, 1, self.spaces.action_dim))
        actor = self.nets.init_actor(k_actor, obs, act)
        critic = self.nets.init_critic(k_critic, obs, act, act)
        log_alpha = jnp.log(jnp.asarray(self.config.init_alpha, jnp.float32))
        return dict(actor=actor, critic=critic, target=critic,
                    actor_opt=self.actor_opt.init(actor), critic_opt=self.critic_opt.init(critic),
                    log_alpha=log_alpha, alpha_opt=self.alpha_opt.init(log_alpha),
                    step=jnp.zeros((), jnp.int32), rng=k_state)

    def initial_carry(self) -> Any:
        return self.nets.initial_carry()

    def _act(self, state, carry, obs, prev_action, rng, deterministic: bool):
        obs, prev = obs[None, None], prev_action[None, None]
        z, carry = self.nets.actor_encode(state["actor"], obs, prev, carry)
        mean, log_std = self.nets.actor_head(state["actor"], z, obs)
        if deterministic:
            action = mode(mean, self.bijector)
        else:
            action, _ = sample_and_log_prob(mean, log_std, self.bijector, rng)
        return action[0, 0], carry

    # ------------------------------------------------------------------ update
    def _update(self, state: dict[str, Any], batch: Batch) -> tuple[dict[str, Any], Mapping]:
        c, nets, copies = self.config, self.nets, self.copies
        if c.bc_weight > 0 and batch.expert is None:
            raise ValueError("bc_weight > 0 needs batches that flag demonstration windows "
                             "(Batch.expert); this batch has none")
        rng, k_elements, k_policy = jax.random.split(state["rng"], 3)
        n_batch, n_steps = batch.mask.shape
        if copies > 1:
            elements = L.sample_elements(k_elements, self.rho_obs.shape[0], copies)
            rho_act = self.rho_act[elements]
            batch = L.augment(batch, self.rho_obs[elements], rho_act)
        # TD and actor losses over every copy when augmenting, else over the original only
        copy_weight = jnp.zeros((copies, 1, 1)).at[0].set(1.0) if not c.augment \
            else jnp.ones((copies, 1, 1))
        loss_mask = (copy_weight * batch.mask.reshape(copies, n_batch, n_steps)).reshape(
            batch.mask.shape)
        obs = batch.obs
        prev_action = jnp.concatenate([jnp.zeros_like(batch.actions[:, :1]), batch.actions], 1)
        alpha = jnp.exp(state["log_alpha"])
        target = state["target"]

        def loss_fn(actor, critic):
            # actor: one pass over o_0..o_T; sample ã_t for all t
            za, _ = nets.actor_encode(actor, obs, prev_action, None)
            mean, log_std = nets.actor_head(actor, za, obs)
            pi_action, log_prob = sample_and_log_prob(mean, log_std, self.bijector, k_policy)
            # critic loss on the data actions; TD target from the target critic at t+1
            zc, _ = nets.critic_encode(critic, obs, prev_action, None)
            q1, q2 = nets.critic_q(critic, zc[:, :-1], obs[:, :-1], batch.actions)
            zt, _ = nets.critic_encode(target, obs, prev_action, None)
            next_q1, next_q2 = nets.critic_q(target, zt[:, 1:], obs[:, 1:], pi_action[:, 1:])
            y = L.soft_td_target(batch.rewards, batch.discounts, c.gamma, next_q1, next_q2,
                                 log_prob[:, 1:], alpha)
            if self.td_range is not None:
                y = jnp.clip(y, *self.td_range)
            td = L.critic_td_loss(q1, q2, y, loss_mask)
            # actor loss on the critic's encoding (critic frozen: before its step)
            frozen = jax.lax.stop_gradient
            pq1, pq2 = nets.critic_q(frozen(critic), frozen(zc[:, :-1]), obs[:, :-1],
                                     pi_action[:, :-1])
            pi = L.actor_loss(pq1, pq2, log_prob[:, :-1], alpha, loss_mask)
            bc = L.behaviour_cloning_loss(mode(mean[:, :-1], self.bijector), batch.actions,
                                          loss_mask, batch.expert) if c.bc_weight > 0 else jnp.zeros(())
            if copies > 1:
                by_copy = lambda x: x.reshape((copies, n_batch) + x.shape[1:])
                orig_mask = by_copy(batch.mask)[0]
                c_aux = L.critic_invariance_loss(by_copy(q1), by_copy(q2), orig_mask)
                a_aux = L.actor_equivariance_loss(by_copy(mean[:, :-1]), rho_act, orig_mask)
            else:
                c_aux = a_aux = jnp.zeros(())
            total = (td + c.critic_aux_weight * c_aux + pi + c.actor_aux_weight * a_aux
                     + c.bc_weight * bc)
            metrics = dict(critic_loss=td, actor_loss=pi, critic_aux_loss=c_aux,
                           actor_aux_loss=a_aux, bc_loss=bc, q_mean=L.masked_mean(q1, loss_mask),
                           entropy=-L.masked_mean(log_prob[:, :-1], loss_mask))
            return total, (metrics, log_prob[:, :-1])

        grads, (metrics, log_prob) = jax.grad(loss_fn, argnums=(0, 1), has_aux=True)(
            state["actor"], state["critic"])
        actor, actor_opt = _adam_step(self.actor_opt, grads[0], state["actor_opt"], state["actor"])
        critic, critic_opt = _adam_step(self.critic_opt, grads[1], state["critic_opt"],
                                        state["critic"])
        target = optax.incremental_update(critic, target, c.tau)
        a_grad = jax.grad(L.alpha_loss)(state["log_alpha"], log_prob, self.target_entropy,
                                        loss_mask)
        log_alpha, alpha_opt = _adam_step(self.alpha_opt, a_grad, state["alpha_opt"],
                                          state["log_alpha"])
        new_state = dict(actor=actor, critic=critic, target=target, actor_opt=actor_opt,
                         critic_opt=critic_opt, log_alpha=log_alpha, alpha_opt=alpha_opt,
                         step=state["step"] + 1, rng=rng)
        return new_state, dict(metrics, alpha=alpha)


def _adam_step(opt: optax.GradientTransformation, grads, opt_state, params):
    updates, opt_state = opt.update(grads, opt_state, params)
    return optax.apply_updates(params, updates), opt_state
