"""Errors that reach the user as one line and exit code 2."""


class SymrlError(Exception):
    """Base of every user-facing error: its message is the one line the CLI prints."""


class GroupError(SymrlError):
    """A group definition is not a finite orthogonal matrix group."""


class SpecError(SymrlError):
    """A spec (or a --set override) has an unknown key, a wrong type or an out-of-range value."""


class SymmetryError(SymrlError):
    """A declared group is not a symmetry of the task."""


class DataError(SymrlError):
    """A file on disk (demonstrations, checkpoints, run directories) is missing, truncated or foreign."""
