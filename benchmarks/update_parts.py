"""Where one recurrent update's time goes: its parts jitted and timed alone, beside the whole.

    XLA_FLAGS=--xla_cpu_multi_thread_eigen=false python benchmarks/update_parts.py \
        [--profile cpu|paper] [--agents rsac,rsac_aug_aux] [--repeats 10]

Parts, on the update's own batch (with augmentation: its K copies stacked, as the update sees
them): one history encoder forward (the LSTM over every step, as for the target critic),
forward and backward (as for the actor and the critic), the twin Q heads forward and backward
on every step's encoding, the Adam step of actor and critic together, and the augmentation
(ρ applied to observations and actions).  The whole update runs the encoder forward 3 times
and forward-backward twice, the Q heads 3 times; the parts do not add up to the whole exactly,
since XLA fuses across them.  Run it on a quiet core: every number is a median of `repeats`.
"""

from __future__ import annotations

import argparse
import time
from typing import Callable

import jax
import jax.numpy as jnp
import numpy as np
import optax

import agent_update_speed as aus
import report
from symrl.machine.cores import pin_to_one_core
from symrl.machine.hugepages import reexec_with_huge_pages
from symrl.agents import sac_losses as L


def median_ms(fn: Callable, *args, repeats: int) -> float:
    jax.block_until_ready(fn(*args))
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        jax.block_until_ready(fn(*args))
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times))


def parts(name: str, profile: str, repeats: int) -> dict[str, float]:
    config_cls, factory = aus.AGENTS[name]
    config = aus.profile_config(config_cls, profile)
    spaces = aus.peg_spaces()
    agent = factory(config, spaces)
    nets, copies = agent.nets, agent.copies
    state = agent.init(jax.random.PRNGKey(0))
    batch = aus.random_batch(spaces, config.batch_size, config.seq_len)
    elements = L.sample_elements(jax.random.PRNGKey(1), agent.rho_obs.shape[0], copies)
    augment = jax.jit(lambda b: L.augment(b, agent.rho_obs[elements], agent.rho_act[elements]))
    if copies > 1:
        batch = augment(batch)
    obs = jnp.asarray(batch.obs)
    prev = jnp.concatenate([jnp.zeros_like(batch.actions[:, :1]), batch.actions], 1)
    actor, critic = state["actor"], state["critic"]
    encode = jax.jit(lambda p: nets.critic_encode(p, obs, prev, None)[0])
    encode_grad = jax.jit(jax.grad(lambda p: jnp.sum(nets.critic_encode(p, obs, prev, None)[0])))
    z = encode(critic)
    heads_grad = jax.jit(jax.grad(lambda p: sum(jnp.sum(q) for q in nets.critic_q(
        p, z[:, :-1], obs[:, :-1], batch.actions))))
    opt = optax.adam(3e-4)
    params = (actor, critic)
    opt_state = opt.init(params)
    adam = jax.jit(lambda g, s, p: optax.apply_updates(p, opt.update(g, s, p)[0]))
    grads = jax.tree_util.tree_map(jnp.ones_like, params)
    whole = aus.compiled_update(name, profile)[2]
    out = {"whole update": median_ms(whole, repeats=repeats),
           "encoder forward": median_ms(encode, critic, repeats=repeats),
           "encoder forward + backward": median_ms(encode_grad, critic, repeats=repeats),
           "Q heads forward + backward": median_ms(heads_grad, critic, repeats=repeats),
           "Adam step (actor and critic)": median_ms(adam, grads, opt_state, params, repeats=repeats)}
    if copies > 1:
        out["augmentation"] = median_ms(augment, aus.random_batch(spaces, config.batch_size,
                                                                  config.seq_len), repeats=repeats)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", choices=("cpu", "paper"), default="cpu")
    parser.add_argument("--agents", default="rsac,rsac_aug_aux")
    parser.add_argument("--repeats", type=int, default=10)
    args = parser.parse_args()
    reexec_with_huge_pages()   # as `symrl run` does; SYMRL_HUGE_PAGES=0 measures without
    core = pin_to_one_core()
    print(f"{report.cpu_model()}; jax {jax.__version__}; profile {args.profile}; CPU {core} alone")
    print("| agent | part | ms | share of the whole update |\n|---|---|---:|---:|")
    for name in args.agents.split(","):
        timed = parts(name, args.profile, args.repeats)
        for part, ms in timed.items():
            print(f"| {name} | {part} | {ms:.2f} | {ms / timed['whole update']:.0%} |", flush=True)


if __name__ == "__main__":
    main()
