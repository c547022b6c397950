"""benchmarks/update_profile.py splits profiler events: top-level ops once, and each scan's body
op by op, its events gathered from every XLA thread."""

import os
import sys
from collections import Counter
from pathlib import Path
from types import SimpleNamespace

REPO = Path(__file__).parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))
_flags = os.environ.get("XLA_FLAGS")
import update_profile  # noqa: E402  (it sets XLA_FLAGS for its own process)

if _flags is None:
    os.environ.pop("XLA_FLAGS", None)
else:
    os.environ["XLA_FLAGS"] = _flags


def events(*spans):
    return [SimpleNamespace(name=name, start_ns=start, duration_ns=stop - start)
            for start, stop, name in spans]


def test_ops_inside_a_scan_count_once_at_the_top_and_per_call_in_its_body():
    thread = events((0, 100, "ThunkExecutor"), (0, 50, "while.1"), (5, 20, "dot.1"),
                    (6, 10, "inner.1"), (25, 45, "dot.1"), (60, 70, "copy.1"))
    assert update_profile.top_level_ns(thread) == Counter({"while.1": 50, "copy.1": 10})
    bodies = {}
    update_profile.add_loop_bodies(thread, bodies)
    update_profile.add_loop_bodies(events((200, 230, "while.1"), (210, 220, "dot.1")), bodies)
    ns, calls = bodies["while.1"]
    assert ns == Counter({"dot.1": 45}) and calls == Counter({"dot.1": 3})
