"""What the benchmark reports share: naming the CPU they ran on, and writing the table out."""

from __future__ import annotations

import platform
from pathlib import Path


def cpu_model() -> str:
    """The CPU's model name (Linux), else what `platform` knows."""
    try:
        with open("/proc/cpuinfo") as info:
            names = [line.split(":", 1)[1].strip() for line in info if line.startswith("model name")]
    except OSError:
        names = []
    return names[0] if names else (platform.processor() or platform.machine())


def write(path: str | Path | None, lines: list[str]) -> None:
    """Write the report's lines to `path` (nothing when None) and say where."""
    if path:
        Path(path).write_text("\n".join(lines) + "\n")
        print(path)
