"""The views of `symrl table` that README tables are generated from: the evaluation grid
(`--evals`), Table II by part (`--by KEY --length`), the return where a task has no success
criterion (`--metric`), a reference controller's row (`--reference`) and the guards' counts
(`--guards`)."""

from pathlib import Path

from symrl import rundir
from symrl.cli import main


def exported(folder: Path, agent: str, seed: int, part: str, steps: list[int],
             success: list[float], length: list[float], returns: list[float] | None = None,
             source: str = "point") -> None:
    """A run as `symrl export` writes it: CSV and resolved spec, named by agent and seed."""
    stem = folder / f"cpu_{agent}_seed{seed}"
    folder.mkdir(parents=True, exist_ok=True)
    rundir.run_file(stem, rundir.SPEC_FILE).write_text(
        f"spec: {{task: {{params: {{part: {part}}}}}, agent: {{name: {agent}}}, "
        f"train: {{seed: {seed}, env_steps: 200}}, eval: {{episodes: 10}}}}\n"
        f"source: specs/{source}.yaml\n")
    rundir.write_metrics(folder, [{"env_steps": n, "success_rate": s, "mean_length": m,
                                   "mean_return": r}
                                  for n, s, m, r in zip(steps, success, length,
                                                        returns or [0.0] * len(steps))])
    (folder / rundir.METRICS_FILE).rename(rundir.run_file(stem, rundir.METRICS_FILE))


def test_the_evaluation_grid_has_a_column_per_evaluation_and_names_runs_below_their_folder(
        tmp_path, capsys):
    exported(tmp_path / "a", "rsac", 0, "square", [0, 104, 201], [0.0, 0.5, 1.0], [9.0] * 3)
    exported(tmp_path / "b" / "ablation", "rsac", 1, "square", [0, 100], [0.2, 0.4], [9.0] * 2)
    assert main(["table", "--evals", str(tmp_path / "a"), str(tmp_path / "b")]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "| run | 0.0k | 0.1k | 0.2k | mean over evaluations |", "|---|---:|---:|---:|---:|",
        "| a/cpu_rsac_seed0 | 0% | 50% | 100% | 50% |",
        "| b/ablation/cpu_rsac_seed1 | 20% | 40% | – | 30% |"]


def test_table_ii_by_part_gives_each_cell_the_converged_length_and_success(tmp_path, capsys):
    for seed, lengths in ((0, [200.0, 20.0, 10.0, 12.0]), (1, [200.0, 30.0, 14.0, 16.0])):
        exported(tmp_path, "rsac", seed, "square", [0, 100, 200, 300], [0.0, 1.0, 1.0, 0.5],
                 lengths)
    exported(tmp_path, "sac_obs", 0, "round", [0, 200], [0.0, 1.0], [200.0, 40.0])
    assert main(["table", "--by", "task.params.part", "--length", str(tmp_path)]) == 0
    # the last 3 evaluations: lengths (20 + 10 + 12) / 3 = 14 and (30 + 14 + 16) / 3 = 20
    assert capsys.readouterr().out.splitlines() == [
        "| agent | part=round | part=square |", "|---|---|---|",
        "| rsac | – | 17.0 ± 3.0 (success 83%, 2 seeds) |",
        "| sac_obs | 120.0 ± 0.0 (success 50%, 1 seed) | – |"]


def test_metric_shows_the_return_where_a_task_has_no_success_criterion(tmp_path, capsys):
    """Cart-pole never terminates, so its success is 0 for every agent: --metric mean_return
    gives --by's cells and --evals' columns the evaluation return instead."""
    for seed, returns in ((0, [10.0, 100.0, 200.0]), (1, [10.0, 50.0, 100.0])):
        exported(tmp_path, "rsac", seed, "cartpole", [0, 100, 200], [0.0] * 3, [250.0] * 3,
                 returns)
    assert main(["table", "--by", "task.params.part", "--metric", "mean_return",
                 str(tmp_path)]) == 0
    # over all evaluations: (10 + 100 + 200) / 3 = 103.3 and (10 + 50 + 100) / 3 = 53.3
    assert capsys.readouterr().out.splitlines() == [
        "| agent | part=cartpole |", "|---|---|", "| rsac | 78.3 ± 25.0 (end 150.0, 2 seeds) |"]
    assert main(["table", "--evals", "--metric", "mean_return", str(tmp_path)]) == 0
    assert capsys.readouterr().out.splitlines()[2] == (
        "| cpu_rsac_seed0 | 10.0 | 100.0 | 200.0 | 103.3 |")


