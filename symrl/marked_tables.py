"""Tables in markdown files that are written by the command beside them, not typed.

A marked table sits between two HTML comments, which markdown does not show:

    <!-- table: symrl table --seeds docs/results/hexagon -->
    | spec | agent | seed | ...
    <!-- /table -->

The lines between them are exactly what the command prints.  Its paths are relative to the
repository's root; `*`, `?` and `[...]` in them expand as a POSIX shell expands them (sorted), so
the command can be pasted into one.  `refresh` rewrites every marked table of a file from its
command, `stale` names the ones that differ from what their command prints now.
"""

from __future__ import annotations

import contextlib
import glob
import io
import re
import shlex
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from symrl.errors import DataError

OPEN = re.compile(r"<!-- table: (?P<command>.+?) -->")
CLOSE = "<!-- /table -->"
COMMANDS = ("table",)      # deterministic and cheap: they read committed files only


@dataclass(frozen=True)
class MarkedTable:
    path: Path
    line: int              # of the opening marker, from 1
    command: str
    body: tuple[str, ...]  # the lines between the markers
    end: int               # the index of the closing marker's line


def marked_tables(path: Path) -> list[MarkedTable]:
    """The marked tables of a markdown file, in order; a marker left open is an error."""
    lines = Path(path).read_text().split("\n")
    found, start = [], None
    for i, line in enumerate(lines):
        match = OPEN.fullmatch(line.strip())
        if match:
            if start is not None:
                raise DataError(f"{path}:{start[0] + 1}: table marker not closed before line {i + 1}")
            start = (i, match["command"])
        elif line.strip() == CLOSE:
            if start is None:
                raise DataError(f"{path}:{i + 1}: {CLOSE} without an opening table marker")
            found.append(MarkedTable(Path(path), start[0] + 1, start[1],
                                     tuple(lines[start[0] + 1:i]), i))
            start = None
    if start is not None:
        raise DataError(f"{path}:{start[0] + 1}: table marker not closed ({CLOSE})")
    return found


def render(command: str, where: str = "") -> list[str]:
    """What `command` (a `symrl table ...` line) prints now, as lines; `where` prefixes errors."""
    from symrl.cli import main
    words = shlex.split(command)
    if len(words) < 2 or words[0] != "symrl" or words[1] not in COMMANDS:
        raise DataError(f"{where}{command}: a marked table's command must be one of "
                        f"{', '.join(f'symrl {c}' for c in COMMANDS)}")
    argv = [name for word in words[1:] for name in _expand(word)]
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    if code != 0:
        raise DataError(f"{where}{command}: failed: {err.getvalue().strip()}")
    return out.getvalue().rstrip("\n").split("\n")


def _expand(word: str) -> list[str]:
    """A shell's pathname expansion: matches sorted, or the word itself when nothing matches."""
    if not glob.has_magic(word):
        return [word]
    return sorted(glob.glob(word)) or [word]


def stale(paths: Sequence[Path]) -> list[str]:
    """One line per marked table whose text differs from what its command prints now."""
    return [f"{t.path}:{t.line}: differs from `{t.command}`" for path in paths
            for t in marked_tables(path) if list(t.body) != render(t.command, f"{t.path}:{t.line}: ")]


def refresh(path: Path) -> int:
    """Rewrite every marked table of `path` from its command; how many changed."""
    lines = Path(path).read_text().split("\n")
    changed = 0
    for t in reversed(marked_tables(path)):
        body = render(t.command, f"{t.path}:{t.line}: ")
        if list(t.body) != body:
            lines[t.line:t.end] = body
            changed += 1
    if changed:
        Path(path).write_text("\n".join(lines))
    return changed


def markdown_files(root: Path = Path(".")) -> list[Path]:
    """The files whose tables `symrl docs` refreshes by default: README.md and docs/**/*.md."""
    return sorted(p for p in [root / "README.md", *(root / "docs").glob("**/*.md")] if p.is_file())
