"""A group that is not a symmetry of the task is refused by every entry point that trains, as
`symrl check` refuses it, before anything is trained or written (issue 47, point 0)."""

import pytest

from symrl import runner, sweep
from symrl.cli import main
from symrl.errors import SymmetryError
from symrl.groups import load_group
from symrl.runner import Runner
from symrl.spec import load_spec

# the two: each trained to the end with exit 0 while `symrl check` refused it
WRONG = [("square_FxyR4", "R3"), ("hexagon_R6", "FxyR4")]


def one_line_exit_2(capsys, argv: list[str]) -> str:
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    err = captured.err.strip()
    assert err.startswith("symrl: ") and "\n" not in err, err
    return err


@pytest.mark.parametrize("spec,group", WRONG)
def test_run_refuses_the_group_check_refuses_with_the_same_line(tmp_path, capsys, spec, group):
    runs = tmp_path / "runs"
    check = one_line_exit_2(capsys, ["check", spec, "--set", f"group={group}"])
    run = one_line_exit_2(capsys, ["run", spec, "--set", f"group={group}", "--profile", "quick",
                                   "--runs-root", str(runs)])
    assert run == check and f"group {group} is not a symmetry" in run and f"{spec}.yaml" in run
    assert not runs.exists()


def test_sweep_refuses_a_wrong_grid_point_before_any_worker_starts(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(sweep, "run_local", lambda *args: pytest.fail("a worker started"))
    runs = tmp_path / "runs"
    err = one_line_exit_2(capsys, ["sweep", "square_FxyR4", "hexagon_R6", "--set", "group=FxyR4",
                                   "--seeds", "0-1", "--profile", "quick", "--runs-root", str(runs)])
    assert "hexagon_R6.yaml" in err and "group FxyR4 is not a symmetry" in err
    assert not runs.exists()


def test_sweep_with_right_groups_reaches_its_workers(tmp_path, capsys, monkeypatch):
    started = []
    monkeypatch.setattr(sweep, "run_local", lambda grid, workers: started.extend(grid) or [])
    assert main(["sweep", "square_FxyR4", "hexagon_R6", "--seeds", "0-1", "--profile", "quick",
                 "--runs-root", str(tmp_path / "runs")]) == 0
    assert [(job.spec, job.seed) for job in started] == [
        ("square_FxyR4", 0), ("square_FxyR4", 1), ("hexagon_R6", 0), ("hexagon_R6", 1)]


@pytest.mark.parametrize("agent", [None, "sac_state"])   # sac_state trains with the trivial group
@pytest.mark.parametrize("spec,group", WRONG)
def test_runner_and_build_refuse(tmp_path, spec, group, agent):
    wrong = load_spec(spec, [f"group={group}"], profile="quick", agent=agent)
    runs = tmp_path / "runs"
    with pytest.raises(SymmetryError, match=f"{spec}.yaml: .*group {group} is not a symmetry"):
        runner.build(wrong)
    with pytest.raises(SymmetryError, match=f"{spec}.yaml: .*group {group} is not a symmetry"):
        Runner(wrong, runs_root=runs, quiet=True)
    assert not runs.exists()


def test_build_with_the_right_group_keeps_its_proven_spaces():
    task, spaces, _ = runner.build(load_spec("square_FxyR4", profile="quick"))
    assert spaces.group is load_group("FxyR4") and spaces.rho_obs.shape == (8, 9, 9)
    assert spaces.return_bounds == task.return_bounds
    _, state_spaces, _ = runner.build(load_spec("square_FxyR4", profile="quick", agent="sac_state"))
    assert state_spaces.group.name == "trivial"
