"""How far a search that reads only what the robot reads gets on the hidden hole (issue 48).

The searcher (tasks/peg_in_hole/searcher.py) sees the 9-D observation and its own actions,
never the true hole. Each strategy's grid is run on the square (seeds 1000 on); each
strategy's best is then scored on fresh episodes of every shape (seeds 9000 on, which no
version of the searcher was tuned on), beside the best memoryless controller of
benchmarks/results/pomdp.md's grid (chosen there on seeds 1000 on), rerun on the same seeds.

The best is the one with the highest mean return, the task's own objective: an insertion is
worth 1 and every step at `force_threshold_n` (25 N) or more costs 0.1, so a search that
inserts often by pressing hard can still be worth less than none (its demonstrations then teach
an agent to keep off the plate). Each grid tries its presses as positions (`press_n` none) and
force-limited to 30 % and 60 % of that threshold.

    python benchmarks/hidden_search.py grid -n 40
    python benchmarks/hidden_search.py all -n 100 --select 40 --out benchmarks/results/hidden_search.md \
        --csv benchmarks/results/hidden_search.csv

With `--csv`, every strategy's best and the memoryless controller on the square's fresh
episodes are written as a reference CSV for `square_FxyR4_hidden` (the same task), which
`symrl plot --reference` draws beside the agents' learning curves.
"""

from __future__ import annotations

import argparse
import datetime
import itertools
import platform
import sys
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

import report
from memoryless_controller import Controller

from symrl.episodes import rollout
from symrl.tasks.peg_in_hole import PegInHoleConfig, make_task
from symrl.tasks.peg_in_hole.searcher import FORCE_LIMIT_SHARE, EnvSearcher, SearchParams

SHAPES = ("square", "round", "hexagon", "triangle", "pentagon")
# presses as positions, and limited to the force-limited searcher's share of the task's
# penalty threshold and to twice that (7.5 and 15 N of 25)
_THRESHOLD_N = PegInHoleConfig(part="square").force_threshold_n
FORCE_LIMIT_N = (None, FORCE_LIMIT_SHARE * _THRESHOLD_N, 2 * FORCE_LIMIT_SHARE * _THRESHOLD_N)
GRIDS = {
    "lattice": {"spacing_m": (0.009, 0.012, 0.015, 0.018), "press_m": (0.04,),
                "press_n": FORCE_LIMIT_N},
    "spiral": {"spacing_m": (0.004, 0.008), "speed": (0.6,), "press_m": (0.03,),
               "press_n": FORCE_LIMIT_N},
    "edge": {"spacing_m": (0.012, 0.015), "edge_m": (0.0005, 0.0013), "press_m": (0.04,),
             "press_n": FORCE_LIMIT_N},
}
# benchmarks/results/pomdp.md, "hidden: the best memoryless controller of a grid": the gain,
# tolerance and descent chosen per shape on 20 episodes of its 27-controller grid.
MEMORYLESS = {"square": Controller(0.7, 0.002, -0.5), "round": Controller(0.7, 0.008, -0.25),
              "hexagon": Controller(0.2, 0.002, -0.5), "triangle": Controller(0.7, 0.004, -0.25),
              "pentagon": Controller(0.2, 0.002, -0.25)}
SELECT_SEED, SCORE_SEED = 1000, 9000
REFERENCE_SPEC = {"square": "square_FxyR4_hidden"}   # the shapes a shipped spec runs hidden
TITLE = "A search that reads only what the robot reads, on the hidden hole"
Policy = Callable[[object], np.ndarray]


@dataclass(frozen=True)
class Score:
    """Successes of n episodes, every episode's length (200 where it failed) and return."""

    successes: int
    lengths: tuple[int, ...]
    success_lengths: tuple[int, ...]
    returns: tuple[float, ...]

    @property
    def n(self) -> int:
        return len(self.lengths)

    @property
    def mean_return(self) -> float:
        return float(np.mean(self.returns))

    def success_values(self) -> list[float]:
        """Each episode's success as 1 or 0: a reference row's mean and std over episodes."""
        return [1.0] * self.successes + [0.0] * (self.n - self.successes)

    def cell(self) -> str:
        ok = self.success_lengths
        mean_ok = f"{np.mean(ok):.1f} ± {np.std(ok):.1f}" if ok else "–"
        return (f"{self.successes}/{self.n} ({100 * self.successes / self.n:.0f} %), "
                f"{np.mean(self.lengths):.1f}; {mean_ok}; return {self.mean_return:.2f}")


def config_for(shape: str, hole_error_m: float = 0.03) -> PegInHoleConfig:
    return PegInHoleConfig(part=shape, hidden_state=True, hole_error_m=hole_error_m)


def searcher_params(shape: str, **choices) -> SearchParams:
    """The search `choices` on the shape's hidden task, told what its robot and spec say."""
    return make_task(config_for(shape)).searcher_params(**choices)


