"""Milliseconds per jitted update for every agent, at the paper and the cpu configuration.

    XLA_FLAGS=--xla_cpu_multi_thread_eigen=true python benchmarks/agent_update_speed.py
    … [--profile paper|cpu] [--agents rsac,rsac_aug_aux] [--repeats 5]

Paper: 32 episodes × 200 steps, FxyR4 (|G| = 8), LSTM 128, all copies.  cpu: the shipped `cpu`
profile's agent parameters (symrl/profiles.py).  Compile time is reported
separately from the steady-state time (median of `repeats` calls after one warm-up).
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import jax
import numpy as np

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


def time_agent(name: str, profile: str, repeats: int) -> tuple[float, float, float]:
    """(compile seconds, median seconds per update, GFLOP per update from XLA's cost model)."""
    config_cls, factory = AGENTS[name]
    config = profile_config(config_cls, profile)
    spaces = peg_spaces()
    agent = factory(config, spaces)
    batch = random_batch(spaces, config.batch_size, config.seq_len)
    if name == "sac_obs":   # same number of transitions as the recurrent agents
        recurrent = profile_config(rsac.RSACConfig, profile)
        batch = random_batch(spaces, recurrent.batch_size, recurrent.seq_len)
    state = agent.init(jax.random.PRNGKey(0))
    t0 = time.perf_counter()
    compiled = agent.update.lower(state, batch).compile()
    compile_s = time.perf_counter() - t0
    cost = compiled.cost_analysis()
    cost = cost[0] if isinstance(cost, (list, tuple)) else cost
    gflop = float(cost.get("flops", float("nan"))) / 1e9
    state, metrics = compiled(state, batch)
    jax.block_until_ready(metrics)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        state, metrics = compiled(state, batch)
        jax.block_until_ready(metrics)
        times.append(time.perf_counter() - t0)
    return compile_s, float(np.median(times)), gflop


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", choices=[*PROFILES, "all"], default="all")
    parser.add_argument("--agents", default=",".join(AGENTS))
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    profiles = list(PROFILES) if args.profile == "all" else [args.profile]
    print(f"jax {jax.__version__}, devices {jax.devices()}")
    print("| profile | agent | compile s | ms / update | GFLOP / update | GFLOP/s |")
    print("|---|---|---|---|---|---|")
    for profile in profiles:
        for name in args.agents.split(","):
            compile_s, step_s, gflop = time_agent(name, profile, args.repeats)
            print(f"| {profile} | {name} | {compile_s:.1f} | {step_s * 1e3:.1f} | {gflop:.1f} | "
                  f"{gflop / step_s:.0f} |", flush=True)


if __name__ == "__main__":
    main()
