"""`symrl table` and `symrl plot` say, one line each, which CSVs they leave out and why."""

from symrl import rundir
from symrl.cli import main

ROWS = [{"env_steps": 0, "success_rate": 0.0, "mean_length": 10.0},
        {"env_steps": 200, "success_rate": 1.0, "mean_length": 10.0}]
RECORD = "spec: {agent: {name: rsac}, train: {seed: 0, env_steps: 200}}\nsource: specs/point.yaml\n"


def test_every_csv_left_out_is_named_with_the_reason(tmp_path, capsys):
    run = tmp_path / "runs" / "seed0"                   # a run directory: read, no warning
    run.mkdir(parents=True)
    (run / rundir.SPEC_FILE).write_text(RECORD)
    rundir.write_metrics(run, ROWS)
    orphan = tmp_path / "runs" / "seed1"                # metrics.csv without spec.yaml
    orphan.mkdir()
    rundir.write_metrics(orphan, ROWS)
    results = tmp_path / "results"                      # exported: one with its spec, one without
    results.mkdir()
    rundir.write_metrics(results, ROWS)
    (results / rundir.METRICS_FILE).rename(results / "cpu_rsac_seed0.csv")
    (results / "cpu_rsac_seed0_spec.yaml").write_text(RECORD)
    (results / "old_rsac_seed1.csv").write_text((results / "cpu_rsac_seed0.csv").read_text())
    assert main(["table", str(tmp_path)]) == 0
    captured = capsys.readouterr()
    assert captured.err.splitlines() == [
        f"symrl: warning: {results / 'old_rsac_seed1.csv'}: skipped, no old_rsac_seed1_spec.yaml beside it",
        f"symrl: warning: {orphan / rundir.METRICS_FILE}: skipped, no {rundir.SPEC_FILE} beside it"]
    assert captured.out.splitlines()[1].split()[:3] == ["point", "rsac", "2"]
    assert main(["table", str(results / "old_rsac_seed1.csv")]) == 2   # named alone: nothing to read
    assert capsys.readouterr().err.splitlines()[0].endswith("no old_rsac_seed1_spec.yaml beside it")
