"""Where a compiled update's time goes on this CPU: XLA's per-op profile, and the kernel's share.

    python benchmarks/update_profile.py [--agent rsac] [--profile paper] [--updates 3] [--top 25]
    … [--loops 8]   (also the ops inside each scan's step: its matmul, gates, residual stores)
    SYMRL_HUGE_PAGES=0 python benchmarks/update_profile.py …   (malloc as it ships, for the faults)

It compiles the update with the optimised HLO dumped to a temporary folder, runs it under jax's
profiler and sums the time of each top-level XLA op (a `while` is one LSTM scan, its body
included; ops inside a loop are not counted twice), labelled with the op's shape and the jax
source op it came from.  It also counts page faults and system time per update (getrusage),
time that no op shows, spent in the kernel, as the runner calls the update: a new batch each
time, the state threaded through.  Run it on a quiet core.
"""

from __future__ import annotations

import os

os.environ["XLA_FLAGS"] = "--xla_cpu_multi_thread_eigen=false"

import argparse  # noqa: E402
import collections  # noqa: E402
import re  # noqa: E402
import resource  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Iterator  # noqa: E402

# not a profile of the run's ops: the executor's own spans, which contain them
WRAPPERS = ("ThunkExecutor", "Threadpool", "H2D")
OP_LINE = re.compile(r'\s*(?:ROOT )?%?([\w.\-]+) = (\S+) .*?op_name="([^"]+)"')


def op_sources(dump: Path) -> dict[str, tuple[str, str]]:
    """HLO op name → (shape, jax op_name) from the update's optimised HLO dump."""
    hlo = max(dump.glob("*jit__update.cpu_after_optimizations.txt"), key=lambda p: p.stat().st_size)
    return {m.group(1): (m.group(2), m.group(3))
            for m in map(OP_LINE.match, hlo.read_text().splitlines()) if m}


def op_spans(events) -> list[tuple[int, int, str]]:
    """(start, stop, name) of the ops among `events`, in order, the executor's wrappers left out."""
    return sorted((e.start_ns, e.start_ns + e.duration_ns, e.name) for e in events
                  if not e.name.startswith(WRAPPERS))


def outermost(spans: list[tuple[int, int, str]]) -> Iterator[tuple[int, int, str]]:
    """The spans (sorted) that no earlier span contains."""
    end = -1
    for start, stop, name in spans:
        if start >= end:
            yield start, stop, name
            end = stop


def top_level_ns(events) -> collections.Counter:
    """Nanoseconds per op name over events that no other (non-wrapper) event contains."""
    total = collections.Counter()
    for start, stop, name in outermost(op_spans(events)):
        total[name] += stop - start
    return total


def add_loop_bodies(events, bodies: dict[str, tuple[collections.Counter, collections.Counter]]
                    ) -> None:
    """Add to `bodies`, per top-level `while` (one LSTM scan), the nanoseconds and calls of each
    op at the top of its body, so that a scan's step splits into its matmul, gates and residual
    stores.  One update may run on any of XLA's threads, so every thread's events add up."""
    spans = op_spans(events)
    for loop in outermost(spans):
        if not loop[2].startswith("while"):
            continue
        inside = [s for s in spans if loop[0] <= s[0] and s[1] <= loop[1] and s != loop]
        ns, calls = bodies.setdefault(loop[2], (collections.Counter(), collections.Counter()))
        for start, stop, name in outermost(inside):
            ns[name] += stop - start
            calls[name] += 1


