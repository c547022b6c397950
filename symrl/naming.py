"""Did-you-mean suggestions for unknown names."""

import difflib
from typing import Iterable


def closest(name: str, choices: Iterable[str]) -> str:
    """Return ", did you mean 'x'?" for the nearest valid name, or "" when none is near."""
    match = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.5)
    return f", did you mean {match[0]!r}?" if match else ""
