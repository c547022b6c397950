"""Reference controllers beside the agents: a scripted or memoryless baseline measured by a
benchmark, read from its CSV so that a table or figure shows it next to the learning curves.

A reference CSV has one row per (spec, controller, metric): the spec's file stem, the
controller's name, the metric (a column of a run's metrics), the mean and std over its episodes,
and how many episodes.  A benchmark writes it; `symrl plot --reference` and
`symrl table --by ... --reference` read it.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import NamedTuple, Sequence

from symrl.errors import DataError

FIELDS = ("spec", "controller", "metric", "mean", "std", "episodes")


class Reference(NamedTuple):
    spec: str
    controller: str
    metric: str
    mean: float
    std: float
    episodes: int

    def label(self) -> str:
        """How a legend or a table row names it."""
        return f"{self.controller} ({self.episodes} episodes)"


def _number(path: Path, line: int, field: str, text: str, kind: type) -> float | int:
    try:
        value = kind(text)
    except ValueError:
        raise DataError(f"{path}: line {line}, field {field}: expected a {kind.__name__}, "
                        f"got {text!r}") from None
    if not math.isfinite(value) or (field != "mean" and value < 0):
        raise DataError(f"{path}: line {line}, field {field}: expected a finite"
                        f"{'' if field == 'mean' else ' non-negative'} number, got {text!r}")
    return value


def read(path: Path) -> list[Reference]:
    """The rows of one reference CSV; a missing file, column or bad number is a one-line error."""
    if not path.is_file():
        raise DataError(f"{path}: no such reference CSV")
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        missing = [k for k in FIELDS if k not in (reader.fieldnames or ())]
        if missing:
            raise DataError(f"{path}: missing column(s) {', '.join(missing)}; expected "
                            f"{','.join(FIELDS)}")
        rows = [Reference(r["spec"], r["controller"], r["metric"],
                          _number(path, i, "mean", r["mean"], float),
                          _number(path, i, "std", r["std"], float),
                          _number(path, i, "episodes", r["episodes"], int))
                for i, r in enumerate(reader, start=2)]
    if not rows:
        raise DataError(f"{path}: no rows")
    return rows


def matching(paths: Sequence[Path], specs: set[str], metric: str) -> list[Reference]:
    """The rows of every file in `paths` for one of `specs` and `metric`.  A file with no such
    row is an error: a reference the user named would otherwise be left out unseen."""
    out = []
    for path in paths:
        rows = [r for r in read(path) if r.spec in specs and r.metric == metric]
        if not rows:
            raise DataError(f"{path}: no row for metric {metric} and spec "
                            f"{' or '.join(sorted(specs))}")
        out += rows
    return out
