"""Milliseconds per jitted update for every agent, at the paper and the cpu configuration.

    python benchmarks/agent_update_speed.py [--all-cores]
    … [--profile paper|cpu] [--agents rsac,rsac_aug_aux] [--repeats 5] [--interleave ROUNDS]
    … [--seeds 1,2,4]   (with --interleave: the update vmapped over that many seeds)

Paper: 32 episodes × 200 steps, FxyR4 (|G| = 8), LSTM 128, all copies.  cpu: the shipped `cpu`
profile's agent parameters (symrl/profiles.py).  Compile time is reported
separately from the steady-state time (median of `repeats` calls after one warm-up).  The
process stays on one CPU unless --all-cores: XLA's flags alone do not keep it there.
--interleave compiles every agent first and then alternates them, `repeats` updates each per
round: a change in the machine's load then hits every agent alike, so their ratio is reliable.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from typing import Callable

import jax
import numpy as np
import report
from symrl.machine.cores import pin_to_one_core
from symrl.machine.hugepages import reexec_with_huge_pages

from symrl import profiles as symrl_profiles
from symrl.api import Batch, Spaces
from symrl.groups import load_group
from symrl.agents import rsac, rsac_equi, sac
from symrl.reps import Layout

# the agent parameters of symrl's own profiles (the paper's are the agents' defaults)
PROFILES = {name: {key.removeprefix("agent.params."): value for key, value in overrides.items()
                   if key.startswith("agent.params.")}
            for name, overrides in symrl_profiles.PROFILES.items() if name in ("paper", "cpu")}
# imported directly (not via the registry) so the benchmark needs no task plugin
AGENTS = {"sac_obs": (sac.SACConfig, sac.make_sac), "rsac": (rsac.RSACConfig, rsac.make_rsac),
          "rsac_aug": (rsac.RSACAugConfig, rsac.make_rsac),
          "rsac_aux": (rsac.RSACAuxConfig, rsac.make_rsac),
          "rsac_aug_aux": (rsac.RSACAugAuxConfig, rsac.make_rsac),
          "rsac_equi": (rsac_equi.RSACEquiConfig, rsac_equi.make_rsac_equi)}
OBS = Layout.of([("tip", "vector", 3), ("force", "vector", 3), ("torque", "pseudovector", 3)])
ACT = Layout.of([("delta", "vector", 3)])


def peg_spaces(group: str = "FxyR4") -> Spaces:
    return Spaces.build(OBS, ACT, load_group(group))


def random_batch(spaces: Spaces, batch: int, steps: int, seed: int = 0) -> Batch:
    rng = np.random.default_rng(seed)
    f32 = lambda x: np.asarray(x, np.float32)
    return Batch(f32(rng.normal(size=(batch, steps + 1, spaces.obs_dim))),
                 f32(rng.uniform(-1, 1, (batch, steps, spaces.action_dim))),
                 f32(rng.random((batch, steps)) < 0.01), np.ones((batch, steps), np.float32),
                 np.ones((batch, steps), np.float32))


def profile_config(config_cls: type, profile: str):
    """The agent's config with the profile's parameters that it has."""
    fields = {f.name for f in dataclasses.fields(config_cls)}
    return config_cls(**{k: v for k, v in PROFILES[profile].items() if k in fields})


def compiled_update(name: str, profile: str, seeds: int = 1) -> tuple[float, float, Callable[[], None]]:
    """(compile seconds, GFLOP per update from XLA's cost model, a call that makes one update
    and waits for it), after one warm-up update.  With `seeds` > 1 the update is vmapped over
    that many independent agents (one process training several seeds at once)."""
    config_cls, factory = AGENTS[name]
    config = profile_config(config_cls, profile)
    spaces = peg_spaces()
    agent = factory(config, spaces)
    shape = (config.batch_size, config.seq_len)
    if name == "sac_obs":   # same number of transitions as the recurrent agents
        recurrent = profile_config(rsac.RSACConfig, profile)
        shape = (recurrent.batch_size, recurrent.seq_len)
    state = agent.init(jax.random.PRNGKey(0))
    batch = random_batch(spaces, *shape)
    step = agent.update
    if seeds > 1:
        state = jax.vmap(agent.init)(jax.random.split(jax.random.PRNGKey(0), seeds))
        batch = jax.tree_util.tree_map(lambda *xs: np.stack(xs), batch, *[
            random_batch(spaces, *shape, seed=k) for k in range(1, seeds)])
        step = jax.jit(jax.vmap(agent.update))
    t0 = time.perf_counter()
    compiled = step.lower(state, batch).compile()
    compile_s = time.perf_counter() - t0
    cost = compiled.cost_analysis()
    cost = cost[0] if isinstance(cost, (list, tuple)) else cost
    gflop = float(cost.get("flops", float("nan"))) / 1e9

    def update() -> None:
        nonlocal state
        state, metrics = compiled(state, batch)
        jax.block_until_ready(metrics)
    update()
    return compile_s, gflop, update


def seconds_per_update(update: Callable[[], None], repeats: int) -> list[float]:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        update()
        times.append(time.perf_counter() - t0)
    return times


def time_agent(name: str, profile: str, repeats: int) -> tuple[float, float, float]:
    """(compile seconds, median seconds per update, GFLOP per update)."""
    compile_s, gflop, update = compiled_update(name, profile)
    return compile_s, float(np.median(seconds_per_update(update, repeats))), gflop


def interleaved(names: list[str], profile: str, repeats: int, rounds: int,
                seeds: tuple[int, ...] = (1,)) -> dict[str, list[float]]:
    """Per agent (and number of vmapped seeds), the mean seconds per update of each round; they
    alternate every round."""
    updates = {label(name, k): compiled_update(name, profile, k)[2] for name in names for k in seeds}
    out: dict[str, list[float]] = {key: [] for key in updates}
    for _ in range(rounds):
        for name, update in updates.items():
            out[name].append(float(np.mean(seconds_per_update(update, repeats))))
    return out


def label(name: str, seeds: int) -> str:
    return name if seeds == 1 else f"{name} ×{seeds} seeds"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", choices=[*PROFILES, "all"], default="all")
    parser.add_argument("--agents", default=",".join(AGENTS))
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--interleave", type=int, metavar="ROUNDS",
                        help="alternate the agents for ROUNDS rounds (one profile)")
    parser.add_argument("--all-cores", action="store_true", help="let XLA run ops on every CPU "
                        "(by default the process stays on one: symrl/machine/cores.py)")
    parser.add_argument("--seeds", default="1", help="with --interleave: numbers of seeds to vmap "
                        "one update over, e.g. 1,2,4 (does one process for several seeds pay?)")
    args = parser.parse_args()
    reexec_with_huge_pages()   # as `symrl run` does; SYMRL_HUGE_PAGES=0 measures without
    cores = "every CPU" if args.all_cores else f"CPU {pin_to_one_core()} alone"
    profiles = list(PROFILES) if args.profile == "all" else [args.profile]
    print(f"{report.cpu_model()}; jax {jax.__version__}, devices {jax.devices()}, {cores}")
    if args.interleave:
        names = args.agents.split(",")
        seeds = tuple(int(k) for k in args.seeds.split(","))
        rounds = interleaved(names, profiles[0], args.repeats, args.interleave, seeds)
        first = np.array(next(iter(rounds.values())))
        print(f"| profile | agent | median ms / update ({args.interleave} rounds) | IQR ms | "
              f"median of per-round ratios to {next(iter(rounds))} |\n|---|---|---:|---:|---:|")
        for name, times in rounds.items():
            ms = 1e3 * np.array(times)
            print(f"| {profiles[0]} | {name} | {np.median(ms):.1f} | {np.percentile(ms, 25):.1f}–"
                  f"{np.percentile(ms, 75):.1f} | {np.median(np.array(times) / first):.3f} |")
        return
    print("| profile | agent | compile s | ms / update | GFLOP / update | GFLOP/s |")
    print("|---|---|---|---|---|---|")
    for profile in profiles:
        for name in args.agents.split(","):
            compile_s, step_s, gflop = time_agent(name, profile, args.repeats)
            print(f"| {profile} | {name} | {compile_s:.1f} | {step_s * 1e3:.1f} | {gflop:.1f} | "
                  f"{gflop / step_s:.0f} |", flush=True)


if __name__ == "__main__":
    main()
