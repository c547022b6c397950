"""One agent's update at a git revision against the work tree, interleaved in one process.

    python benchmarks/update_ab.py --against REV [--agents rsac,rsac_aug_aux] [--profile cpu]
    … [--rounds 16] [--repeats 10]

The revision's agents/networks.py and agents/learner.py replace the work tree's in the agent
modules (the rest of the code is the work tree's), both updates are compiled, and then they
alternate: `repeats` updates of one, then of the other, `rounds` times.  On a shared VM the
speed drifts by up to 1.5× within minutes (the AMD EPYC Zen 3 of 2026-12-22), so two processes
timed one after the other compare the machine's moods; paired samples a second apart compare
the code.  Reported: each side's median of the per-sample medians, and the median of the
per-round ratios work tree / revision.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import types
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

import jax
import numpy as np
import agent_update_speed as aus
import report
from symrl.agents import learner, networks, rsac, rsac_equi, sac
from symrl.machine.cores import pin_to_one_core
from symrl.machine.hugepages import reexec_with_huge_pages

REPO = Path(__file__).resolve().parents[1]
SWAPPED = (networks, learner)          # the modules a revision brings
USERS = (rsac, rsac_equi, sac)         # the agent modules that import from them


def module_at(revision: str, module: types.ModuleType) -> types.ModuleType:
    """`module`'s source at `revision`, executed as a module of its own."""
    path = Path(module.__file__).resolve().relative_to(REPO)
    source = subprocess.run(["git", "-C", str(REPO), "show", f"{revision}:{path}"],
                            capture_output=True, text=True, check=True).stdout
    old = types.ModuleType(f"{module.__name__}@{revision}")
    sys.modules[old.__name__] = old        # dataclasses look their module up
    exec(compile(source, f"{path}@{revision}", "exec"), old.__dict__)
    return old


@contextmanager
def revision_in_use(revision: str) -> Iterator[None]:
    """The agent modules see the revision's networks and learner until the block ends."""
    replaced = []
    for module in SWAPPED:
        old = module_at(revision, module)
        for user in USERS:
            for name, value in vars(user).items():
                if getattr(value, "__module__", None) == module.__name__ and hasattr(old, name):
                    replaced.append((user, name, value))
                    setattr(user, name, getattr(old, name))
    try:
        yield
    finally:
        for user, name, value in replaced:
            setattr(user, name, value)


def paired(agent: str, profile: str, revision: str, rounds: int, repeats: int
           ) -> tuple[np.ndarray, np.ndarray]:
    """(ms at the revision, ms of the work tree): per round, the median of `repeats` updates."""
    with revision_in_use(revision):
        before = aus.compiled_update(agent, profile)[2]
    after = aus.compiled_update(agent, profile)[2]
    samples = np.zeros((2, rounds))
    for k in range(rounds):
        for side, update in enumerate((before, after)):
            samples[side, k] = 1e3 * np.median(aus.seconds_per_update(update, repeats))
    return samples[0], samples[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", required=True, metavar="REV", help="a git revision")
    parser.add_argument("--agents", default="rsac,rsac_aug_aux")
    parser.add_argument("--profile", choices=list(aus.PROFILES), default="cpu")
    parser.add_argument("--rounds", type=int, default=16)
    parser.add_argument("--repeats", type=int, default=10)
    args = parser.parse_args()
    reexec_with_huge_pages()   # as `symrl run` does
    core = pin_to_one_core()
    head = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"],
                          capture_output=True, text=True, check=True).stdout.strip()
    print(f"{report.cpu_model()}; jax {jax.__version__}; work tree on {head} against "
          f"{args.against}; CPU {core} alone; {args.rounds} rounds of {args.repeats} updates each\n")
    print(f"| profile | agent | {args.against} ms | work tree ms | work tree / {args.against} |")
    print("|---|---|---:|---:|---:|")
    for agent in args.agents.split(","):
        before, after = paired(agent, args.profile, args.against, args.rounds, args.repeats)
        print(f"| {args.profile} | {agent} | {np.median(before):.1f} | {np.median(after):.1f} | "
              f"{np.median(after / before):.3f} |", flush=True)


if __name__ == "__main__":
    main()
