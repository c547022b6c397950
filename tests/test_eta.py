"""What a run will cost (symrl.eta): the arithmetic, and the lines a run prints."""

import textwrap

import pytest

import fake_plugins  # noqa: F401  (registers the test-only plugins)
from symrl import eta
from symrl.runner import Runner
from symrl.spec import load_spec


def test_the_work_left_costs_its_updates_and_its_env_steps():
    work = eta.Work(phase1_updates=1000, phase2_env_steps=2000, updates_per_step=1.0,
                    evaluations=3, eval_episodes=10, max_episode_steps=200)
    phase1, phase2 = work.seconds(eta.Rates(update_s=0.05, step_s=0.002))
    assert phase1 == pytest.approx(50.0)
    assert phase2 == pytest.approx(2000 * 0.05 + (2000 + 3 * 10 * 200) * 0.002)


def test_evaluations_left_count_the_multiples_and_the_budget():
    assert eta.evaluations_left(0, 20000, 1000) == 21
    assert eta.evaluations_left(19000, 20000, 1000) == 2
    assert eta.evaluations_left(2500, 3000, 1000) == 2      # 2500 (a resumed budget), 3000
    assert eta.evaluations_left(10 ** 18, 20000, 1000) == 0  # all done


@pytest.mark.parametrize("seconds,text", [(40.2, "40 s"), (1320, "22 min"), (7500, "2 h 05 min")])
def test_durations_read_at_a_glance(seconds, text):
    assert eta.duration(seconds) == text


def _point_spec(tmp_path, env_steps: int) -> str:
    spec = tmp_path / "point.yaml"
    spec.write_text(textwrap.dedent(f"""
        task: {{name: fake_point}}
        group: FxyR4
        agent: {{name: sac_obs, params: {{batch_size: 16}}}}
        train: {{env_steps: {env_steps}, demos: 0, warmup_steps: 60, eval_every: 100}}
        eval: {{episodes: 2}}
    """))
    return str(spec)


def test_a_run_says_once_what_it_will_cost_and_its_lines_carry_an_eta(tmp_path, capsys):
    history = Runner(load_spec(_point_spec(tmp_path, 300)), run_dir=tmp_path / "r").run()
    err = capsys.readouterr().err
    assert err.count("estimated wall time of the whole run on this machine:") == 1
    evals = [line for line in err.splitlines() if line.startswith("eval @")]
    assert len(evals) == 4 and all(", ETA " in line for line in evals[1:])
    estimated = {row["estimated_wall_time_s"] for row in history[1:]}   # said once, then kept
    assert len(estimated) == 1 and estimated.pop() > 0


def test_a_task_that_drives_a_robot_is_never_probed(tmp_path, capsys):
    runner = Runner(load_spec(_point_spec(tmp_path, 200)), run_dir=tmp_path / "r")
    made = []
    runner.task.simulated = False
    runner.task.make_env = lambda *args: made.append(args)
    runner.run()
    assert made == []
    assert "its env steps not timed (not a simulation)" in capsys.readouterr().err
