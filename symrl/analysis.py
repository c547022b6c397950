"""Reading finished runs: learning curves (the paper's Fig. 5) and the converged-length table."""

from __future__ import annotations

import json
import os
from collections import defaultdict
from pathlib import Path
from typing import Any, NamedTuple, Sequence

import numpy as np

from symrl import references as refs
from symrl import rundir
from symrl.errors import DataError

CONVERGED_EVALS = 3
SEED_FIELD = "train.seed"
ABSENT = "–"              # the value shown for a field that a run's record lacks
METRICS = {"success_rate": "evaluation success rate", "mean_return": "evaluation return",
           "mean_length": "evaluation episode length"}
Curve = tuple[np.ndarray, np.ndarray, np.ndarray, int]   # env steps, mean, std, seeds
# a reference level's grey and line style, in turn: apart from the agents' coloured curves
REFERENCE_STYLES = (("0.15", "--"), ("0.35", ":"), ("0.25", "-."), ("0.5", (0, (5, 1, 1, 1))))


def expand_run_dirs(paths: Sequence[str]) -> list[Path]:
    """Runs given directly or found below the given folders (runs/square_FxyR4): run
    directories, and runs exported to a results folder (docs/results/fig5), named by their stem
    or by any of their files, each run once (a shell glob `cpu_rsac_seed*` names all three).

    Below a folder, runs that have not evaluated yet are left out, so a sweep in progress can be
    plotted; a run named directly must have metrics.
    """
    found: list[Path] = []
    spec_suffix = rundir.EXPORTED_SUFFIXES[rundir.SPEC_FILE]
    for p in map(Path, paths):
        stem = rundir.exported_stem(p)
        if (p / rundir.SPEC_FILE).exists() or stem is not None:
            found.append(p if stem is None else stem)
            continue
        dirs = [q.parent for q in p.glob(f"**/{rundir.SPEC_FILE}")]
        stems = [rundir.exported_stem(q) for q in p.glob(f"**/*{spec_suffix}")]
        found += sorted(r for r in dirs + [s for s in stems if s is not None]
                        if rundir.run_file(r, rundir.METRICS_FILE).exists())
    if not found:
        raise DataError(f"{', '.join(paths)}: no run directories found (no {rundir.SPEC_FILE})")
    return list(dict.fromkeys(found))


def skipped_csvs(paths: Sequence[str]) -> list[str]:
    """One line per CSV named by or below `paths` that `expand_run_dirs` leaves out, saying why:
    a committed result that no spec describes would otherwise vanish from a table unseen."""
    found = {csv for p in map(Path, paths)
             for csv in ([p] if p.suffix == ".csv" and p.is_file() else p.glob("**/*.csv"))}
    lines = []
    for csv in sorted(found):
        if csv.name == rundir.METRICS_FILE:
            if not (csv.parent / rundir.SPEC_FILE).exists():
                lines.append(f"{csv}: skipped, no {rundir.SPEC_FILE} beside it")
        elif rundir.exported_stem(csv) is None:
            spec = rundir.run_file(csv.with_suffix(""), rundir.SPEC_FILE).name
            lines.append(f"{csv}: skipped, no {spec} beside it")
    return lines


def _spec_name(record: dict) -> str:
    """The stem of the spec file a run's spec.yaml record came from: what a panel, a table row
    and a reference CSV name it by."""
    return Path(record.get("source", "run")).stem


