"""What a run prints: plain lines when stderr is a pipe or a file, a bar on a terminal, nothing
with --quiet."""

import csv
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import fake_plugins  # noqa: F401  (registers the test-only plugins)
from symrl import runlog
from symrl.runlog import RunLogger
from symrl.spec import load_spec

TESTS = Path(__file__).parent
SPEC = """
task: {name: fake_point}
group: FxyR4
agent: {name: sac_obs, params: {batch_size: 8, hidden: [16, 16]}}
train: {env_steps: 60, demos: 4, eval_every: 30, checkpoint_every: 4}
eval: {episodes: 1}
"""
ETA = r", ETA \d+ (s|min|h \d\d min)"
EVAL_LINE = re.compile(r"^eval @ \d+ env steps: success \d\.\d\d, length \d+\.\d, "
                       rf"return -?\d+\.\d\d, \d+ s{ETA}$")
PHASE1_LINE = re.compile(rf"^phase 1: (\d+)/(\d+) updates \((\d+) %\), \d+ s({ETA})?$")
ESTIMATE_LINE = re.compile(r"^estimated wall time of the whole run on this machine: .+ \(phase 1 .+ "
                           r"to go, phase 2 .+\)")


@pytest.fixture
def spec_path(tmp_path) -> Path:
    path = tmp_path / "point.yaml"
    path.write_text(textwrap.dedent(SPEC))
    return path


@pytest.mark.slow
def test_a_piped_run_prints_a_line_per_evaluation_and_per_phase1_tenth(tmp_path, spec_path):
    env = {**os.environ, "SYMRL_PLUGINS": "fake_plugins",
           "PYTHONPATH": os.pathsep.join(filter(None, [str(TESTS), os.environ.get("PYTHONPATH")]))}
    done = subprocess.run([sys.executable, "-m", "symrl.cli", "run", str(spec_path),
                           "--runs-root", str(tmp_path), "--run-dir", str(tmp_path / "run")],
                          env=env, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    lines = done.stderr.splitlines()
    assert "\r" not in done.stderr and "step/s" not in done.stderr    # no progress bar
    assert re.match(r"^phase 1: 4 demonstrations, \d+ steps$", lines[0])
    tenths = [PHASE1_LINE.match(line) for line in lines if PHASE1_LINE.match(line)]
    assert [int(m[3]) for m in tenths] == list(range(10, 101, 10))
    assert tenths[-1][1] == tenths[-1][2]
    assert all(m[4] for m in tenths[1:])                 # an ETA once two stretches are timed
    assert len([line for line in lines if ESTIMATE_LINE.match(line)]) == 1
    evals = [line for line in lines if line.startswith("eval @")]
    with open(tmp_path / "run" / "metrics.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(evals) == len(rows) >= 3 and all(EVAL_LINE.match(line) for line in evals), evals
    assert f"eval @ {rows[-1]['env_steps']} env steps" in evals[-1]


def _log_a_little(logger: RunLogger) -> None:
    for done in range(1, 11):
        logger.phase1(done, 10, {}, 1.0)
    logger.evaluation({"env_steps": 30, "success_rate": 0.5, "mean_length": 12.0,
                       "mean_return": 0.5, "wall_time_s": 7.2})


def test_quiet_prints_nothing(tmp_path, spec_path, capsys):
    with RunLogger(tmp_path, load_spec(str(spec_path)), 0, quiet=True) as logger:
        _log_a_little(logger)
    assert capsys.readouterr().err == ""


def test_on_a_terminal_the_evaluation_line_prints_under_the_bar(tmp_path, spec_path, capsys,
                                                                monkeypatch):
    monkeypatch.setattr(runlog, "wants_bar", lambda: True)
    with RunLogger(tmp_path, load_spec(str(spec_path)), 0, quiet=False) as logger:
        assert not logger.bar.disable
        _log_a_little(logger)
    err = capsys.readouterr().err
    assert "eval @ 30 env steps: success 0.50, length 12.0, return 0.50, 7 s\n" in err
    assert "updates (" not in err      # the bar shows phase 1; no tenth lines
