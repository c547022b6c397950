"""Atomic file writes: a temporary file in the same folder, fsync, then rename.

A kill at any moment leaves either the previous file or the new one, never half of one, so a
reader (a resumed run, a demonstration cache, an export) never meets a truncated file that
symrl made itself.  The files a run resumes and is exported from are written this way.
"""

from __future__ import annotations

import os
import secrets
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Iterator

import numpy as np


@contextmanager
def _replacing(path: Path, mode: str) -> Iterator[IO]:
    """Yield a file that replaces `path` once the block ends without an exception."""
    path.parent.mkdir(parents=True, exist_ok=True)
    # Exclusive creation under a random name: unlike mkstemp's 0600, the file gets the umask's
    # usual permissions, as a plain write would.
    tmp = path.parent / f".{path.name}.{secrets.token_hex(6)}.tmp"
    try:
        with open(tmp, mode.replace("w", "x"), **({} if "b" in mode else {"newline": ""})) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def save_npz(path: Path, arrays: dict[str, np.ndarray]) -> None:
    """Write `arrays` to `path` as an uncompressed .npz, atomically."""
    with _replacing(path, "wb") as f:
        np.savez(f, **arrays)


def write_text(path: Path, text: str) -> None:
    """Write `text` to `path` as `Path.write_text` would (line endings as given), atomically."""
    with _replacing(path, "w") as f:
        f.write(text)
