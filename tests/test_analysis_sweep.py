"""Sweeps (local pool and Ray) write run directories that plot, table and eval can read."""

import os
import textwrap
from pathlib import Path

import jax
import pytest

import fake_plugins  # noqa: F401  (registers the test-only plugins)
from symrl import rundir
from symrl.analysis import curves, expand_run_dirs, panels, plot, seed_table, table
from symrl.cli import main
from symrl.errors import SpecError
from symrl.machine.compile_cache import enable_compile_cache
from symrl.sweep import jobs, parse_seeds, run_local, run_ray

TESTS = Path(__file__).parent
SPEC = """
task: {name: fake_point}
group: R4
agent: {name: sac_obs, params: {batch_size: 8}}
train: {env_steps: 120, demos: 0, warmup_steps: 30, eval_every: 60, checkpoint_every: 60}
eval: {episodes: 2}
"""


@pytest.fixture
def plugin_env(monkeypatch):
    """Workers (processes, Ray) find the test plugins through SYMRL_PLUGINS and PYTHONPATH, and
    compile through the test session's cache (tests/conftest.py), as `symrl sweep`'s do."""
    monkeypatch.setenv("SYMRL_PLUGINS", "fake_plugins")
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]))
    if folder := jax.config.jax_compilation_cache_dir:
        cache_env = {"JAX_COMPILATION_CACHE_DIR": folder}
        enable_compile_cache(cache_env)
        for name, value in cache_env.items():
            monkeypatch.setenv(name, value)


def spec_file(tmp_path):
    path = tmp_path / "point.yaml"
    path.write_text(textwrap.dedent(SPEC))
    return str(path)


def test_parse_seeds():
    assert parse_seeds("0-5") == [0, 1, 2, 3, 4, 5]
    assert parse_seeds("1,3, 7") == [1, 3, 7]
    with pytest.raises(SpecError):
        parse_seeds("a-b")


def fake_run(path, agent, steps, success, budget=200, source="point.yaml"):
    path.mkdir(parents=True)
    (path / rundir.SPEC_FILE).write_text(
        f"spec: {{agent: {{name: {agent}}}, train: {{env_steps: {budget}}}}}\nsource: {source}\n")
    if steps:
        rundir.write_metrics(path, [{"env_steps": n, "success_rate": s, "mean_length": 10.0}
                                    for n, s in zip(steps, success)])


def test_a_seed_still_running_drops_out_of_the_mean_and_a_finished_one_holds_its_end(tmp_path):
    fake_run(tmp_path / "a" / "seed0", "rsac", [0, 100, 230], [0.0, 1.0, 1.0])
    fake_run(tmp_path / "a" / "seed1", "rsac", [0, 100], [0.0, 0.0])           # still going
    fake_run(tmp_path / "a" / "seed2", "rsac", [0, 100, 210], [0.0, 0.0, 0.5])  # finished first
    fake_run(tmp_path / "a" / "seed3", "rsac", [], [])                          # not evaluated yet
    runs = expand_run_dirs([str(tmp_path)])
    assert [r.name for r in runs] == ["seed0", "seed1", "seed2"]
    steps, mean, std, n = curves(runs)[("point", "rsac")]
    assert list(steps) == [0, 100, 210, 230] and n == 3
    assert mean[1] == 1 / 3 and mean[-1] == 0.75 and std[-1] == 0.25


