"""Data never runs code: hostile group entries, specs and run directories are refused in one line,
quickly, and leave no trace (the file each payload tries to create never appears)."""

import os
import pickle
import textwrap
import time

import jax
import numpy as np
import pytest

import fake_plugins  # noqa: F401  (registers the test-only plugins)
from symrl import checkpoint, registry, rundir
from symrl.cli import main
from symrl.errors import DataError
from symrl.runner import Runner
from symrl.spec import load_spec

SPEC = """
task: {name: fake_point}
group: FxyR4
agent: {name: sac_obs, params: {batch_size: 8}}
train: {env_steps: 40, demos: 0, warmup_steps: 20, eval_every: 20, checkpoint_every: 20}
eval: {episodes: 1}
"""


def payloads(marker):
    """Expressions that would create `marker` if anything evaluated them."""
    touch = f"__import__('os').system('touch {marker}')"
    return [
        f"sqrt.__globals__['__builtins__']['__import__']('os').system('touch {marker}')",
        f"({touch}) * 0 + 1",
        touch,
        f"(lambda: {touch})()",
        f"1 if {touch} else 1",
        f"[{touch} for _ in [1]][0]",
        f"cos(x={touch})",
        "sqrt.__class__",
        "pi.__dict__",
        "'1'",
        "10**10**10",
        "Rational(1,2)**10**10",
        "sqrt(2)**(10**8)",
        "2**(1/2)",
        "(" * 200 + "1" + ")" * 200,
        "-" * 300 + "1",
        "sqrt(" * 40 + "2" + ")" * 40,
        "Rational(10**40, 3)",
        "9" * 300,
        "Integer(" + "9" * 20 + ")",
    ]


@pytest.fixture(autouse=True, scope="module")
def plugins_imported():
    """Importing every plugin once takes seconds; the time limit is for the refusal itself."""
    registry.tasks()


def one_line_exit_2(capsys, argv):
    started = time.perf_counter()
    code = main(argv)
    elapsed = time.perf_counter() - started
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert code == 2, (argv, captured)
    assert err.startswith("symrl: ") and "\n" not in err and "Traceback" not in err
    assert elapsed < 2.0, (argv, elapsed)
    return err


@pytest.mark.parametrize("index", range(len(payloads("x"))))
def test_a_hostile_group_file_entry_runs_nothing(tmp_path, capsys, index):
    marker = tmp_path / "pwned"
    entry = payloads(marker)[index]
    path = tmp_path / "evil.yaml"
    path.write_text(f"name: evil\ngenerators:\n  - [[{entry!r}, 0], [0, 1]]\n")
    err = one_line_exit_2(capsys, ["group", "check", str(path)])
    assert str(path) in err and "generator 0 row 0 column 0" in err
    assert not marker.exists()


@pytest.mark.parametrize("index", range(len(payloads("x"))))
def test_a_hostile_inline_group_in_a_spec_runs_nothing(tmp_path, capsys, index):
    marker = tmp_path / "pwned"
    entry = payloads(marker)[index]
    spec = tmp_path / "evil_spec.yaml"
    spec.write_text("task: {name: fake_point}\nagent: {name: fake_agent}\n"
                    f"group:\n  name: x\n  generators:\n    - [[{entry!r}, 0], [0, 1]]\n")
    err = one_line_exit_2(capsys, ["check", str(spec)])
    assert str(spec) in err and "group" in err
    assert not marker.exists()


def test_exact_entries_still_parse(tmp_path, capsys):
    path = tmp_path / "r5.yaml"
    path.write_text("name: r5\ngenerators:\n  - [['cos(2*pi/5)', '-sin(2*pi/5)'],"
                    " ['sin(2*pi/5)', 'cos(2*pi/5)']]\n")
    assert main(["group", "check", str(path)]) == 0
    assert "order 5" in capsys.readouterr().out


