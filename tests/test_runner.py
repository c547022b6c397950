"""The runner end to end on a fast fake task: phases, evaluations, run directory, resume."""

import csv
import textwrap
import time
from types import SimpleNamespace

import pytest

import fake_plugins  # noqa: F401  (registers the test-only plugins)
from symrl import atomic_file, rundir
from symrl.errors import DataError
from symrl.runner import Runner
from symrl.spec import load_spec

SPEC = """
task: {name: fake_point}
group: FxyR4
agent: {name: sac_obs, params: {batch_size: 16}}
train: {env_steps: 300, demos: 0, warmup_steps: 60, eval_every: 100, checkpoint_every: 50}
eval: {episodes: 3}
"""


class Killed(Exception):
    pass


def spec_file(tmp_path, text=SPEC):
    path = tmp_path / "point.yaml"
    path.write_text(textwrap.dedent(text))
    return str(path)


def without_wall_time(history):
    return [{k: v for k, v in row.items()
             if k not in ("wall_time_s", "estimated_wall_time_s") and not k.startswith("time/")}
            for row in history]


def test_a_run_writes_its_directory(tmp_path):
    spec = load_spec(spec_file(tmp_path))
    runner = Runner(spec, runs_root=tmp_path / "runs", quiet=True)
    history = runner.run()
    assert runner.run_dir == tmp_path / "runs" / "point" / "sac_obs" / "seed0"
    assert [row["env_steps"] for row in history][0] >= 60           # warm-up counted
    assert history[-1]["env_steps"] >= 300
    steps = [row["env_steps"] for row in history]
    assert steps == sorted(steps) and len(steps) >= 3
    for name in (rundir.SPEC_FILE, rundir.METRICS_FILE, rundir.CHECKPOINT_FILE, rundir.POLICY_FILE):
        assert (runner.run_dir / name).exists(), name
    assert list((runner.run_dir / "tb").glob("events.*"))
    with open(runner.run_dir / rundir.METRICS_FILE) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(history)
    assert {"env_steps", "updates", "success_rate", "mean_length", "mean_return", "wall_time_s",
            "train/critic_loss"} <= set(rows[0])
    split = {k: float(v) for k, v in rows[-1].items() if k.startswith("time/")}
    assert set(split) == {f"time/{part}_s" for part in (
        "updates", "acting", "simulation", "evaluation", "checkpointing")}
    assert all(v > 0 for v in split.values()) and sum(split.values()) <= 2 * float(rows[-1]["wall_time_s"]) + 5
    stored = rundir.read_spec(runner.run_dir)
    assert stored["spec"]["agent"]["params"]["batch_size"] == 16
    assert stored["versions"]["jax"] and "git_revision" in stored and "git_uncommitted" in stored


class SlowToRead:
    """A metric that is still being computed: reading it waits, as a jax array would."""

    def __float__(self):
        time.sleep(0.2)
        return 0.0


def test_the_updates_stopwatch_includes_the_wait_for_asynchronous_updates(tmp_path):
    runner = Runner(load_spec(spec_file(tmp_path)), run_dir=tmp_path / "run", quiet=True)
    runner.buffer = SimpleNamespace(sample=lambda *args: None)
    runner.agent = SimpleNamespace(update=lambda state, batch: (state, {"loss": SlowToRead()}))
    runner.update(3)
    assert runner.counters.time_split["updates"] >= 0.2
    assert runner.counters.updates == 3


@pytest.mark.slow
def test_a_killed_run_resumes_to_the_same_result(tmp_path):
    path = spec_file(tmp_path)
    straight = Runner(load_spec(path), run_dir=tmp_path / "straight", quiet=True).run()

    saves = []

    def kill_after_three(runner):
        saves.append(runner.counters.env_steps)
        if len(saves) == 3:
            raise Killed()

    with pytest.raises(Killed):
        Runner(load_spec(path), run_dir=tmp_path / "killed", quiet=True,
               on_checkpoint=kill_after_three).run()
    resumed = Runner(load_spec(path), run_dir=tmp_path / "killed", quiet=True).run()
    assert 0 < saves[-1] < straight[-1]["env_steps"]
    assert without_wall_time(resumed) == without_wall_time(straight)
    headers = [(tmp_path / name / rundir.METRICS_FILE).read_text().splitlines()[0]
               for name in ("straight", "killed")]
    assert headers[0] == headers[1] and headers[0].startswith("env_steps,updates,episodes,success_rate")


def test_a_finished_run_does_not_train_again(tmp_path):
    path = spec_file(tmp_path)
    first = Runner(load_spec(path), run_dir=tmp_path / "r", quiet=True).run()
    again = Runner(load_spec(path), run_dir=tmp_path / "r", quiet=True).run()
    assert without_wall_time(again) == without_wall_time(first)


def test_a_directory_made_by_another_spec_is_refused(tmp_path):
    path = spec_file(tmp_path)
    Runner(load_spec(path, ["eval.episodes=2"]), run_dir=tmp_path / "r", quiet=True).run()
    with pytest.raises(DataError, match="made by a different spec.*eval.episodes"):
        Runner(load_spec(path), run_dir=tmp_path / "r", quiet=True).run()


