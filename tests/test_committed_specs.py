"""Every committed run reruns from the resolved spec committed beside it.

`symrl run docs/results/<folder>/<stem>_spec.yaml` must resolve to exactly the spec the run
recorded, and land where the run did, so that it resumes there rather than being refused.  A
record that lacks a key the task or agent has since gained fails here, naming the key: the
record must say which value the run had.
"""

from pathlib import Path

import pytest
import yaml

import fake_plugins  # noqa: F401  (registers the test-only plugins)
from symrl import rundir
from symrl.analysis import _leaves
from symrl.spec import load_spec

RESULTS = Path(__file__).resolve().parent.parent / "docs" / "results"
RECORDS = sorted(RESULTS.glob("**/*_spec.yaml"))


def differences(recorded: dict, resolved: dict) -> list[str]:
    """What a rerun would change, key by key, with the keys the record lacks named as such."""
    old, new = _leaves(recorded), _leaves(resolved)
    return [f"{key}: missing from the record (now {new[key]!r})" if key not in old else
            f"{key}: recorded {old.get(key, '<absent>')!r}, resolves to {new.get(key, '<absent>')!r}"
            for key in sorted(set(old) | set(new)) if old.get(key, KeyError) != new.get(key, KeyError)]


@pytest.mark.parametrize("path", RECORDS, ids=lambda p: str(p.relative_to(RESULTS)))
def test_a_committed_record_reruns_its_run(path, tmp_path):
    record = yaml.safe_load(path.read_text())
    spec = load_spec(str(path))
    assert differences(record["spec"], spec.resolved()) == []
    run = rundir.run_dir_for(spec, tmp_path)
    assert run.relative_to(tmp_path).parts[0] == Path(record["source"]).stem
    run.mkdir(parents=True)
    (run / rundir.SPEC_FILE).write_text(path.read_text())
    assert rundir.prepare(run, spec) is False           # accepted as the same run, not refused


def test_the_results_have_records():
    assert len(RECORDS) > 200


RECORD = """
spec:
  task: {name: fake_point, params: {start_radius: 0.5, max_steps: 30}}
  group: FxyR4
  agent: {name: fake_agent, params: {batch_size: 4, seq_len: 8, lr: 0.001}}
  train: {seed: 3, env_steps: 1000}
  eval: {episodes: 5}
  profile: quick
source: specs/point.yaml
git_revision: null
"""


def test_a_record_keeps_its_values_and_takes_overrides(tmp_path):
    path = tmp_path / "cpu_fake_agent_seed3_spec.yaml"
    path.write_text(RECORD)
    spec = load_spec(str(path))
    assert spec.name == "point" and spec.profile == "quick"
    assert spec.train.env_steps == 1000 and spec.agent.params.seq_len == 8   # quick not re-applied
    assert load_spec(str(path), ["train.seed=4"]).train.seed == 4
    assert load_spec(str(path), profile="quick").train.env_steps == 400     # applied when asked