def _labels(records: Sequence[dict]) -> list[tuple[str, str]]:
    """(spec file stem, agent) of each run's spec.yaml record.  Runs of one spec and agent whose
    resolved specs differ other than in the seed (a `--set` override) are different curves: the
    agent's name then carries the differing fields, e.g. sac_state [task.params.force_penalty=0].
    A field that a record lacks (a run made before the field existed) shows as "–": its value
    is unknown, so such runs are kept apart rather than pooled."""
    labels = [(_spec_name(r), r["spec"]["agent"]["name"]) for r in records]
    flat = [_leaves(r["spec"]) for r in records]
    groups = defaultdict(list)
    for i, key in enumerate(labels):
        groups[key].append(i)
    for (spec, agent), members in groups.items():
        peers = [flat[i] for i in members]
        keys = sorted(set().union(*peers) - {SEED_FIELD})
        differ = [k for k in keys if len({repr(f.get(k, ABSENT)) for f in peers}) > 1]
        for i in members if differ else ():
            note = ", ".join(f"{k}={flat[i].get(k, ABSENT)}" for k in differ)
            labels[i] = (spec, f"{agent} [{note}]")
    return labels


def _leaves(tree: Any, prefix: str = "") -> dict[str, Any]:
    """A nested mapping as {dotted key: leaf value}."""
    if not isinstance(tree, dict) or not tree:
        return {prefix: tree}
    out: dict[str, Any] = {}
    for key, sub in tree.items():
        out.update(_leaves(sub, f"{prefix}.{key}" if prefix else str(key)))
    return out


def read_runs(runs: Sequence[Path], budget: int | None = None) -> list[tuple[dict, list[dict]]]:
    """Each run's spec record and evaluations; with `budget`, as a run with that budget would
    have them: evaluations up to the first at or past it, `train.env_steps` lowered to it.  So
    a run extended past a budget (20k → 40k) compares with its peers at the old one."""
    out = []
    for run in runs:
        record, rows = rundir.read_spec(run), rundir.read_metrics(run)
        if budget is not None and rundir.budget(record["spec"]) > budget:
            end = next((i for i, r in enumerate(rows) if r["env_steps"] >= budget), len(rows) - 1)
            rows = rows[:end + 1]
            spec = {**record["spec"], "train": {**record["spec"]["train"], "env_steps": budget}}
            record = {**record, "spec": spec}
        out.append((record, rows))
    return out


def curves(runs: Sequence[Path], metric: str = "success_rate",
           budget: int | None = None) -> dict[tuple[str, str], Curve]:
    """(spec, agent) → (env steps, mean, std over seeds of `metric`, number of seeds).

    Seeds are interpolated onto the union of their evaluation steps.  A finished run keeps its
    last value to the end (runs end a few steps apart, after the episode that crosses the
    budget); a run still going drops out of the mean after its last evaluation.
    """
    grouped = defaultdict(list)
    read = read_runs(runs, budget)
    for (record, rows), label in zip(read, _labels([record for record, _ in read])):
        steps = np.array([r["env_steps"] for r in rows])
        finished = steps[-1] >= rundir.budget(record["spec"])
        grouped[label].append((steps, np.array([r[metric] for r in rows]), finished))
    out = {}
    for key, series in grouped.items():
        grid = np.unique(np.concatenate([s for s, _, _ in series]))
        values = np.stack([np.interp(grid, s, v, right=v[-1] if done else np.nan)
                           for s, v, done in series])
        out[key] = (grid, np.nanmean(values, 0), np.nanstd(values, 0), len(series))
    return out


def _seeds(n: int) -> str:
    """How many runs a mean is over, as a legend or a cell says it: "1 seed", "3 seeds"."""
    return f"{n} seed{'s' if n > 1 else ''}"


def panels(data: dict[tuple[str, str], Curve], one_panel: bool = False
           ) -> dict[str, list[tuple[str, Curve]]]:
    """Panel title → its (line label, curve) pairs: a panel per spec with a line per agent, or,
    with `one_panel`, every (spec, agent) as a line of one untitled panel, for an ablation whose
    variants are specs (group size, the torque's declaration)."""
    out: dict[str, list[tuple[str, Curve]]] = defaultdict(list)
    for (spec, agent), curve in sorted(data.items()):
        n = curve[3]
        name = f"{spec}: {agent}" if one_panel else agent
        out["" if one_panel else spec].append((f"{name} ({_seeds(n)})", curve))
    return dict(out)