def faults_per_update(name: str, profile: str, updates: int) -> tuple[float, float, float, float]:
    """(ms wall, page faults, ms system, ms user) per update, called as the runner calls it."""
    import jax
    import agent_update_speed as aus
    config_cls, factory = aus.AGENTS[name]
    config = aus.profile_config(config_cls, profile)
    spaces = aus.peg_spaces()
    agent = factory(config, spaces)
    state = agent.init(jax.random.PRNGKey(0))
    batches = [aus.random_batch(spaces, config.batch_size, config.seq_len, seed=k) for k in range(4)]
    for batch in batches[:2]:
        state, metrics = agent.update(state, batch)
        jax.block_until_ready(metrics)
    before, t0 = resource.getrusage(resource.RUSAGE_SELF), time.perf_counter()
    for k in range(updates):
        state, metrics = agent.update(state, batches[k % len(batches)])
        jax.block_until_ready(metrics)
    wall = (time.perf_counter() - t0) / updates
    after = resource.getrusage(resource.RUSAGE_SELF)
    return (1e3 * wall, (after.ru_minflt - before.ru_minflt) / updates,
            1e3 * (after.ru_stime - before.ru_stime) / updates,
            1e3 * (after.ru_utime - before.ru_utime) / updates)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", default="rsac")
    parser.add_argument("--profile", choices=("cpu", "paper"), default="paper")
    parser.add_argument("--updates", type=int, default=3)
    parser.add_argument("--top", type=int, default=25)
    parser.add_argument("--loops", type=int, default=0, metavar="N",
                        help="also the N costliest ops inside each scan's body, per scan")
    args = parser.parse_args()
    from symrl.machine.cores import pin_to_one_core
    from symrl.machine.hugepages import reexec_with_huge_pages
    reexec_with_huge_pages()
    pin_to_one_core()
    dump = Path(tempfile.mkdtemp())
    os.environ["XLA_FLAGS"] += f" --xla_dump_to={dump} --xla_dump_hlo_as_text"
    import jax
    from jax._src.lib import _profile_data
    import agent_update_speed as aus
    import report

    wall_ms, faults, system_ms, user_ms = faults_per_update(args.agent, args.profile, args.updates)
    update = aus.compiled_update(args.agent, args.profile)[2]
    update()
    trace = Path(tempfile.mkdtemp())
    jax.profiler.start_trace(str(trace))
    for _ in range(args.updates):
        update()
    jax.profiler.stop_trace()
    profile = _profile_data.ProfileData.from_file(str(next(trace.rglob("*.xplane.pb"))))
    per_op = collections.Counter()
    bodies: dict[str, tuple[collections.Counter, collections.Counter]] = {}
    for plane in profile.planes:
        for line in plane.lines:
            if "XLA" in line.name:        # XLA's threads, not the Python trace
                per_op.update(top_level_ns(line.events))
                if args.loops:
                    add_loop_bodies(line.events, bodies)
    sources = op_sources(dump)
    scale = 1e-6 / args.updates
    kinds = collections.Counter()
    for name, ns in per_op.items():
        kinds[re.sub(r"[.\d]+$", "", name)] += ns
    print(f"{report.cpu_model()}; jax {jax.__version__}; {args.agent}, {args.profile} profile; "
          f"GLIBC_TUNABLES={os.environ.get('GLIBC_TUNABLES', '')!r}")
    print(f"\nper update, as the runner calls it: {wall_ms:.1f} ms wall, {faults:,.0f} page faults, "
          f"{system_ms:.1f} ms system time, {user_ms:.1f} ms user time; "
          f"ops profiled (one batch, repeated): {sum(per_op.values()) * scale:.1f} ms\n")
    print("| op kind | ms per update |\n|---|---:|")
    for kind, ns in kinds.most_common(12):
        print(f"| {kind} | {ns * scale:.1f} |")
    print("\n| op | ms per update | shape | from |\n|---|---:|---|---|")
    for name, ns in per_op.most_common(args.top):
        shape, source = sources.get(name, ("", ""))
        print(f"| {name} | {ns * scale:.1f} | `{shape}` | {source.removeprefix('jit(_update)/')} |")
    for loop, (ns, calls) in sorted(bodies.items(), key=lambda item: -per_op[item[0]]):
        print(f"\n{loop}: {per_op[loop] * scale:.2f} ms per update, {sum(ns.values()) * scale:.2f} "
              f"in its body's ops\n\n| op | ms per update | calls per update | µs a call | shape |"
              f"\n|---|---:|---:|---:|---|")
        for name, op_ns in ns.most_common(args.loops):
            print(f"| {name} | {op_ns * scale:.2f} | {calls[name] / args.updates:.0f} | "
                  f"{op_ns / calls[name] / 1e3:.1f} | `{sources.get(name, ('', ''))[0]}` |")


if __name__ == "__main__":
    sys.exit(main())
