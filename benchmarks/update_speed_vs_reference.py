"""symrl's update time against the authors' PyTorch agent, side by side on one core, in one sitting.

    python benchmarks/update_speed_vs_reference.py [--rounds 2] [--iters 5] \
        --reference DIR [--out benchmarks/results/update_vs_reference.md]

DIR is the reference's timing harness, kept outside the repository: a folder whose `run.sh`
installs the authors' agent and times its update (the sittings before 2026-12-24 found it at a
default path outside the repository).  Each round times the reference (`run.sh --threads 1`:
RSAC and RSAC-Aug-Aux, 32 × 200-step episodes, FxyR4) and then symrl's paper-profile RSAC, RSAC-Aug-Aux and RSAC-Equi
(benchmarks/agent_update_speed.py), both on the same one CPU: XLA's one-thread flags alone
left symrl's update on two cores of a 2-core VM (symrl/machine/cores.py).  Rounds alternate the two,
so a change in the machine's load shows up as a difference between rounds, not as a difference
between the tools.
symrl runs as `symrl run` does, with malloc asking for huge pages (symrl/machine/hugepages.py); the
reference is timed both as it ships and with the same setting, so the ratio to either is shown.
The sitting goes in as a new section above the older ones of `--out`, which it keeps.
"""

from __future__ import annotations

import os

os.environ["XLA_FLAGS"] = "--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1"

import argparse  # noqa: E402
import datetime  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import subprocess  # noqa: E402
import tempfile  # noqa: E402
from pathlib import Path  # noqa: E402

import agent_update_speed  # noqa: E402
import report  # noqa: E402
from symrl.machine.cores import pin_to_one_core  # noqa: E402
from symrl.machine.hugepages import TUNABLE, reexec_with_huge_pages  # noqa: E402

# symrl agent -> the reference harness's name for the same algorithm
PAIRS = {"rsac": "normal", "rsac_aug_aux": "aug-aux"}
EQUI = "rsac_equi"


def reference_ms(reference: Path, iters: int, huge_pages: bool) -> dict[str, float]:
    """Median ms per update of each reference agent (one thread, T = 200, B = 32)."""
    tunables = [t for t in os.environ.get("GLIBC_TUNABLES", "").split(":") if t and t != TUNABLE]
    env = dict(os.environ, GLIBC_TUNABLES=":".join(tunables + [TUNABLE] * huge_pages))
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "ref.json"
        subprocess.run([str(reference / "run.sh"), "--threads", "1", "--iters", str(iters),
                        "--T", "200", "--agents", *PAIRS.values(), "--json", str(out)],
                       check=True, stdout=subprocess.DEVNULL, env=env)
        results = json.loads(out.read_text())["results"]
    return {r["agent"]: 1e3 * r["median_s"] for r in results}


def symrl_ms(iters: int) -> dict[str, float]:
    return {name: 1e3 * agent_update_speed.time_agent(name, "paper", iters)[1]
            for name in [*PAIRS, EQUI]}


def load_average() -> str:
    return " / ".join(f"{x:.1f}" for x in os.getloadavg())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--iters", type=int, default=5)
    parser.add_argument("--reference", type=Path, required=True,
                        help="the folder of the reference's timing harness (run.sh)")
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/update_vs_reference.md"))
    args = parser.parse_args()
    reexec_with_huge_pages()
    core = pin_to_one_core()   # the reference's process inherits it: one core each, the same one
    lines = ["| round | started (UTC) | load 1/5/15 min | agent | reference ms (as shipped; "
             "huge pages) | symrl ms | symrl / reference (as shipped; huge pages) |",
             "|---|---|---|---|---:|---:|---:|"]
    for k in range(1, args.rounds + 1):
        started, load = datetime.datetime.now(datetime.UTC).strftime("%H:%M"), load_average()
        shipped = reference_ms(args.reference, args.iters, huge_pages=False)
        huge = reference_ms(args.reference, args.iters, huge_pages=True)
        ours = symrl_ms(args.iters)
        for name, ref_name in PAIRS.items():
            lines.append(f"| {k} | {started} | {load} | {name} | {shipped[ref_name]:.0f}; "
                         f"{huge[ref_name]:.0f} | {ours[name]:.0f} | "
                         f"{ours[name] / shipped[ref_name]:.2f}; {ours[name] / huge[ref_name]:.2f} |")
        lines.append(f"| {k} | {started} | {load} | {EQUI} | – | {ours[EQUI]:.0f} | "
                     f"{ours[EQUI] / shipped[PAIRS['rsac']]:.2f}; "
                     f"{ours[EQUI] / huge[PAIRS['rsac']]:.2f} of reference RSAC |")
        print("\n".join(lines[-3:]), flush=True)
    header = [f"Measured {datetime.date.today()} on {platform.machine()} ({report.cpu_model()}), "
              f"{os.cpu_count()} cores, both on CPU {core} alone (symrl/machine/cores.py; the reference with "
              "torch.set_num_threads(1)). Median of "
              f"{args.iters} updates after warm-up; paper batch: 32 × 200-step episodes, FxyR4.",
              "", "    python benchmarks/update_speed_vs_reference.py "
              f"--rounds {args.rounds} --iters {args.iters} --reference DIR", ""]
    report.add_section(args.out, "Update time against the reference, side by side",
                       f"{report.cpu_model()}, {datetime.date.today()}", [*header, *lines])


if __name__ == "__main__":
    main()