def plot(runs: Sequence[Path], out: Path, title: str | None = None,
         metric: str = "success_rate", one_panel: bool = False, budget: int | None = None,
         references: Sequence[Path] = ()) -> Path:
    """The panels of `panels` side by side (mean ± std over seeds), as the paper's Fig. 5;
    `title` goes over the whole figure.  Each row of the `references` CSVs for a panel's spec
    is a dashed level with its standard error's band (the std over episodes would bury the
    curves of a success rate, whose episodes are 0 or 1): a baseline controller beside the
    agents."""
    _check_metric(metric)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    data = curves(runs, metric, budget)
    layout = panels(data, one_panel)
    levels = refs.matching(references, {spec for spec, _ in data}, metric) if references else []
    bounded = metric == "success_rate"
    fig, axes = plt.subplots(1, len(layout), figsize=(5 * len(layout) + 2 * one_panel,
                                                    3.6 + 0.4 * bool(title)),
                             squeeze=False)
    for ax, (panel, lines) in zip(axes[0], layout.items()):
        for label, (x, mean, std, _) in lines:
            ax.plot(x, mean, label=label)
            low, high = (np.clip(mean - std, 0, 1), np.clip(mean + std, 0, 1)) if bounded \
                else (mean - std, mean + std)
            ax.fill_between(x, low, high, alpha=0.2)
        for k, ref in enumerate(r for r in levels if one_panel or r.spec == panel):
            shade, style = REFERENCE_STYLES[k % len(REFERENCE_STYLES)]
            name = f"{ref.spec}: {ref.label()}" if one_panel else ref.label()
            ax.axhline(ref.mean, color=shade, ls=style, lw=1.2, label=name)
            error = ref.std / np.sqrt(ref.episodes)
            ax.axhspan(ref.mean - error, ref.mean + error, color=shade, alpha=0.12, lw=0)
        ax.set(title=panel, xlabel="environment steps (phase 2)", ylabel=METRICS[metric])
        if bounded:
            ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
        if not levels:
            ax.legend(fontsize=8)
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    for ax in axes[0] if levels else ():   # a benchmark's controllers have long names: the
        ax.legend(fontsize=7, loc="upper left",   # legend goes below the x label, after the
                  bbox_to_anchor=(0.0, -0.2))     # layout, and the saved figure grows to hold it
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120, bbox_inches="tight" if levels else None)
    plt.close(fig)
    return out


def success_area(rows: Sequence[dict], metric: str = "success_rate") -> float:
    """A run's mean success (or other `metric`) over all its evaluations: the area under its
    learning curve, the sample efficiency that a final success of 100 % hides."""
    return float(np.mean([r[metric] for r in rows]))


def _check_metric(metric: str) -> None:
    if metric not in METRICS:
        raise DataError(f"--metric {metric}: expected one of {', '.join(METRICS)}")


def _shown(metric: str, value: float) -> str:
    """A value of `metric` as a table cell: a success rate in percent, a return or length as is."""
    return f"{value:.0%}" if metric == "success_rate" else f"{value:.1f}"


class _TableEntry(NamedTuple):
    length: float         # mean episode length over the last evaluations
    success: float        # mean success over the last evaluations
    demo: dict | None     # the demonstrations' statistics, where the run kept them
    area: float           # success_area


def converged(rows: Sequence[dict]) -> tuple[float, float]:
    """A run's (episode length, success) over its last evaluations: what it converged to, the
    paper's Table II measure, less noisy than the last evaluation alone."""
    last = rows[-CONVERGED_EVALS:]
    return (float(np.mean([r["mean_length"] for r in last])),
            float(np.mean([r["success_rate"] for r in last])))