class _Payload:
    """What a crafted pickle would do on load: create a file."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return os.system, (f"touch {self.marker}",)


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory):
    root = tmp_path_factory.mktemp("security")
    spec_path = root / "point.yaml"
    spec_path.write_text(textwrap.dedent(SPEC))
    runner = Runner(load_spec(str(spec_path)), runs_root=root / "runs", quiet=True)
    runner.run()
    return spec_path, runner.run_dir


def copy_run(run_dir, to):
    to.mkdir()
    for name in (rundir.SPEC_FILE, rundir.METRICS_FILE):
        (to / name).write_bytes((run_dir / name).read_bytes())
    return to


def crafted_npz(path, marker):
    """An .npz whose only array is a pickled object: np.load runs it only with allow_pickle."""
    with open(path, "wb") as f:
        np.savez(f, **{checkpoint.TREE_ENTRY: np.array([_Payload(marker)], dtype=object)})


def commands(kind, spec_path, run):
    return {"eval": ["eval", str(run), "-n", "1"],
            "replay": ["replay", str(run), "-o", str(run / "video.mp4")],
            "resume": ["run", str(spec_path), "--run-dir", str(run)]}[kind]


@pytest.mark.parametrize("kind", ["eval", "replay", "resume"])
@pytest.mark.parametrize("name", rundir.LEGACY_PICKLES)
def test_a_pickle_in_a_run_directory_is_refused_unread(tmp_path, capsys, finished_run, kind, name):
    spec_path, run_dir = finished_run
    marker = tmp_path / "pwned"
    run = copy_run(run_dir, tmp_path / "run")
    (run / name).write_bytes(pickle.dumps({"agent_state": _Payload(marker)}))
    err = one_line_exit_2(capsys, commands(kind, spec_path, run))
    assert name in err and "pickle" in err
    assert not marker.exists()


@pytest.mark.parametrize("kind", ["eval", "replay", "resume"])
def test_a_crafted_npz_in_a_run_directory_is_refused_unread(tmp_path, capsys, finished_run, kind):
    spec_path, run_dir = finished_run
    marker = tmp_path / "pwned"
    run = copy_run(run_dir, tmp_path / "run")
    target = rundir.CHECKPOINT_FILE if kind == "resume" else rundir.POLICY_FILE
    crafted_npz(run / target, marker)
    err = one_line_exit_2(capsys, commands(kind, spec_path, run))
    assert target in err and "unreadable" in err
    assert not marker.exists()


@pytest.mark.parametrize("tree", [
    b"not json", b'{"format": "other"}', b'{"format": "symrl-checkpoint-1", "payload": {"array": "nope"}}',
    b'{"format": "symrl-checkpoint-1", "payload": {"code": "os.system"}}',
    b'{"format": "symrl-checkpoint-1", "payload": ' + b'{"list": [' * 5000 + b']}' * 5000 + b'}',
    b'{"format": "symrl-checkpoint-1", "payload": {"dict": {"agent_state": {"value": 1}}}}',
])
def test_a_malformed_checkpoint_is_a_one_line_error(tmp_path, capsys, finished_run, tree):
    spec_path, run_dir = finished_run
    run = copy_run(run_dir, tmp_path / "run")
    with open(run / rundir.CHECKPOINT_FILE, "wb") as f:
        np.savez(f, **{checkpoint.TREE_ENTRY: np.frombuffer(tree, np.uint8)})
    err = one_line_exit_2(capsys, commands("resume", spec_path, run))
    assert rundir.CHECKPOINT_FILE in err


def test_checkpoints_round_trip_every_kind_of_value(tmp_path):
    rng = np.random.RandomState(3)
    payload = {"z": np.arange(3, dtype=np.int16), "a": [1, 2.5, "s", None, True],
               "t": (np.float32(1.5), {"k": np.zeros((2, 0))}), "big": 2 ** 100,
               "rs": rng.get_state(), "pcg": np.random.default_rng(1).bit_generator.state}
    checkpoint.save(tmp_path / "c.npz", payload)
    back = checkpoint.load(tmp_path / "c.npz")
    assert list(back) == list(payload)                       # key order kept
    assert back["z"].dtype == np.int16 and back["a"] == payload["a"] and back["big"] == 2 ** 100
    assert back["t"][0] == np.float32(1.5) and isinstance(back["t"][0], np.float32)
    restored = np.random.RandomState()
    restored.set_state(back["rs"])
    assert restored.randint(1 << 30) == rng.randint(1 << 30)
    assert not list(tmp_path.glob(".*tmp"))


def test_an_agent_state_comes_back_in_its_own_structure(finished_run):
    spec_path, run_dir = finished_run
    runner = Runner(load_spec(str(spec_path)), run_dir=run_dir, quiet=True)
    stored = checkpoint.load(run_dir / rundir.CHECKPOINT_FILE)["agent_state"]
    template = runner.agent.init(jax.random.PRNGKey(1))
    state = checkpoint.restructure(stored, template, "here")
    assert jax.tree_util.tree_structure(state) == jax.tree_util.tree_structure(template)
    with pytest.raises(DataError, match="does not match this agent"):
        checkpoint.restructure({"actor": stored["actor"]}, template, "here")


def test_an_entry_that_asks_for_a_huge_exact_computation_is_stopped(tmp_path, capsys, monkeypatch):
    """Within the grammar, yet its exact orthogonality test would expand a 7-term sum to the
    16th power: the CPU limit answers in one line instead of a hang."""
    from symrl import groups
    monkeypatch.setattr(groups, "PROOF_SECONDS", 1.0)
    s = "(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7)+sqrt(11)+sqrt(13))"
    entry = f"1 + ({s}+1)**16 - ({s}**2+2*{s}+1)**8"
    path = tmp_path / "heavy.yaml"
    path.write_text(f"name: heavy\ngenerators:\n  - [[{entry!r}, 0], [0, 1]]\n")
    started = time.process_time()
    assert main(["group", "check", str(path)]) == 2
    assert time.process_time() - started < 5.0
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and str(path) in err and "exceeded 1 s of CPU time" in err
