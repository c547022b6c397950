"""Transparent huge pages for XLA's buffers, where the kernel only gives them on request.

XLA on the CPU allocates every update's buffers afresh with malloc, and glibc maps large blocks
with mmap and unmaps them on free.  So each update touches new pages, and with 4 KiB pages a
paper-profile RSAC update took 39,000 page faults and a quarter of its time in the kernel (AMD
EPYC, THP in `madvise` mode: benchmarks/results/update_parts.md).  glibc's tunable
`glibc.malloc.hugetlb=1` makes malloc ask for transparent huge pages (madvise), which removes
almost all of those faults.  A tunable is read when the process starts, so the command line
re-executes itself once with it set.  `SYMRL_HUGE_PAGES=0` keeps the process as it is.
"""

from __future__ import annotations

import os
import platform
import sys
from pathlib import Path

TUNABLE = "glibc.malloc.hugetlb=1"
THP_MODE = Path("/sys/kernel/mm/transparent_hugepage/enabled")


def thp_mode() -> str | None:
    """The kernel's THP mode (`always`, `madvise` or `never`), None where there is none."""
    try:
        text = THP_MODE.read_text()
    except OSError:
        return None
    return next((word[1:-1] for word in text.split() if word.startswith("[")), None)


def needs_reexec(environ: dict[str, str] | os._Environ = os.environ) -> bool:
    """Whether this process would gain from restarting with the tunable: glibc on Linux, THP
    on request only, the tunable not yet set and not turned off."""
    return (sys.platform == "linux" and platform.libc_ver()[0] == "glibc"
            and thp_mode() == "madvise" and environ.get("SYMRL_HUGE_PAGES", "1") != "0"
            and TUNABLE not in environ.get("GLIBC_TUNABLES", "").split(":"))


def tunables_with_huge_pages(current: str) -> str:
    """GLIBC_TUNABLES with the huge-page request added to what the user set."""
    return ":".join(part for part in (current, TUNABLE) if part)


def reexec_with_huge_pages() -> None:
    """Restart this Python process, same arguments, with malloc asking for huge pages (returns
    only when that is not needed).  Call it before anything has run: it replaces the process."""
    if not needs_reexec():
        return
    env = dict(os.environ, GLIBC_TUNABLES=tunables_with_huge_pages(os.environ.get("GLIBC_TUNABLES", "")))
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        os.execve(sys.executable, [sys.executable, *sys.orig_argv[1:]], env)
    except OSError:     # no interpreter path to restart (embedded Python): go on without
        return
