"""What the benchmark reports share: naming the CPU they ran on, and writing the table out
(and a reference CSV, for `symrl plot --reference` and `symrl table --reference`)."""

from __future__ import annotations

import csv
import platform
from pathlib import Path
from typing import Sequence

import numpy as np

from symrl.references import FIELDS


VECTOR_EXTENSIONS = (("avx2", "AVX2"), ("avx512f", "AVX-512"), ("amx_tile", "AMX"))


def describe_cpu(cpuinfo: str) -> str | None:
    """`model name (extensions; family F model M)` from /proc/cpuinfo's text, None without a model
    name. VMs often show a bare "AMD EPYC": two that both read "AMD EPYC (AVX2)" ran symrl's update
    2.3× apart (benchmarks/results/update_vs_reference.md), and the family and model tell them apart."""
    fields: dict[str, str] = {}
    for line in cpuinfo.splitlines():
        key, sep, value = line.partition(":")
        if not sep:
            if fields:  # the first processor's block ends at its blank line
                break
            continue
        fields.setdefault(key.strip(), value.strip())
    if "model name" not in fields:
        return None
    flags = set(fields.get("flags", "").split())
    extensions = ", ".join(label for flag, label in VECTOR_EXTENSIONS if flag in flags) or "no AVX2"
    generation = (f"; family {fields['cpu family']} model {fields['model']}"
                  if "cpu family" in fields and "model" in fields else "")
    return f"{fields['model name']} ({extensions}{generation})"


def cpu_model() -> str:
    """This machine's CPU as describe_cpu names it (Linux), else what `platform` knows: a speed
    ratio belongs to one machine, and XLA's kernels differ between AVX2 and AVX-512."""
    try:
        with open("/proc/cpuinfo") as info:
            described = describe_cpu(info.read())
    except OSError:
        described = None
    return described or platform.processor() or platform.machine()


def add_section(path: str | Path, title: str, heading: str, lines: list[str]) -> None:
    """Put a new `## heading` section above the file's older ones (below its title and
    preamble) and say where: a results file that keeps every sitting loses none of them when
    the benchmark runs again.  A missing file starts with `# title`."""
    path = Path(path)
    old = path.read_text().splitlines() if path.exists() else [f"# {title}", ""]
    first = next((i for i, line in enumerate(old) if line.startswith("## ")), len(old))
    preamble = old[:first]
    while preamble and not preamble[-1].strip():
        preamble.pop()
    rest = old[first:]
    write(path, [*preamble, "", f"## {heading}", "", *lines, *([""] if rest else []), *rest])


def write(path: str | Path | None, lines: list[str]) -> None:
    """Write the report's lines to `path` (nothing when None) and say where."""
    if path:
        Path(path).write_text("\n".join(lines) + "\n")
        print(path)


def write_references(path: str | Path, rows: Sequence[tuple[str, str, str, Sequence[float]]]
                     ) -> None:
    """A reference CSV: each (spec, controller, metric, per-episode values) as mean, std and
    episodes, the baseline levels that symrl draws beside the agents."""
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(FIELDS)
        for spec, controller, metric, values in rows:
            out.writerow([spec, controller, metric, f"{np.mean(values):.3f}",
                          f"{np.std(values):.3f}", len(values)])
    print(path)
