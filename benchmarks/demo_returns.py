"""What the demonstrations a run trains on are worth under the task's own reward.

    python benchmarks/demo_returns.py SPEC [SPEC ...] --runs-root RUNS [--profile cpu] [--set K=V]

Phase 1 learns a critic from the demonstrations' rewards. A demonstrator that succeeds by
earning the force penalty on most of its steps gives demonstrations worth less than doing
nothing, and then teaches an agent to keep off the plate rather than to search
(docs/results/hidden/README.md). Reads the demonstrations a run of each SPEC under RUNS uses
(the same selection and cache as training, recording them if missing) and prints, per spec,
their mean length, mean return ± std, the steps penalised per demonstration and the share whose
return is at most 0.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from symrl.demo_cache import demos_for_run
from symrl.spec import build_task, load_spec


def row(spec_name: str, runs_root: str, profile: str | None, overrides: list[str]) -> str:
    """The markdown row of one spec's demonstrations."""
    spec = load_spec(spec_name, overrides, profile=profile)
    task = build_task(spec)
    demos = demos_for_run(task, spec, "pomdp", Path(runs_root))
    returns = np.array([float(ep.rewards.sum()) for ep in demos])
    penalised = [int(np.sum(ep.rewards < 0.0) + np.sum((ep.rewards > 0.0) & (ep.rewards < 1.0)))
                 for ep in demos]
    demonstrator = getattr(spec.task.params, "demonstrator", "–")
    return (f"| {spec.name} | {demonstrator} | {len(demos)} | "
            f"{np.mean([len(ep.rewards) for ep in demos]):.1f} | "
            f"{returns.mean():.2f} ± {returns.std():.2f} | {np.mean(penalised):.1f} | "
            f"{np.mean(returns <= 0.0):.0%} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("specs", nargs="+")
    parser.add_argument("--runs-root", required=True)
    parser.add_argument("--profile")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args()
    print("| spec | demonstrator | demonstrations | mean length | return | penalised steps "
          "| return ≤ 0 |\n|---|---|---:|---:|---:|---:|---:|")
    for name in args.specs:
        print(row(name, args.runs_root, args.profile, args.set), flush=True)


if __name__ == "__main__":
    main()