@pytest.mark.slow
def test_a_larger_budget_extends_a_run_to_the_result_of_a_fresh_one(tmp_path):
    path = spec_file(tmp_path)
    straight = Runner(load_spec(path), run_dir=tmp_path / "straight", quiet=True).run()
    Runner(load_spec(path, ["train.env_steps=200"]), run_dir=tmp_path / "r", quiet=True).run()
    extended = Runner(load_spec(path), run_dir=tmp_path / "r", quiet=True).run()
    assert without_wall_time(extended) == without_wall_time(straight)
    assert [b["env_steps"] for b in rundir.read_spec(tmp_path / "r")["budget_history"]] == [200]
    with pytest.raises(DataError, match="train.env_steps.*may only grow"):
        Runner(load_spec(path, ["train.env_steps=200"]), run_dir=tmp_path / "r", quiet=True).run()


def test_nothing_to_learn_from_is_an_error(tmp_path):
    path = spec_file(tmp_path, SPEC.replace("warmup_steps: 60", "warmup_steps: 0"))
    with pytest.raises(Exception, match="nothing to learn from"):
        Runner(load_spec(path), run_dir=tmp_path / "r", quiet=True).run()


def test_diverging_episodes_are_counted_and_training_goes_on(tmp_path):
    text = SPEC.replace("task: {name: fake_point}", "task: {name: fake_point, params: {diverge_every: 2}}")
    runner = Runner(load_spec(spec_file(tmp_path, text)), run_dir=tmp_path / "r", quiet=True)
    history = runner.run()
    assert history[-1]["env_steps"] >= 300 and history[-1]["diverged_episodes"] >= 3
    assert runner.buffer.obs[: len(runner.buffer)].max() < 1e3      # no broken step was stored
    import numpy as np
    assert np.isfinite(runner.buffer.obs).all()


def test_episodes_in_impossible_states_are_counted_and_reported(tmp_path, capsys):
    text = SPEC.replace("task: {name: fake_point}",
                        "task: {name: fake_point, params: {impossible_every: 2}}")
    history = Runner(load_spec(spec_file(tmp_path, text)), run_dir=tmp_path / "r").run()
    assert history[-1]["impossible_episodes"] >= 3
    assert all(row["eval_impossible"] >= 1 for row in history)   # 3 eval episodes, every other
    err = capsys.readouterr().err
    assert "episodes reached a state out of the physics' reach" in err
    assert "reached a state out of the physics' reach: the point inside a wall" in err
    header = (tmp_path / "r" / rundir.METRICS_FILE).read_text().splitlines()[0].split(",")
    assert header.index("impossible_episodes") == header.index("diverged_episodes") + 2


def test_a_kill_while_a_budget_extension_rewrites_the_spec_leaves_the_run_resumable(
        tmp_path, monkeypatch):
    """The spec record is replaced whole or not at all: a kill mid-write cannot orphan the run."""
    spec = load_spec(spec_file(tmp_path))
    run_dir = tmp_path / "run"
    rundir.prepare(run_dir, spec)
    before = (run_dir / rundir.SPEC_FILE).read_text()

    def killed_after_the_write(fd):
        raise Killed

    monkeypatch.setattr(atomic_file.os, "fsync", killed_after_the_write)
    with pytest.raises(Killed):
        rundir.prepare(run_dir, load_spec(spec_file(tmp_path), ["train.env_steps=400"]))
    monkeypatch.undo()
    assert (run_dir / rundir.SPEC_FILE).read_text() == before
    assert sorted(p.name for p in run_dir.iterdir()) == [rundir.SPEC_FILE]
    rundir.prepare(run_dir, load_spec(spec_file(tmp_path), ["train.env_steps=400"]))
    assert [b["env_steps"] for b in rundir.read_spec(run_dir)["budget_history"]] == [300]


def test_run_files_get_the_permissions_a_plain_write_gives(tmp_path):
    """Atomic writes go through a temporary file; it must not leave them private (0600)."""
    run_dir = tmp_path / "run"
    rundir.prepare(run_dir, load_spec(spec_file(tmp_path)))
    rundir.write_metrics(run_dir, [{"env_steps": 0, "success_rate": 0.0}])
    plain = tmp_path / "plain.txt"
    plain.write_text("x")
    for name in (rundir.SPEC_FILE, rundir.METRICS_FILE):
        assert (run_dir / name).stat().st_mode == plain.stat().st_mode


def test_an_option_added_since_a_run_started_does_not_orphan_it(tmp_path):
    """A run directory written before a new option existed resumes while that option is at its
    default, and is refused when the new spec changes it."""
    import yaml
    spec = load_spec(spec_file(tmp_path))
    run_dir = tmp_path / "run"
    assert rundir.prepare(run_dir, spec) is False
    record = yaml.safe_load((run_dir / rundir.SPEC_FILE).read_text())
    del record["spec"]["agent"]["params"]["critic_layer_norm"]      # as an older symrl wrote it
    (run_dir / rundir.SPEC_FILE).write_text(yaml.safe_dump(record, sort_keys=False))
    rundir.prepare(run_dir, spec)
    changed = load_spec(spec_file(tmp_path), ["agent.params.critic_layer_norm=true"])
    with pytest.raises(DataError, match="critic_layer_norm"):
        rundir.prepare(run_dir, changed)
