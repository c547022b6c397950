"""A hard limit on the CPU time of exact (sympy) work that data can trigger.

Group files and part outlines are data, and an entry in the allowed grammar can still ask for an
enormous exact computation (a sum of six square roots to the 16th power, expanded).  One sympy
call cannot be interrupted by a cooperative check, so this arms the process's virtual (user CPU)
timer and turns its signal into a SymrlError: the answer is one line, never a hang.  It works on
the main thread only (where the CLI runs); elsewhere, and inside an outer limit, it only yields.

The timer keeps firing after the limit: an exception raised while Python runs a weakref callback
or a __del__ (sympy's caches run many) is reported as unraisable and lost, and with a one-shot
timer the computation would then go on to the end (minutes).
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager
from typing import Callable, Iterator

from symrl.errors import SymrlError

RETRY_SECONDS = 0.05    # CPU time between further signals, should one be lost


@contextmanager
def cpu_limit(seconds: float, error: Callable[[], SymrlError]) -> Iterator[None]:
    """Raise `error()` once the body has used `seconds` of CPU time."""
    if threading.current_thread() is not threading.main_thread() or \
            signal.getitimer(signal.ITIMER_VIRTUAL)[0] > 0:
        yield
        return

    def stop(signum: int, frame: object) -> None:
        raise error()

    previous = signal.signal(signal.SIGVTALRM, stop)
    signal.setitimer(signal.ITIMER_VIRTUAL, seconds, RETRY_SECONDS)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_VIRTUAL, 0)
        signal.signal(signal.SIGVTALRM, previous)
