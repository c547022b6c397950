"""Marking some cases of a parametrised test slow, so that the edit loop keeps the others."""

from typing import Collection, Sequence

import pytest


def slow_cases(cases: Sequence, slow: Collection) -> list:
    """`cases` for parametrize, those in `slow` marked slow (`-m "not slow"` skips them)."""
    return [pytest.param(c, marks=pytest.mark.slow) if c in slow else c for c in cases]
