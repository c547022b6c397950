"""`symrl table --markdown` prints the summary table as markdown, for a README's marked table,
and a run named by all its files (a shell glob) is read once."""

from symrl import rundir
from symrl.analysis import expand_run_dirs, table
from symrl.cli import main


def exported(folder, seed, success):
    stem = folder / f"cpu_rsac_seed{seed}"
    folder.mkdir(exist_ok=True)
    rundir.run_file(stem, rundir.SPEC_FILE).write_text(
        f"spec: {{agent: {{name: rsac}}, train: {{seed: {seed}, env_steps: 200}}}}\n"
        "source: specs/point.yaml\n")
    rundir.write_metrics(folder, [{"env_steps": n, "success_rate": s, "mean_length": 20.0 - n / 20}
                                  for n, s in zip((0, 100, 200), success)])
    (folder / rundir.METRICS_FILE).rename(rundir.run_file(stem, rundir.METRICS_FILE))
    return stem


def test_the_markdown_table_has_the_text_tables_numbers(tmp_path, capsys):
    stems = [exported(tmp_path, 0, (0.0, 0.5, 1.0)), exported(tmp_path, 1, (0.0, 0.0, 1.0))]
    every_file = sorted(str(p) for p in tmp_path.iterdir())        # what `cpu_rsac_seed*` names
    assert expand_run_dirs(every_file) == stems
    assert main(["table", "--markdown", *every_file]) == 0
    header, rule, row = capsys.readouterr().out.splitlines()
    assert header == ("| spec | agent | seeds | success | converged length | demo length | "
                      "success over all evals |")
    assert rule == "|---|---|---:|---:|---:|---:|---:|"
    assert row == "| point | rsac | 2 | 0.42 | 15.0 ± 0.0 | – | 0.42 ± 0.08 |"
    text = table(stems)[1].split()
    assert text[:4] == ["point", "rsac", "2", "0.42"] and text[-3:] == ["0.42", "±", "0.08"]
