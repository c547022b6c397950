"""The `symrl` command line.  Every user error is one line on stderr and exit code 2."""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
from pathlib import Path
from typing import Callable, Sequence

import sympy as sp

from symrl.errors import SymrlError
from symrl.machine.compile_cache import enable_compile_cache
from symrl.machine.hugepages import reexec_with_huge_pages

EXIT_USER_ERROR = 2


def _spec_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("spec", help="a spec file, or the name of a shipped spec (e.g. square_FxyR4)")
    p.add_argument("--profile", help="paper, cpu or quick (default: the spec's, else paper)")
    p.add_argument("--agent", help="replace the spec's agent (its params reset to that agent's defaults)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a dotted key, e.g. --set train.env_steps=2000 (repeatable)")


def _load(args: argparse.Namespace):
    from symrl.spec import load_spec
    return load_spec(args.spec, args.overrides, profile=args.profile, agent=args.agent)


def cmd_groups(args: argparse.Namespace) -> int:
    from symrl.groups import load_group, shipped_group_names
    for name in shipped_group_names():
        group = load_group(name)
        print(f"{name:10s} order {group.order:3d}  {group.dim}-D  "
              f"{'abelian' if group.is_abelian else 'non-abelian'}")
    print("aliases: C<N> (rotations by 360/N degrees), D<N> (C<N> with y→-y); compose with A*B")
    return 0


def _readable(entry: sp.Expr) -> sp.Expr:
    """Simplify only long entries: cos(π/512) is already readable and simplify is slow on it."""
    return sp.simplify(entry) if sp.count_ops(entry) > 8 else entry


def cmd_group_check(args: argparse.Namespace) -> int:
    from symrl.groups import load_group
    group = load_group(args.group)
    print(f"name {group.name}")
    print(f"order {group.order}")
    print(f"abelian {'yes' if group.is_abelian else 'no'}")
    print(f"dimension {group.dim}")
    print(f"source {group.source}")
    print("elements:")
    for i, element in enumerate(group.elements):
        exact = sp.Matrix(element).applyfunc(_readable).tolist()
        print(f"  {i:3d}  {group.label(i):55s} {exact}")
    return 0


def cmd_symmetries(args: argparse.Namespace) -> int:
    from symrl.check import largest_group_lines
    from symrl.spec import build_task
    spec = _load(args)
    task = build_task(spec)
    if not callable(getattr(task, "symmetry_group", None)):
        raise SymrlError(f"{spec.source}: task {spec.task.name!r} cannot find its own symmetries "
                         "(it has no symmetry_group())")
    print("\n".join(largest_group_lines(task)))
    return 0


def cmd_check(args: argparse.Namespace) -> int:
    from symrl.check import check_spec
    for line in check_spec(_load(args)):
        print(line)
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from symrl.analysis import plot
    from symrl.runner import Runner
    spec = _load(args)
    if args.seed is not None:
        spec = spec.replace(train=dataclasses.replace(spec.train, seed=args.seed))
    runner = Runner(spec, run_dir=args.run_dir, runs_root=args.runs_root, quiet=args.quiet)
    history = runner.run()
    figure = plot([runner.run_dir], runner.run_dir / "learning_curve.png")
    last = history[-1]
    print(f"{runner.run_dir}: {last['env_steps']} env steps, {last['updates']} updates, "
          f"success {last['success_rate']:.2f}, mean length {last['mean_length']:.1f}, "
          f"{last['wall_time_s']:.0f} s")
    print(f"learning curve: {figure}")
    return 0


def cmd_demos(args: argparse.Namespace) -> int:
    from symrl import demos
    from symrl.spec import build_task
    spec = _load(args)
    task = build_task(spec)
    summary = demos.generate_demos(task, args.n, Path(args.out), seed=args.seed)
    print(summary)
    return 0


def cmd_render(args: argparse.Namespace) -> int:
    from symrl.render import render_scene
    from symrl.spec import build_task
    spec = _load(args)
    task = build_task(spec)
    print(render_scene(task, Path(args.out), seed=args.seed, width=args.width, height=args.height))
    return 0


def cmd_eval(args: argparse.Namespace) -> int:
    """A markdown table, one row per (policy, spec): the generalisation study in one command."""
    from symrl.analysis import expand_run_dirs
    from symrl.policy import TrainedPolicy
    from symrl.spec import load_spec
    targets = [load_spec(s) for s in args.spec] if args.spec else [None]
    print("| run | evaluated on | episodes | success | mean length |\n|---|---|---:|---:|---:|")
    for run in expand_run_dirs(args.runs):
        policy = TrainedPolicy(run)
        for target in targets:
            result = policy.evaluate(target, episodes=args.n, seed=args.seed)
            name = Path((target or policy.spec).source).stem
            print(f"| {run} | {name} | {args.n} | {result['success_rate']:.0%} | "
                  f"{result['mean_length']:.1f} |", flush=True)
    return 0


