"""The best memoryless controller of cart-pole from positions: what an agent without memory can do.

The agent of `specs/cartpole_{balance,swingup}_Z2.yaml` sees the cart's position x, cos θ and
sin θ, never a velocity.  A memoryless controller maps that one observation to a force.  The
grid holds the mirror-equivariant ones of a simple family, odd in (x, sin θ) as the Z2 symmetry
requires:

    a = clip(k_x · x + k_s · sin θ + k_cs · cos θ · sin θ, -1, 1)

Each controller is scored on `-n` episodes (seeds 1000 on); the best is then scored on `--fresh`
other episodes (seeds 5000 on), since the best of many is biased upwards.  The return is
dm_control's smooth reward summed over the spec's 250 control steps (at most 250).

    python benchmarks/cartpole_memoryless.py -n 3 --fresh 20 \
        --out benchmarks/results/cartpole_memoryless.md

It also writes the best controller's and zero force's fresh scores as a reference CSV
(`--csv`), which `symrl plot --reference` and `symrl table --by ... --reference` draw beside
the agents.
"""

from __future__ import annotations

import argparse
import datetime
import itertools
import platform
import time

import numpy as np
import report

from symrl.episodes import rollout
from symrl.spec import build_task, load_spec

SPECS = ("cartpole_balance_Z2", "cartpole_swingup_Z2")
GRID = {"k_x": (-10.0, -3.0, -1.0, -0.3, 0.0, 0.3, 1.0, 3.0, 10.0),
        "k_s": (-16.0, -8.0, -4.0, -2.0, 0.0, 2.0, 4.0, 8.0, 16.0),
        "k_cs": (-32.0, -16.0, -8.0, -2.0, 0.0, 2.0, 8.0, 16.0, 32.0)}


def act(gains: tuple[float, float, float], observation: np.ndarray) -> np.ndarray:
    """The controller's force for one observation (x, cos θ, sin θ)."""
    x, cos, sin = observation
    k_x, k_s, k_cs = gains
    return np.clip([k_x * x + k_s * sin + k_cs * cos * sin], -1.0, 1.0)


def on_edge(gains: tuple[float, ...]) -> str:
    """The gains that sit on the grid's edge, where a wider grid might score higher."""
    edge = [f"{name} = {g:g}" for (name, values), g in zip(GRID.items(), gains)
            if g in (min(values), max(values))]
    return ", ".join(edge) or "none"


def mean_return(task, gains: tuple[float, float, float], n: int, seed0: int) -> float:
    """The mean undiscounted return over n episodes, seeds seed0 on."""
    returns = [rollout(task.make_env(seed), lambda obs, prev: act(gains, obs)).ret
               for seed in range(seed0, seed0 + n)]
    return sum(returns) / n


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("-n", type=int, default=3, help="episodes per controller of the grid")
    p.add_argument("--fresh", type=int, default=20, help="episodes to score the best on")
    p.add_argument("--out", default="benchmarks/results/cartpole_memoryless.md")
    p.add_argument("--csv", default="benchmarks/results/cartpole_memoryless.csv",
                   help="the reference CSV that symrl plot and table read")
    args = p.parse_args()
    t0 = time.perf_counter()
    size = int(np.prod([len(v) for v in GRID.values()]))
    lines = ["# Cart-pole from positions: the best memoryless controller of a grid", "",
             f"Measured {datetime.date.today()} on {platform.machine()} ({report.cpu_model()}), with "
             f"`python benchmarks/cartpole_memoryless.py -n {args.n} --fresh {args.fresh}`. The grid "
             f"(the module's docstring): k_x ∈ {GRID['k_x']}, k_s ∈ {GRID['k_s']}, k_cs ∈ "
             f"{GRID['k_cs']}, {size} controllers, each on {args.n} episodes (seeds 1000 on); the "
             f"best on {args.fresh} fresh episodes (seeds 5000 on). Return: the sum of dm_control's "
             "smooth reward over 250 control steps, at most 250.", "",
             "| spec | best (k_x, k_s, k_cs) | its return on the grid's episodes | on fresh episodes, "
             "mean ± std | zero force on fresh episodes | on the grid's edge |",
             "|---|---|---:|---:|---:|---|"]
    references: list[tuple[str, str, str, list[float]]] = []
    for name in SPECS:
        task = build_task(load_spec(name))
        scores = {g: mean_return(task, g, args.n, 1000) for g in itertools.product(*GRID.values())}
        best = max(scores, key=scores.get)
        fresh = [mean_return(task, best, 1, 5000 + i) for i in range(args.fresh)]
        idle = [mean_return(task, (0.0, 0.0, 0.0), 1, 5000 + i) for i in range(args.fresh)]
        lines.append(f"| {name} | {best} | {scores[best]:.1f} | {np.mean(fresh):.1f} ± "
                     f"{np.std(fresh):.1f} | {np.mean(idle):.1f} | {on_edge(best)} |")
        print(lines[-1], flush=True)
        references += [(name, f"memoryless controller, best of {size}", "mean_return", fresh),
                       (name, "zero force", "mean_return", idle)]
    lines += ["", f"Wall time {time.perf_counter() - t0:.0f} s."]
    report.write(args.out, lines)
    report.write_references(args.csv, references)


if __name__ == "__main__":
    main()
