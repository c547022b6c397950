"""How large each observation field is over a run's demonstrations, as the agent sees it.

    python benchmarks/demo_field_stats.py SPEC --runs-root RUNS [--profile cpu]

A field that is near zero on most steps carries little, and so does a wrong declaration of it:
this measured why declaring the torque as a polar vector costs the square nothing
(docs/results/torque_polar/README.md).  Reads the demonstrations a run of SPEC under RUNS
uses (the same selection as training), and prints, per field, percentiles of its norm.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from symrl.demo_cache import demos_for_run
from symrl.spec import build_task, load_spec

PERCENTILES = (50, 90, 99, 100)


def field_norms(spec_name: str, runs_root: str, profile: str | None) -> tuple[int, dict[str, np.ndarray]]:
    """(number of steps, field name → the field's norm on every demonstration step)."""
    spec = load_spec(spec_name, profile=profile)
    task = build_task(spec)
    obs = np.concatenate([ep.obs for ep in demos_for_run(task, spec, "pomdp", Path(runs_root))])
    return len(obs), {name: np.linalg.norm(obs[:, sl], axis=1)
                      for name, sl in task.obs_layout.slices().items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("spec")
    parser.add_argument("--runs-root", required=True)
    parser.add_argument("--profile")
    args = parser.parse_args()
    steps, norms = field_norms(args.spec, args.runs_root, args.profile)
    print(f"{steps} observations of the demonstrations of {args.spec} under {args.runs_root}\n")
    print("| field | " + " | ".join(f"{q}th percentile of its norm" if q < 100 else "max"
                                    for q in PERCENTILES) + " |")
    print("|---|" + "---:|" * len(PERCENTILES))
    for name, values in norms.items():
        print(f"| {name} | " + " | ".join(f"{np.percentile(values, q):.4f}" for q in PERCENTILES) + " |")


if __name__ == "__main__":
    main()