def _results(paths: Sequence[str]) -> list[Path]:
    """The runs that plot and table read, after a warning line for each CSV they leave out."""
    from symrl.analysis import expand_run_dirs, skipped_csvs
    for line in skipped_csvs(paths):
        print(f"symrl: warning: {line}", file=sys.stderr)
    return expand_run_dirs(paths)


def cmd_plot(args: argparse.Namespace) -> int:
    from symrl.analysis import plot
    print(plot(_results(args.runs), Path(args.out), title=args.title, metric=args.metric,
               one_panel=args.one_panel, budget=args.budget,
               references=args.reference or ()))
    return 0


def cmd_table(args: argparse.Namespace) -> int:
    from symrl.analysis import evaluation_table, guard_table, seed_table, table, variant_table
    if args.length and not args.by:
        raise SymrlError("--length: goes with --by (it changes what --by's cells show)")
    if args.reference and (args.length or not args.by):
        raise SymrlError("--reference: goes with --by (without --length): a reference is a row "
                         "of its cells")
    if args.phase1 and not args.seeds:
        raise SymrlError("--phase1: goes with --seeds (it adds two columns to --seeds' rows)")
    if args.metric and (args.length or not (args.by or args.evals)):
        raise SymrlError("--metric: goes with --by (without --length) or --evals (what their "
                         "cells show)")
    metric = args.metric or "success_rate"
    runs = _results(args.runs)
    if args.by:
        lines = variant_table(runs, args.by, args.budget, args.length, metric,
                              args.reference or ())
    elif args.evals:
        lines = evaluation_table(runs, args.budget, metric)
    elif args.guards:
        lines = guard_table(runs, args.budget)
    else:
        lines = seed_table(runs, budget=args.budget, phase1=args.phase1) if args.seeds else \
            table(runs, args.budget, args.markdown)
    print("\n".join(lines))
    return 0


def cmd_docs(args: argparse.Namespace) -> int:
    """Rewrite the marked tables of markdown files from their commands; with --check, only say
    which differ (exit 1), so that a table typed by hand or gone stale is caught."""
    from symrl import marked_tables
    paths = [Path(p) for p in args.files] or marked_tables.markdown_files()
    if args.check:
        stale = marked_tables.stale(paths)
        print("\n".join(stale or [f"{len(paths)} files: every marked table is what its command prints"]))
        return 1 if stale else 0
    for path in paths:
        if changed := marked_tables.refresh(path):
            print(f"{path}: {changed} table{'s' if changed > 1 else ''} rewritten")
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    """Finished runs into a results folder as flat files that table and plot read again."""
    from symrl import rundir
    from symrl.analysis import expand_run_dirs
    for run in expand_run_dirs(args.runs):
        stem = rundir.export(run, Path(args.to), args.prefix)
        print(f"{run} -> {rundir.run_file(stem, rundir.METRICS_FILE)}")
    return 0


def cmd_replay(args: argparse.Namespace) -> int:
    from symrl.policy import TrainedPolicy
    print(TrainedPolicy(args.run).record(Path(args.out), seed=args.seed, width=args.width,
                                         height=args.height))
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    from symrl import sweep
    agents = args.agents.split(",") if args.agents else [None]
    grid = sweep.jobs(args.specs, agents, sweep.parse_seeds(args.seeds), args.profile,
                      args.overrides, args.runs_root)
    sweep.prove_grid(grid)
    if args.backend == "ray":
        results = sweep.run_ray(grid, args.address, args.workers)
    else:
        results = sweep.run_local(grid, args.workers)
    for r in results:
        print(f"{r['run_dir']}: success {r['success_rate']} at {r['env_steps']} env steps")
    return 0


COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "groups": cmd_groups, "check": cmd_check, "run": cmd_run, "demos": cmd_demos,
    "render": cmd_render, "eval": cmd_eval, "plot": cmd_plot, "table": cmd_table,
    "replay": cmd_replay, "export": cmd_export, "sweep": cmd_sweep, "symmetries": cmd_symmetries,
    "docs": cmd_docs,
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="symrl", description="Symmetry-aware RL for symmetric POMDPs: declarative experiments "
                                  "with pluggable groups.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    sub.add_parser("groups", help="list the shipped groups with their orders",
                   description="List the shipped groups with their orders.")
    group = sub.add_parser("group", help="group tools (group check FILE_OR_NAME)",
                           description="Tools for group definitions.")
    group_sub = group.add_subparsers(dest="group_command", required=True, metavar="SUBCOMMAND")
    gcheck = group_sub.add_parser("check", help="prove a group definition and print its elements",
                                  description="Compute the closure exactly and print name, order, "
                                              "whether abelian, and the elements.")
    gcheck.add_argument("group", help="a shipped name (FxyR4), an alias (D4), A*B, or a .yaml file")
    gcheck.set_defaults(func=cmd_group_check)
    check = sub.add_parser("check", help="validate a spec and prove its group is a symmetry of the task",
                           description="Validate a whole spec; prove the group is a symmetry of the task.")
    _spec_args(check)
    symmetries = sub.add_parser("symmetries", help="find and prove the largest symmetry group of a spec's task",
                                description="Print the largest symmetry group the task can prove "
                                            "(for a part: its outline's planar point group).")
    _spec_args(symmetries)
    run = sub.add_parser("run", help="train: demos, phase 1, phase 2, evaluations (resumes)",
                         description="Run an experiment end to end into runs/<spec>/<agent>/seed<k>/; "
                                     "rerunning the same command resumes a killed run.")
    _spec_args(run)
    run.add_argument("--seed", type=int, help="shorthand for --set train.seed=N")
    run.add_argument("--runs-root", default="runs", help="where run directories go (default runs/)")
    run.add_argument("--run-dir", help="an explicit run directory instead of runs/<spec>/<agent>/seed<k>")
    run.add_argument("--quiet", action="store_true",
                     help="print nothing while training: no progress bar, no progress lines")
    demos = sub.add_parser("demos", help="generate expert demonstrations",
                           description="Run the task's scripted expert and write one .npz per episode.")
    _spec_args(demos)
    demos.add_argument("-n", type=int, default=10, help="number of episodes")
    demos.add_argument("-o", "--out", required=True, help="output folder")
    demos.add_argument("--seed", type=int, default=0)
    render = sub.add_parser("render", help="draw the scene to a PNG",
                            description="Render the task's scene offscreen (MuJoCo on the CPU).")
    _spec_args(render)
    render.add_argument("-o", "--out", required=True, help="output PNG")
    render.add_argument("--seed", type=int, default=0)
    render.add_argument("--width", type=int, default=640)
    render.add_argument("--height", type=int, default=480)
    ev = sub.add_parser("eval", help="evaluate trained policies, e.g. on other shapes",
                        description="Deterministic episodes of each run's final policy on its own "
                                    "spec or on every --spec given (the paper's generalisation "
                                    "study); prints a markdown table.")
    ev.add_argument("runs", nargs="+", help="run directories or folders containing them")
    ev.add_argument("--spec", action="append", help="a spec to evaluate on (repeatable; default: "
                                                   "each run's own)")
    ev.add_argument("-n", type=int, default=20, help="episodes (default 20)")
    ev.add_argument("--seed", type=int, default=12345)
    pl = sub.add_parser("plot", help="learning curves: success vs env steps, mean ± std over seeds",
                        description="Plot evaluation success rate against phase-2 environment steps.")
    pl.add_argument("runs", nargs="+", help="run directories, exported runs or folders of either")
    pl.add_argument("-o", "--out", required=True, help="output PNG")
    pl.add_argument("--budget", type=int, metavar="ENV_STEPS", help=BUDGET_HELP)
    pl.add_argument("--title", help="a title over the whole figure (each panel is named by its spec)")
    pl.add_argument("--one-panel", action="store_true",
                    help="every spec and agent on one plot, for an ablation across specs")
    pl.add_argument("--metric", default="success_rate",
                    help="success_rate (default), mean_return or mean_length")
    pl.add_argument("--reference", action="append", type=Path, metavar="CSV",
                    help=REFERENCE_HELP + ": a dashed level on its spec's panel")
    tb = sub.add_parser("table", help="converged episode length vs demos (the paper's Table II)",
                        description="Mean episode length over the last evaluations, beside the demos', "
                                    "and the success over all evaluations (mean ± std over seeds).")
    tb.add_argument("runs", nargs="+", help="run directories, exported runs or folders of either")
    tb.add_argument("--budget", type=int, metavar="ENV_STEPS", help=BUDGET_HELP)
    tb.add_argument("--markdown", action="store_true",
                    help="the summary table as markdown, for a README (--seeds, --evals, --guards "
                         "and --by always print markdown)")
    mode = tb.add_mutually_exclusive_group()
    mode.add_argument("--seeds", action="store_true",
                      help="one markdown row per run instead: first ≥ 90 %% success, the end, wall time")
    mode.add_argument("--by", action="append", metavar="KEY",
                      help="one row per agent, one column per value of this dotted spec key "
                           "(repeatable), e.g. --by task.params.dynamics: what a variant changes")
    mode.add_argument("--evals", action="store_true",
                      help="one markdown row per run, one column per evaluation: its success")
    mode.add_argument("--guards", action="store_true",
                      help="one markdown row per folder and spec: its episodes, and those that "
                           "reached a state out of the physics' reach or diverged, in training and "
                           "evaluation")
    tb.add_argument("--length", action="store_true",
                    help="with --by: each cell the converged episode length and the success over "
                         "the same last evaluations (Table II by part: --by task.params.part)")
    tb.add_argument("--metric", help="with --by or --evals: what a cell shows, success_rate "
                                     "(default), mean_return (a task without a success "
                                     "criterion, as cart-pole) or mean_length")
    tb.add_argument("--reference", action="append", type=Path, metavar="CSV",
                    help="with --by: " + REFERENCE_HELP + ": a row after the agents")
    tb.add_argument("--phase1", action="store_true",
                    help="with --seeds: two more columns, phase 1's updates and its wall time")
    dc = sub.add_parser("docs", help="rewrite the marked tables of README.md and docs/ from their commands",
                        description="A marked table sits between <!-- table: COMMAND --> and "
                                    "<!-- /table -->, and is exactly what COMMAND (a symrl table "
                                    "command, paths from the repository's root) prints. Rewrite "
                                    "them all, or check them with --check.")
    dc.add_argument("files", nargs="*", help="markdown files (default: README.md and docs/**/*.md "
                                             "below the current folder)")
    dc.add_argument("--check", action="store_true",
                    help="rewrite nothing; list the tables that differ and exit 1 if any does")
    ex = sub.add_parser("export", help="copy finished runs into a results folder (CSV, spec, demos)",
                        description="Write each finished run's metrics, resolved spec and demo "
                                    "statistics as PREFIX_<agent>_seed<k>.csv, _spec.yaml and "
                                    "_demos.json; table and plot read the folder like run "
                                    "directories.")
    ex.add_argument("runs", nargs="+", help="run directories or folders containing them")
    ex.add_argument("--to", required=True, help="the results folder")
    ex.add_argument("--prefix", required=True, help="file name prefix, e.g. cpu")
    rp = sub.add_parser("replay", help="record a video of a trained policy",
                        description="Render one deterministic episode of a run's policy to a video.")
    rp.add_argument("run", help="a run directory")
    rp.add_argument("-o", "--out", required=True, help="output .mp4 (or .gif)")
    rp.add_argument("--seed", type=int, default=0)
    rp.add_argument("--width", type=int, default=480)
    rp.add_argument("--height", type=int, default=360)
    sw = sub.add_parser("sweep", help="run a grid of specs × agents × seeds",
                        description="Run every combination on a local process pool (default) or Ray.")
    sw.add_argument("specs", nargs="+", help="spec files or shipped spec names")
    sw.add_argument("--agents", help="comma-separated agent names (default: each spec's)")
    sw.add_argument("--seeds", default="0", help="e.g. 0-5 or 0,2,4")
    sw.add_argument("--profile")
    sw.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    sw.add_argument("--runs-root", default="runs")
    sw.add_argument("--workers", type=int, default=max(1, (os.cpu_count() or 2) // 2))
    sw.add_argument("--backend", choices=("local", "ray"), default="local")
    sw.add_argument("--address", help="Ray cluster address (default: start a local Ray)")
    for name, func in COMMANDS.items():
        sub.choices[name].set_defaults(func=func)
    return parser


BUDGET_HELP = ("read runs extended past this many env steps as they were at it, e.g. 20000 "
               "for runs extended from 20k to 40k")
REFERENCE_HELP = ("a reference controller's CSV (columns spec,controller,metric,mean,std,"
                  "episodes), as benchmarks/cartpole_memoryless.py writes; repeatable")

# commands whose time is jitted updates: worth restarting once for huge pages
HEAVY_COMMANDS = frozenset({"run", "sweep"})


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if argv is None and args.command in HEAVY_COMMANDS:
        reexec_with_huge_pages()
    if argv is None and args.command in HEAVY_COMMANDS | {"eval"}:
        enable_compile_cache()
    try:
        return args.func(args)
    except SymrlError as exc:
        print(f"symrl: {exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except BrokenPipeError:  # `symrl group check D12 | head`
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    sys.exit(main())