def test_metric_outside_by_and_evals_or_unknown_is_a_one_line_error(tmp_path, capsys):
    exported(tmp_path, "rsac", 0, "square", [0, 200], [0.0, 1.0], [9.0, 9.0])
    assert main(["table", "--seeds", "--metric", "mean_return", str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == (
        "symrl: --metric: goes with --by (without --length) or --evals (what their cells show)")
    assert main(["table", "--by", "task.params.part", "--metric", "return", str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == (
        "symrl: --metric return: expected one of success_rate, mean_return, mean_length")


def test_length_without_by_is_a_one_line_error(tmp_path, capsys):
    exported(tmp_path, "rsac", 0, "square", [0, 200], [0.0, 1.0], [9.0, 9.0])
    assert main(["table", "--length", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "symrl: --length: goes with --by (it changes what --by's cells show)"


def test_phase1_adds_phase_1s_updates_and_wall_time_to_the_seed_rows(tmp_path, capsys):
    exported(tmp_path, "rsac", 0, "square", [0, 200], [0.0, 1.0], [200.0, 12.0])
    exported(tmp_path / "old", "rsac", 1, "square", [0, 200], [0.0, 1.0], [200.0, 14.0])
    for folder, seed, extra in ((tmp_path, 0, {"time/phase1_s": 90.0}), (tmp_path / "old", 1, {})):
        stem = folder / f"cpu_rsac_seed{seed}"
        rows = [{**row, "updates": 600 + row["env_steps"], "wall_time_s": 120.0 + row["env_steps"],
                 "train/q_mean": 0.5, **extra} for row in rundir.read_metrics(stem)]
        rundir.write_metrics(folder, rows)
        (folder / rundir.METRICS_FILE).replace(rundir.run_file(stem, rundir.METRICS_FILE))
    assert main(["table", "--seeds", "--phase1", str(tmp_path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].endswith("| wall time | env steps | phase 1 updates | phase 1 time |")
    assert lines[1].count("|") == lines[0].count("|")
    # phase 1's updates are those of the first evaluation, made right after it; a run written
    # before the runner timed phase 1 shows its time as "–"
    assert lines[2].endswith("| 5.3 min | 200 | 600 | 1.5 min |")
    assert lines[3].endswith("| 5.3 min | 200 | 600 | – |")
    assert main(["table", "--seeds", str(tmp_path)]) == 0
    assert "phase 1 updates" not in capsys.readouterr().out


def test_phase1_without_seeds_is_a_one_line_error(tmp_path, capsys):
    exported(tmp_path, "rsac", 0, "square", [0, 200], [0.0, 1.0], [9.0, 9.0])
    assert main(["table", "--phase1", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "symrl: --phase1: goes with --seeds (it adds two columns to --seeds' rows)"


def test_the_guards_count_each_folders_flagged_episodes_and_dash_what_a_csv_lacks(tmp_path, capsys):
    """Training counts are cumulative (the last row's), evaluation counts are per evaluation
    (summed); a run written before the out-of-reach guard leaves its folder's count unknown."""
    guarded = [{"episodes": 40.0, "impossible_episodes": 1.0, "diverged_episodes": 0.0,
                "eval_impossible": 0.0, "eval_diverged": 0.0},
               {"episodes": 90.0, "impossible_episodes": 3.0, "diverged_episodes": 0.0,
                "eval_impossible": 2.0, "eval_diverged": 1.0}]
    old = [{"episodes": 50.0, "diverged_episodes": 0.0, "eval_diverged": 0.0}] * 2
    for folder, seed, counts in ((tmp_path / "solid", 0, guarded), (tmp_path / "solid", 1, guarded),
                                 (tmp_path / "old", 0, old)):
        exported(folder, "rsac", seed, "square", [0, 200], [0.0, 1.0], [200.0, 12.0])
        stem = folder / f"cpu_rsac_seed{seed}"
        rows = [{**row, **count} for row, count in zip(rundir.read_metrics(stem), counts)]
        rundir.write_metrics(folder, rows)
        (folder / rundir.METRICS_FILE).replace(rundir.run_file(stem, rundir.METRICS_FILE))
    assert main(["table", "--guards", str(tmp_path / "solid"), str(tmp_path / "old")]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == ("| folder | spec | runs | training episodes | out of reach | diverged | "
                        "evaluation episodes | out of reach | diverged |")
    assert lines[2:] == [f"| {tmp_path / 'old'} | point | 1 | 50 | – | 0 | 20 | – | 0 |",
                         f"| {tmp_path / 'solid'} | point | 2 | 180 | 6 | 0 | 40 | 4 | 2 |"]


REFERENCE_CSV = """spec,controller,metric,mean,std,episodes
balance,memoryless,mean_return,240.0,5.0,20
swingup,memoryless,mean_return,67.4,6.0,20
swingup,zero force,mean_return,0.0,0.0,20
swingup,memoryless,success_rate,0.0,0.0,20
"""


def two_tasks(folder: Path) -> Path:
    """RSAC on a balance and a swing-up spec, and a reference CSV for both."""
    for source, swing in (("balance", "False"), ("swingup", "True")):
        exported(folder / source, "rsac", 0, swing, [0, 100, 200], [0.0] * 3, [250.0] * 3,
                 [10.0, 100.0, 200.0], source=source)
    csv = folder / "reference.csv"
    csv.write_text(REFERENCE_CSV)
    return csv


def test_a_reference_controller_is_a_row_in_the_column_of_its_spec(tmp_path, capsys):
    csv = two_tasks(tmp_path)
    assert main(["table", "--by", "task.params.part", "--metric", "mean_return", "--reference",
                 str(csv), str(tmp_path / "balance"), str(tmp_path / "swingup")]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "| agent | part=False | part=True |", "|---|---|---|",
        "| rsac | 103.3 ± 0.0 (end 200.0, 1 seed) | 103.3 ± 0.0 (end 200.0, 1 seed) |",
        "| memoryless | 240.0 ± 5.0 (20 episodes) | 67.4 ± 6.0 (20 episodes) |",
        "| zero force | – | 0.0 ± 0.0 (20 episodes) |"]


def test_a_reference_that_fills_no_column_is_refused(tmp_path, capsys):
    """Both specs' runs in one column (no --by key tells them apart): a reference there would
    be the level of one spec shown for another's runs, so it is an error, not a guess."""
    csv = two_tasks(tmp_path)
    assert main(["table", "--by", "agent.name", "--metric", "mean_return", "--reference",
                 str(csv), str(tmp_path)]) == 2
    assert "no reference falls in one column" in capsys.readouterr().err


def test_a_reference_without_a_row_for_the_plotted_specs_is_refused(tmp_path, capsys):
    csv = two_tasks(tmp_path)
    (tmp_path / "other.csv").write_text("spec,controller,metric,mean,std,episodes\n"
                                        "hexagon,memoryless,mean_return,1.0,0.0,3\n")
    assert main(["plot", "--metric", "mean_return", "--reference", str(tmp_path / "other.csv"),
                 str(tmp_path / "balance"), "-o", str(tmp_path / "fig.png")]) == 2
    err = capsys.readouterr().err
    assert "other.csv: no row for metric mean_return and spec balance" in err
    assert main(["plot", "--metric", "mean_return", "--reference", str(csv),
                 str(tmp_path / "balance"), str(tmp_path / "swingup"),
                 "-o", str(tmp_path / "fig.png")]) == 0
    assert (tmp_path / "fig.png").stat().st_size > 0


def test_a_malformed_reference_csv_is_one_line_naming_its_line_and_field(tmp_path, capsys):
    two_tasks(tmp_path)
    bad = tmp_path / "bad.csv"
    for text, expected in (
            ("spec,controller,metric,mean,std\n", "missing column(s) episodes"),
            ("spec,controller,metric,mean,std,episodes\nbalance,m,mean_return,high,1,3\n",
             "line 2, field mean: expected a float, got 'high'"),
            ("spec,controller,metric,mean,std,episodes\nbalance,m,mean_return,1,-1,3\n",
             "line 2, field std: expected a finite non-negative number, got '-1'")):
        bad.write_text(text)
        assert main(["table", "--by", "task.params.part", "--metric", "mean_return",
                     "--reference", str(bad), str(tmp_path / "balance")]) == 2
        err = capsys.readouterr().err.strip()
        assert expected in err and len(err.splitlines()) == 1 and "bad.csv" in err
    assert main(["table", "--reference", str(bad), str(tmp_path / "balance")]) == 2
    assert "--reference: goes with --by" in capsys.readouterr().err
