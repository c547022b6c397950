"""Every shipped spec validates, proves its symmetry and runs end to end with a tiny budget."""

from pathlib import Path

import pytest

from markers import slow_cases
from symrl import registry, rundir
from symrl.cli import main
from symrl.policy import TrainedPolicy
from symrl.runner import build
from symrl.spec import load_spec

SPECS = sorted(p.stem for p in (Path(__file__).parents[1] / "specs").glob("*.yaml"))
PEG_SPECS = [s for s in SPECS if not s.startswith("cartpole")]
FAST_SPEC = "square_FxyR4"      # the README's first command: the edit loop runs it end to end
# the shipped agents only: test modules register fakes, and which are in depends on the order
SHIPPED_AGENTS = sorted(name for name, plugin in registry.agents().items()
                        if plugin.factory.__module__.startswith("symrl."))
# Both phases, two evaluations and the plot, on as few updates as run them (a tenth per step)
TINY = ["--profile", "quick", "--set", "train.env_steps=40", "--set", "train.demos=2",
        "--set", "train.eval_every=40", "--set", "eval.episodes=1",
        "--set", "train.updates_per_step=0.1", "--quiet"]


@pytest.mark.parametrize("name", slow_cases(SPECS, ["star_FxR5"]))  # its proof takes seconds
def test_shipped_spec_checks(name, capsys):
    assert main(["check", name]) == 0
    assert "proven a symmetry" in capsys.readouterr().out


@pytest.mark.parametrize("name", ["cartpole_swingup_Z2", "square_FxyR4"])
@pytest.mark.parametrize("agent", SHIPPED_AGENTS)
def test_every_agent_builds_on_every_task(name, agent):
    """`--agent A` is a spec's one-flag comparison: each shipped agent must compose with each
    task (SAC-State once failed on cart-pole, whose force has one component)."""
    task, spaces, built = build(load_spec(name, agent=agent))
    assert spaces.action_dim == task.action_layout.dim and built is not None


def test_paper_specs_use_the_papers_demos_and_best_groups():
    expected = {"triangle_R3": ("R3", 100), "square_FxyR4": ("FxyR4", 100),
                "pentagon_R5": ("R5", 200), "hexagon_R6": ("R6", 200), "round_FxyR4": ("FxyR4", 100)}
    for name, (group, demos) in expected.items():
        spec = load_spec(name)
        assert (spec.group.name, spec.train.demos, spec.agent.name) == (group, demos, "rsac_aug_aux")


@pytest.fixture(scope="module")
def runs_root(tmp_path_factory):
    return tmp_path_factory.mktemp("runs")


@pytest.mark.parametrize("name", slow_cases(PEG_SPECS, set(PEG_SPECS) - {FAST_SPEC}))
def test_shipped_peg_spec_runs_end_to_end(name, runs_root, capsys):
    assert main(["run", name, *TINY, "--runs-root", str(runs_root)]) == 0
    run = runs_root / name / "rsac_aug_aux" / "seed0"
    assert (run / "metrics.csv").exists() and (run / "learning_curve.png").exists()
    assert "learning curve" in capsys.readouterr().out
    assert rundir.read_spec(run)["source"] == f"specs/{name}.yaml"     # no install path


@pytest.mark.slow
def test_generalisation_and_replay(runs_root, tmp_path, capsys):
    """The triangle policy evaluated on the pentagon (the paper's study), and its video."""
    run = runs_root / "triangle_R3" / "rsac_aug_aux" / "seed0"
    if not (run / rundir.POLICY_FILE).exists():  # when run on its own
        assert main(["run", "triangle_R3", *TINY, "--runs-root", str(runs_root)]) == 0
    result = TrainedPolicy(run).evaluate(load_spec("pentagon_R5"), episodes=2)
    assert result["episodes"] == 2 and 0.0 <= result["success_rate"] <= 1.0
    assert main(["eval", str(run), "--spec", "pentagon_R5", "-n", "1"]) == 0
    assert "pentagon_R5" in capsys.readouterr().out
    assert main(["replay", str(run), "-o", str(tmp_path / "policy.mp4"),
                 "--width", "96", "--height", "72"]) == 0
    video = Path(capsys.readouterr().out.strip())
    assert video.exists() and video.stat().st_size > 1000


@pytest.mark.slow
def test_the_trace_example_prints_each_step_of_a_hardware_policy(runs_root, capsys, monkeypatch):
    """examples/trace_policy.py, as docs/results/hardware/ uses it: one line per step, to the end."""
    import runpy
    import sys
    run = runs_root / "square_FxyR4_hardware" / "rsac_aug_aux" / "seed0"
    if not (run / rundir.POLICY_FILE).exists():  # when run on its own
        assert main(["run", "square_FxyR4_hardware", *TINY, "--runs-root", str(runs_root)]) == 0
    capsys.readouterr()
    script = Path(__file__).parents[1] / "examples" / "trace_policy.py"
    monkeypatch.setattr(sys, "argv", [str(script), str(run), "--episodes", "1", "--every", "1"])
    runpy.run_path(str(script), run_name="__main__")
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("episode 0: tip starts at")
    steps = [int(line.split()[1]) for line in lines[1:]]
    assert steps == list(range(1, len(steps) + 1)) and 1 <= len(steps) <= 50
    assert all("|f|" in line and "reward" in line for line in lines[1:])