def table(runs: Sequence[Path], budget: int | None = None, markdown: bool = False) -> list[str]:
    """The paper's Table II: converged episode length (mean of the last evaluations) vs demos,
    as aligned text or, with `markdown`, as a markdown table (for a README).

    The last column is each run's `success_area`, as mean ± std over seeds: agents that all end
    at 100 % differ there.
    """
    grouped = defaultdict(list)
    read = read_runs(runs, budget)
    for run, (_, rows), label in zip(runs, read, _labels([record for record, _ in read])):
        demo_file = rundir.run_file(run, rundir.DEMO_STATS_FILE)
        demo = json.loads(demo_file.read_text()) if demo_file.exists() else None
        grouped[label].append(_TableEntry(*converged(rows), demo, success_area(rows)))
    w = max([14] + [len(agent) for _, agent in grouped])
    lines = ["| spec | agent | seeds | success | converged length | demo length | "
             "success over all evals |", "|---|---|---:|---:|---:|---:|---:|"] if markdown else [
        f"{'spec':22s} {'agent':{w}s} {'seeds':>5s} {'success':>8s} {'converged length':>17s} "
        f"{'demo length':>12s} {'success over all evals':>23s}"]
    for (spec, agent), values in sorted(grouped.items()):
        lengths, areas = [v.length for v in values], [v.area for v in values]
        success = np.mean([v.success for v in values])
        demo = next((v.demo for v in values if v.demo), None)
        if markdown:
            demo_text = f"{demo['mean_length']:.1f}" if demo else ABSENT
            lines.append(f"| {spec} | {agent} | {len(values)} | {success:.2f} | "
                         f"{np.mean(lengths):.1f} ± {np.std(lengths):.1f} | {demo_text} | "
                         f"{np.mean(areas):.2f} ± {np.std(areas):.2f} |")
            continue
        demo_text = f"{demo['mean_length']:.1f}" if demo else "-"
        lines.append(f"{spec:22s} {agent:{w}s} {len(values):5d} {success:8.2f} "
                     f"{np.mean(lengths):9.1f} ± {np.std(lengths):5.1f} {demo_text:>12s} "
                     f"{np.mean(areas):16.2f} ± {np.std(areas):4.2f}")
    return lines


def variant_table(runs: Sequence[Path], keys: Sequence[str], budget: int | None = None,
                  length: bool = False, metric: str = "success_rate",
                  references: Sequence[Path] = ()) -> list[str]:
    """One markdown row per agent, one column per combination of the dotted `keys`' values (a
    task variant, or the part): what each variant changes, agent by agent.  A cell is the mean
    success over all evaluations ± its std over seeds, the success at the end (mean over seeds)
    and the number of seeds, or the same of another `metric` (the return, for a task without
    a success criterion); with `length`, the converged episode length ± its std over seeds
    and the success over the same last evaluations (Table II, agent by part).  A cell pools its
    runs whatever else differs, so give it the runs of one comparison (one budget).

    Each controller of the `references` CSVs is one more row, after the agents: its mean ± std
    over episodes in the column that holds all of its spec's runs and only them."""
    _check_metric(metric)
    cells: dict[tuple[str, tuple], list[list[dict]]] = defaultdict(list)
    specs_in: dict[tuple, set[str]] = defaultdict(set)
    for record, rows in read_runs(runs, budget):
        flat = _leaves(record["spec"])
        variant = tuple(str(flat.get(key, ABSENT)) for key in keys)
        cells[record["spec"]["agent"]["name"], variant].append(rows)
        specs_in[variant].add(_spec_name(record))
    agents = sorted({agent for agent, _ in cells})
    variants = sorted({variant for _, variant in cells})
    names = [", ".join(f"{key.rsplit('.', 1)[-1]}={value}" for key, value in zip(keys, variant))
             for variant in variants]
    lines = [f"| agent | {' | '.join(names)} |", "|---|" + "---|" * len(variants)]
    for agent in agents:
        row = [(_length_cell(cells[agent, variant]) if length else
                _metric_cell(cells[agent, variant], metric))
               if (agent, variant) in cells else ABSENT
               for variant in variants]
        lines.append(f"| {agent} | {' | '.join(row)} |")
    if references:
        lines += _reference_rows(references, variants, specs_in, metric)
    return lines