def episodes(config: PegInHoleConfig, make_policy: Callable[[], Policy], n: int, seed0: int) -> Score:
    """n episodes of a fresh `make_policy()` each, driven as `symrl demos` drives a demonstrator
    (policy(env) -> action, through symrl.episodes.rollout), and counted by its success rule."""
    task, lengths, ok, returns = make_task(config), [], [], []
    for seed in range(seed0, seed0 + n):
        env, policy = task.make_env(seed), make_policy()
        recording = rollout(env, lambda obs, prev: policy(env))
        lengths.append(recording.length)
        returns.append(float(recording.rewards.sum()))
        if recording.success:
            ok.append(recording.length)
    return Score(len(ok), tuple(lengths), tuple(ok), tuple(returns))


def search(config: PegInHoleConfig, params: SearchParams, n: int, seed0: int) -> Score:
    return episodes(config, lambda: EnvSearcher(params), n, seed0)


def memoryless(config: PegInHoleConfig, controller: Controller, n: int, seed0: int) -> Score:
    return episodes(config, lambda: lambda env: controller(env.task.last_observation), n, seed0)


def grid(strategy: str, n: int) -> tuple[list[str], SearchParams]:
    """The strategy's grid on n episodes of the square; its rows and the parameters of the
    highest mean return."""
    keys = list(GRIDS[strategy])
    rows = [f"| {' | '.join(keys)} | success, mean length; successes' length; return |",
            "|" + "---:|" * len(keys) + "---|"]
    best, best_score = None, -np.inf
    for values in itertools.product(*GRIDS[strategy].values()):
        params = searcher_params("square", strategy=strategy, **dict(zip(keys, values)))
        score = search(config_for("square"), params, n, SELECT_SEED)
        rows.append(f"| {' | '.join(_shown(v) for v in values)} | {score.cell()} |")
        print(strategy, rows[-1], flush=True)
        if score.mean_return > best_score:
            best, best_score = params, score.mean_return
    return rows, best


def _shown(value: float | None) -> str:
    return "none" if value is None else f"{value:g}"


def label(params: SearchParams) -> str:
    choices = ", ".join(f"{k} {_shown(getattr(params, k))}" for k in GRIDS[params.strategy])
    return f"{params.strategy} ({choices})"


def shapes_table(best: list[SearchParams], n: int
                 ) -> tuple[list[str], list[tuple[str, str, str, list[float]]]]:
    """The table's rows, and its cells on the shapes of REFERENCE_SPEC as reference rows."""
    rows = [f"| demonstrator | {' | '.join(SHAPES)} |", "|---|" + "---|" * len(SHAPES)]
    references = []

    def add(name: str, scores: list[Score]) -> None:
        rows.append(f"| {name} | {' | '.join(score.cell() for score in scores)} |")
        print(rows[-1], flush=True)
        references.extend((REFERENCE_SPEC[shape], name, "success_rate", score.success_values())
                          for shape, score in zip(SHAPES, scores) if shape in REFERENCE_SPEC)

    for params in best:
        choices = {key: getattr(params, key) for key in ("strategy", *GRIDS[params.strategy])}
        add(label(params), [search(config_for(shape), searcher_params(shape, **choices), n,
                                   SCORE_SEED) for shape in SHAPES])
    add("best memoryless controller (pomdp.md's choice per shape)",
        [memoryless(config_for(shape), MEMORYLESS[shape], n, SCORE_SEED) for shape in SHAPES])
    return rows, references


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("what", choices=("grid", "all"))
    parser.add_argument("-n", type=int, default=100, help="episodes per shape for the best of each grid")
    parser.add_argument("--select", type=int, default=40, help="episodes per grid point (square)")
    parser.add_argument("--out", default=None)
    parser.add_argument("--csv", default=None, help="with all: the reference CSV to write")
    args = parser.parse_args()
    t0 = time.perf_counter()
    lines = [f"Command: `python benchmarks/hidden_search.py {' '.join(sys.argv[1:])}`  ",
             f"Machine: {report.cpu_model()}, {platform.system()}, Python {platform.python_version()}, "
             f"{datetime.date.today().isoformat()}, one process", ""]
    best = []
    for strategy in GRIDS:
        rows, params = grid(strategy, args.select if args.what == "all" else args.n)
        best.append(params)
        lines += [f"### {strategy}: the grid on the square, {args.select if args.what == 'all' else args.n} "
                  f"episodes (seeds {SELECT_SEED} on)", "", *rows, ""]
    if args.what == "all":
        table, references = shapes_table(best, args.n)
        lines += [f"### Each strategy's best on every shape, {args.n} fresh episodes (seeds {SCORE_SEED} on)",
                  "", "Each cell: successes, mean episode length (200 where it failed); the "
                  "successful episodes' mean length ± std; the mean return.", "",
                  *table, ""]
        if args.csv:
            report.write_references(args.csv, references)
    lines.append(f"Wall time {time.perf_counter() - t0:.0f} s.")
    print("\n".join(lines))
    if args.out:   # earlier sittings stay below, each under its own heading
        report.add_section(args.out, TITLE, f"{datetime.date.today().isoformat()}: each "
                           "strategy's best by mean return, presses as positions and force-limited",
                           lines)


if __name__ == "__main__":
    main()
