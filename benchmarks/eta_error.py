"""How far off a run's own estimate of its wall time was: the estimate it printed after its
first updates (metrics.csv's `estimated_wall_time_s`) against the wall time it took.

    python benchmarks/eta_error.py docs/results/solid/square
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path


def estimate_and_actual(path: Path) -> tuple[float, float] | None:
    """(estimated, actual) wall seconds of the run whose metrics are at `path`, or None when it
    predates the estimate (or never made one)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    estimated = [float(r["estimated_wall_time_s"]) for r in rows if r.get("estimated_wall_time_s")]
    if not estimated or estimated[-1] <= 0:
        return None
    return estimated[-1], float(rows[-1]["wall_time_s"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path)
    args = parser.parse_args()
    rows, errors = ["| run | estimated | took | error |", "|---|---:|---:|---:|"], []
    for path in sorted(p for folder in args.folders for p in folder.glob("*.csv")):
        pair = estimate_and_actual(path)
        if pair is None:
            continue
        estimated, actual = pair
        errors.append((estimated - actual) / actual)
        rows.append(f"| {path.stem} | {estimated / 60:.1f} min | {actual / 60:.1f} min | "
                    f"{100 * errors[-1]:+.0f} % |")
    print("\n".join(rows))
    if errors:
        print(f"\n{len(errors)} runs: mean |error| {100 * sum(map(abs, errors)) / len(errors):.0f} %, "
              f"largest {100 * max(map(abs, errors)):.0f} %")


if __name__ == "__main__":
    main()