def _reference_rows(paths: Sequence[Path], variants: Sequence[tuple],
                    specs_in: dict[tuple, set[str]], metric: str) -> list[str]:
    """`variant_table`'s rows of the reference controllers.  A reference fills the one column
    whose runs are all of its spec, and no other column holds that spec; a reference that fills
    no column is an error, not a row of dashes."""
    levels = refs.matching(paths, set().union(*specs_in.values()), metric)
    column = {spec: v for v in variants for spec in specs_in[v] if specs_in[v] == {spec}
              and sum(spec in specs_in[w] for w in variants) == 1}
    placed = [r for r in levels if r.spec in column]
    if not placed:
        raise DataError(f"{', '.join(map(str, paths))}: no reference falls in one column: each "
                        "column must hold the runs of a single spec, and that spec no other")
    lines = []
    for controller in dict.fromkeys(r.controller for r in placed):
        row = {column[r.spec]: f"{_shown(metric, r.mean)} ± {_shown(metric, r.std)} "
                               f"({r.episodes} episodes)"
               for r in placed if r.controller == controller}
        lines.append(f"| {controller} | {' | '.join(row.get(v, ABSENT) for v in variants)} |")
    return lines


def _metric_cell(runs: Sequence[Sequence[dict]], metric: str) -> str:
    """`metric` over all evaluations ± std over seeds, then its mean over seeds at the end."""
    areas = [success_area(rows, metric) for rows in runs]
    end = np.mean([rows[-1][metric] for rows in runs])
    return (f"{_shown(metric, np.mean(areas))} ± {_shown(metric, np.std(areas))} "
            f"(end {_shown(metric, end)}, {_seeds(len(runs))})")


def _length_cell(runs: Sequence[Sequence[dict]]) -> str:
    """Converged length ± std over seeds, then the mean success over the same evaluations."""
    lengths, successes = np.array([converged(rows) for rows in runs]).T
    return (f"{np.mean(lengths):.1f} ± {np.std(lengths):.1f} (success {np.mean(successes):.0%}, "
            f"{_seeds(len(runs))})")


def evaluation_table(runs: Sequence[Path], budget: int | None = None,
                     metric: str = "success_rate") -> list[str]:
    """One markdown row per run, one column per evaluation: its success rate (or other
    `metric`), then the mean over all evaluations.  It shows what a summary hides: when a run
    first learned, its best, whether it held what it learned.  A run is named by its path below
    the runs' common folder; a column by the fewest env steps at which a run made that
    evaluation (evaluations come at the first episode end past each multiple of the
    interval)."""
    _check_metric(metric)
    read = read_runs(runs, budget)
    common = Path(os.path.commonpath([run.parent for run in runs]))
    evals = max(len(rows) for _, rows in read)
    steps = [min(rows[i]["env_steps"] for _, rows in read if i < len(rows)) for i in range(evals)]
    lines = [f"| run | {' | '.join(f'{n / 1000:.1f}k' for n in steps)} | mean over evaluations |",
             "|---|" + "---:|" * (evals + 1)]
    for run, (_, rows) in zip(runs, read):
        cells = [_shown(metric, r[metric]) for r in rows] + [ABSENT] * (evals - len(rows))
        lines.append(f"| {run.relative_to(common)} | {' | '.join(cells)} | "
                     f"{_shown(metric, success_area(rows, metric))} |")
    return lines