def test_an_ablation_across_specs_can_share_one_panel(tmp_path, capsys):
    """Group size and the torque's declaration are different specs: by default each spec gets
    its own panel, and --one-panel draws them as lines of one plot, named by spec and agent."""
    fake_run(tmp_path / "fxy" / "seed0", "rsac_aug_aux", [0, 200], [0.0, 1.0], source="sq_Fxy.yaml")
    fake_run(tmp_path / "fxy" / "seed1", "rsac_aug_aux", [0, 200], [0.0, 0.5], source="sq_Fxy.yaml")
    fake_run(tmp_path / "r4" / "seed0", "rsac_aug_aux", [0, 200], [0.0, 0.0], source="sq_R4.yaml")
    data = curves(expand_run_dirs([str(tmp_path)]))
    assert {panel: [label for label, _ in lines] for panel, lines in panels(data).items()} == {
        "sq_Fxy": ["rsac_aug_aux (2 seeds)"], "sq_R4": ["rsac_aug_aux (1 seed)"]}
    (only, lines), = panels(data, one_panel=True).items()
    assert only == "" and [label for label, _ in lines] == [
        "sq_Fxy: rsac_aug_aux (2 seeds)", "sq_R4: rsac_aug_aux (1 seed)"]
    assert lines[0][1][1][-1] == 0.75                # the two Fxy seeds' mean at the end
    out = tmp_path / "ablation.png"
    assert main(["plot", str(tmp_path), "-o", str(out), "--one-panel", "--title", "group size"]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG" and capsys.readouterr().out.strip() == str(out)


@pytest.mark.slow
def test_local_sweep_then_plot_table_and_eval(tmp_path, plugin_env, capsys):
    settings = ["agent.params.batch_size=4", "agent.params.seq_len=16", "train.updates_per_step=0.25"]
    # seed 0 of both agents first, so that seed 1 finds their programs compiled
    grid = [job for seed in (0, 1) for job in jobs([spec_file(tmp_path)], ["sac_obs", "rsac"],
                                                    [seed], None, settings, str(tmp_path / "runs"))]
    results = run_local(grid, workers=2)
    assert len(results) == 4 and all(r["env_steps"] >= 120 for r in results)
    runs = expand_run_dirs([str(tmp_path / "runs")])
    assert {r.parent.name for r in runs} == {"sac_obs", "rsac"} and len(runs) == 4
    data = curves(runs)
    assert set(data) == {("point", "sac_obs"), ("point", "rsac")}
    assert all(n == 2 for *_, n in data.values())        # two seeds each
    png = plot(runs, tmp_path / "fig.png")
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"
    assert plot(runs, tmp_path / "return.png", metric="mean_return").exists()
    returns = curves(runs, "mean_return")[("point", "rsac")][1]
    assert (returns >= 0).all() and (returns <= 1).all()
    lines = table(runs)
    assert len(lines) == 3 and "rsac" in lines[1] + lines[2]
    capsys.readouterr()
    # the generalisation study in one command: every policy on every spec, one row each
    assert main(["eval", str(runs[0]), str(runs[1]), "--spec", spec_file(tmp_path),
                 "--spec", spec_file(tmp_path), "-n", "3"]) == 0
    rows = capsys.readouterr().out.strip().splitlines()
    assert rows[0].startswith("| run | evaluated on |") and len(rows) == 2 + 2 * 2
    assert all(row.split(" | ")[1] == "point" and row.endswith("|") for row in rows[2:])


@pytest.mark.slow
def test_ray_sweep_writes_the_same_run_directories(tmp_path, plugin_env):
    pytest.importorskip("ray")
    grid = jobs([spec_file(tmp_path)], ["sac_obs"], [0], None, [], str(tmp_path / "ray_runs"))
    results = run_ray(grid, address=None, workers=1)
    run = Path(results[0]["run_dir"])
    assert run == tmp_path / "ray_runs" / "point" / "sac_obs" / "seed0"
    assert (run / rundir.METRICS_FILE).exists() and (run / rundir.POLICY_FILE).exists()
    # the same grid point run locally resumes the finished run instead of training again
    again = run_local(grid, workers=1)
    assert again[0]["env_steps"] == results[0]["env_steps"]


def test_the_seed_table_says_when_each_run_first_reached_90_percent(tmp_path):
    for seed, success in ((0, [0.0, 0.9, 1.0]), (1, [0.0, 0.5, 0.8])):
        run = tmp_path / f"seed{seed}"
        run.mkdir()
        (run / rundir.SPEC_FILE).write_text(f"spec: {{agent: {{name: rsac}}, train: {{seed: {seed}, "
                                            "env_steps: 200}}\nsource: specs/point.yaml\n")
        rundir.write_metrics(run, [{"env_steps": n, "success_rate": s, "mean_length": 20.0 - n / 20,
                                    "wall_time_s": 60.0 * (i + 1), "train/q_mean": 0.5}
                                   for i, (n, s) in enumerate(zip((0, 100, 200), success))])
    header, _, reached, never = seed_table(expand_run_dirs([str(tmp_path)]))
    assert "first ≥ 90%" in header
    assert reached == "| point | rsac | 0 | 100 | 2.0 min | 100% | 10.0 | 63% | 0.50 | 3.0 min | 200 |"
    assert never.startswith("| point | rsac | 1 | never | – | 80% | 10.0 | 43% |")


def test_exported_runs_read_back_like_run_directories_and_unfinished_ones_are_refused(tmp_path, capsys):
    for seed in (0, 1):
        run = tmp_path / "runs" / f"seed{seed}"
        fake_run(run, "rsac", [0, 100, 200], [0.0, 0.5, 1.0 - seed / 2])
        (run / rundir.SPEC_FILE).write_text(
            f"spec: {{agent: {{name: rsac}}, train: {{seed: {seed}, env_steps: 200}}}}\n"
            "source: specs/point.yaml\n")
        (run / rundir.DEMO_STATS_FILE).write_text('{"mean_length": 80.0}')
    fake_run(tmp_path / "running" / "seed2", "rsac", [0, 100], [0.0, 0.0])
    results = tmp_path / "results"
    assert main(["export", str(tmp_path / "runs"), "--to", str(results), "--prefix", "cpu"]) == 0
    assert sorted(p.name for p in results.iterdir()) == [
        f"cpu_rsac_seed{k}{suffix}" for k in (0, 1) for suffix in (".csv", "_demos.json", "_spec.yaml")]
    exported = expand_run_dirs([str(results)])
    assert [p.name for p in exported] == ["cpu_rsac_seed0", "cpu_rsac_seed1"]
    for named in ("cpu_rsac_seed1_spec.yaml", "cpu_rsac_seed1.csv", "cpu_rsac_seed1_demos.json"):
        assert expand_run_dirs([str(results / named)]) == exported[1:]
    original = expand_run_dirs([str(tmp_path / "runs")])
    assert table(exported) == table(original)
    assert str(curves(exported)) == str(curves(original))
    row0 = table(exported)[1].split()    # spec agent seeds success length ± std demos area ± std
    assert row0[7] == "80.0"                                      # the demos' length came along
    # success over all evaluations, mean ± std over seeds: (0 + .5 + 1) / 3 and (0 + .5 + .5) / 3
    assert row0[-3:] == ["0.42", "±", "0.08"]
    capsys.readouterr()
    assert main(["eval", str(results)]) == 2
    assert "an exported run keeps no policy" in capsys.readouterr().err
    capsys.readouterr()
    assert main(["export", str(tmp_path / "running" / "seed2"), "--to", str(results),
                 "--prefix", "cpu"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.endswith("unfinished (100 of 200 env steps); export finished runs only")
    assert len(err.splitlines()) == 1 and len(list(results.iterdir())) == 6
    for bad, message in ((["--to", str(results / "cpu_rsac_seed0.csv"), "--prefix", "cpu"],
                          "exists and is not a folder"),
                         (["--to", str(results), "--prefix", "../up"], "expected a file-name part")):
        assert main(["export", str(tmp_path / "runs"), *bad]) == 2
        err = capsys.readouterr().err.strip()
        assert message in err and len(err.splitlines()) == 1


def test_runs_whose_specs_differ_beyond_the_seed_are_separate_curves_named_by_the_difference(tmp_path):
    for name, seed, penalty in (("a", 0, 0.1), ("b", 1, 0.1), ("c", 0, 0.0)):
        run = tmp_path / name
        fake_run(run, "sac_state", [0, 200], [0.0, 1.0])
        (run / rundir.SPEC_FILE).write_text(
            f"spec: {{agent: {{name: sac_state}}, task: {{params: {{force_penalty: {penalty}}}}}, "
            f"train: {{seed: {seed}, env_steps: 200}}}}\nsource: specs/square.yaml\n")
    older = tmp_path / "d"                       # made before the field existed: kept apart
    fake_run(older, "sac_state", [0, 200], [0.0, 1.0])
    (older / rundir.SPEC_FILE).write_text("spec: {agent: {name: sac_state}, train: {seed: 2, "
                                          "env_steps: 200}}\nsource: specs/square.yaml\n")
    data = curves(expand_run_dirs([str(tmp_path)]))
    assert {k: v[-1] for k, v in data.items()} == {
        ("square", "sac_state [task.params.force_penalty=0.0]"): 1,
        ("square", "sac_state [task.params.force_penalty=0.1]"): 2,
        ("square", "sac_state [task.params.force_penalty=–]"): 1}


def test_the_variant_table_has_a_row_per_agent_and_a_column_per_variant(tmp_path, capsys):
    for name, agent, dynamics, success in (("a", "rsac", "authors", [0.0, 0.5, 1.0]),
                                           ("b", "rsac", "authors", [0.0, 0.0, 0.5]),
                                           ("c", "rsac", "damped", [0.0, 1.0, 1.0]),
                                           ("d", "sac_obs", "damped", [0.0, 0.0, 0.0])):
        run = tmp_path / name
        fake_run(run, agent, [0, 100, 200], success)
        (run / rundir.SPEC_FILE).write_text(
            f"spec: {{agent: {{name: {agent}}}, task: {{params: {{dynamics: {dynamics}}}}}, "
            "train: {env_steps: 200}}\nsource: specs/square.yaml\n")
    older = tmp_path / "e"                 # made before the key existed
    fake_run(older, "sac_obs", [0, 200], [0.0, 1.0])
    assert main(["table", str(tmp_path), "--by", "task.params.dynamics"]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "| agent | dynamics=authors | dynamics=damped | dynamics=– |", "|---|---|---|---|",
        "| rsac | 33% ± 17% (end 75%, 2 seeds) | 67% ± 0% (end 100%, 1 seed) | – |",
        "| sac_obs | – | 0% ± 0% (end 0%, 1 seed) | 50% ± 0% (end 100%, 1 seed) |"]
    with pytest.raises(SystemExit):
        main(["table", str(tmp_path), "--by", "task.params.dynamics", "--seeds"])


def test_a_run_extended_past_a_budget_reads_as_it_was_at_it(tmp_path, capsys):
    """20k → 40k: with --budget 20000 it pools with its 20k peers and shows only what a 20k run
    would have, the evaluation just past the old budget included."""
    fake_run(tmp_path / "seed0", "rsac", [0, 100, 210], [0.0, 0.5, 1.0], budget=200)
    fake_run(tmp_path / "seed1", "rsac", [0, 100, 205, 300, 410], [0.0, 0.0, 0.5, 1.0, 1.0],
             budget=400)
    runs = expand_run_dirs([str(tmp_path)])
    assert set(curves(runs)) == {("point", "rsac [train.env_steps=200]"),
                                 ("point", "rsac [train.env_steps=400]")}
    steps, mean, _, n = curves(runs, budget=200)[("point", "rsac")]
    assert list(steps) == [0, 100, 205, 210] and n == 2 and mean[-1] == 0.75
    assert main(["table", str(tmp_path), "--budget", "200"]) == 0
    _, row = capsys.readouterr().out.splitlines()
    assert row.split()[:4] == ["point", "rsac", "2", f"{(0.5 + 0.5 / 3) / 2:.2f}"]
