"""What the benchmark reports share: naming the CPU they ran on, and writing the table out."""

from __future__ import annotations

import platform
from pathlib import Path


VECTOR_EXTENSIONS = (("avx2", "AVX2"), ("avx512f", "AVX-512"), ("amx_tile", "AMX"))


def cpu_model() -> str:
    """The CPU's model name and its vector extensions (Linux), else what `platform` knows: a
    speed ratio belongs to one machine, and XLA's kernels differ between AVX2 and AVX-512."""
    try:
        with open("/proc/cpuinfo") as info:
            lines = info.read().splitlines()
    except OSError:
        lines = []
    names = [line.split(":", 1)[1].strip() for line in lines if line.startswith("model name")]
    flags = next((set(line.split(":", 1)[1].split()) for line in lines if line.startswith("flags")), set())
    if not names:
        return platform.processor() or platform.machine()
    extensions = [label for flag, label in VECTOR_EXTENSIONS if flag in flags]
    return f"{names[0]} ({', '.join(extensions) or 'no AVX2'})"


def write(path: str | Path | None, lines: list[str]) -> None:
    """Write the report's lines to `path` (nothing when None) and say where."""
    if path:
        Path(path).write_text("\n".join(lines) + "\n")
        print(path)