def seed_table(runs: Sequence[Path], threshold: float = 0.9, budget: int | None = None,
               phase1: bool = False) -> list[str]:
    """One markdown row per run: when it first reached `threshold` success (env steps and the
    run's wall time then, phase 1 included), its success and episode length at the last
    evaluation, its mean success over all evaluations (the area under its learning curve: the
    sample efficiency that a final success of 100 % hides), its mean Q after phase 1, and its
    wall time so far.  With `phase1`, two more columns: phase 1's updates and its own wall time
    (`time/phase1_s`; "–" in a run written before the runner timed it): where much of a run's
    wall time goes when its demonstrations are many."""
    extra = (" phase 1 updates | phase 1 time |", "---:|---:|") if phase1 else ("", "")
    lines = [f"| spec | agent | seed | first ≥ {threshold:.0%} (env steps) | wall time then | "
             "success at the end | length at the end | mean success over evaluations | "
             f"Q after phase 1 | wall time | env steps |{extra[0]}",
             f"|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|{extra[1]}"]
    read = read_runs(runs, budget)
    for (record, rows), (spec, agent) in zip(read, _labels([record for record, _ in read])):
        first = next((r for r in rows if r["success_rate"] >= threshold), None)
        reached = ("never", "–") if first is None else (
            f"{first['env_steps']:.0f}", f"{first['wall_time_s'] / 60:.1f} min")
        q = rows[0].get("train/q_mean")
        q_text = q if isinstance(q, str) else f"{q:.2f}"
        last = rows[-1]
        area = success_area(rows)
        lines.append(f"| {spec} | {agent} | {record['spec']['train']['seed']} | {reached[0]} | "
                     f"{reached[1]} | {last['success_rate']:.0%} | {last['mean_length']:.1f} | "
                     f"{area:.0%} | {q_text} | {last['wall_time_s'] / 60:.1f} min | "
                     f"{last['env_steps']:.0f} |" + (_phase1_cells(rows[0]) if phase1 else ""))
    return lines


def guard_table(runs: Sequence[Path], budget: int | None = None) -> list[str]:
    """One markdown row per folder and spec: its runs' training and evaluation episodes, and how
    many of each the runner's guards flagged: a state out of the physics' reach (a part inside
    another, the peg turned over) and a diverged simulation.  A count comes from the runs'
    CSVs, so a README that quotes it redraws with them; "–" where a run was written before its
    guard.  The folder is an exported run's results folder, or a run directory's runs root."""
    grouped: dict[tuple[str, str], list[tuple[dict, list[dict]]]] = defaultdict(list)
    read = read_runs(runs, budget)
    for run, (record, rows), (spec, _) in zip(runs, read, _labels([record for record, _ in read])):
        folder = run.parent.parent.parent if run.is_dir() else run.parent
        grouped[str(folder), spec].append((record, rows))
    lines = ["| folder | spec | runs | training episodes | out of reach | diverged | "
             "evaluation episodes | out of reach | diverged |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for (folder, spec), members in sorted(grouped.items()):
        trained = sum(rows[-1]["episodes"] for _, rows in members)
        evaluated = sum(len(rows) * record["spec"]["eval"]["episodes"] for record, rows in members)
        counts = [_count([rows[-1].get(key) for _, rows in members])
                  for key in ("impossible_episodes", "diverged_episodes")]
        evals = [_count([row.get(key) for _, rows in members for row in rows])
                 for key in ("eval_impossible", "eval_diverged")]
        lines.append(f"| {folder} | {spec} | {len(members)} | {trained:.0f} | {' | '.join(counts)} | "
                     f"{evaluated:.0f} | {' | '.join(evals)} |")
    return lines


def _count(values: Sequence[Any]) -> str:
    """The sum of a guard's counts, or "–" if any run's CSV lacks it (a count unknown)."""
    if any(not isinstance(v, float) for v in values):
        return ABSENT
    return f"{sum(values):.0f}"


def _phase1_cells(first: dict) -> str:
    """Phase 1's updates and wall time, from the first evaluation's row (made right after it)."""
    seconds = first.get("time/phase1_s")
    time_text = f"{seconds / 60:.1f} min" if isinstance(seconds, float) else ABSENT
    return f" {first['updates']:.0f} | {time_text} |"
