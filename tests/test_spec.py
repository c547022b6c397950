"""Spec validation: every error names the file, the dotted key and what was expected."""

import textwrap

import pytest

import fake_plugins  # noqa: F401  (registers the test-only plugins)
from symrl.errors import SpecError
from symrl.spec import load_spec

GOOD = """
task:
  name: fake_point
  params: {start_radius: 0.5}
group: FxyR4
agent:
  name: fake_agent
  params: {batch_size: 8}
train: {env_steps: 1000, seed: 3}
eval: {episodes: 5}
"""


def write(tmp_path, text, name="spec.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return str(path)


def test_a_good_spec_resolves_to_frozen_typed_objects(tmp_path):
    spec = load_spec(write(tmp_path, GOOD))
    assert spec.task.params.start_radius == 0.5 and spec.task.params.max_steps == 30
    assert spec.group.order == 8
    assert spec.agent.params.batch_size == 8 and spec.agent.params.lr == 3e-4
    assert spec.train.env_steps == 1000 and spec.train.seed == 3 and spec.eval.episodes == 5
    assert spec.profile == "paper"
    with pytest.raises(AttributeError):
        spec.train.env_steps = 5  # frozen


def test_inline_group(tmp_path):
    text = GOOD.replace("group: FxyR4", "group:\n  name: mine\n  generators:\n    - [[0, -1], [1, 0]]")
    assert load_spec(write(tmp_path, text)).group.order == 4


def test_overrides_go_through_validation(tmp_path):
    path = write(tmp_path, GOOD)
    spec = load_spec(path, ["train.env_steps=2000", "agent.params.lr=1e-3", "group=R6"])
    assert spec.train.env_steps == 2000 and spec.agent.params.lr == 1e-3 and spec.group.order == 6
    with pytest.raises(SpecError, match=r"train\.env_steps: expected an integer, got str 'many' \(from --set\)"):
        load_spec(path, ["train.env_steps=many"])
    with pytest.raises(SpecError, match="expected KEY=VALUE"):
        load_spec(path, ["train.env_steps"])


def test_profiles(tmp_path):
    path = write(tmp_path, GOOD)
    quick = load_spec(path, profile="quick")
    assert quick.profile == "quick" and quick.train.env_steps == 400
    assert quick.agent.params.seq_len == 32          # the agent has the knob: applied
    assert load_spec(path, ["train.env_steps=7"], profile="quick").train.env_steps == 7  # --set wins


def test_the_cpu_profile_caps_the_step_budget_and_never_raises_it():
    assert load_spec("square_FxyR4", profile="cpu").train.env_steps == 20_000
    assert load_spec("square_FxyR4_hardware", profile="cpu").train.env_steps == 10_000


@pytest.mark.parametrize("edit,message", [
    (("train: {env_steps: 1000, seed: 3}", "train: {env_stepz: 1000}"),
     r"train\.env_stepz: unknown key, did you mean 'env_steps'\?"),
    (("train: {env_steps: 1000, seed: 3}", "train: {env_steps: -5}"),
     r"train\.env_steps: expected a value ≥ 1, got -5"),
    (("train: {env_steps: 1000, seed: 3}", "train: {env_steps: 1.5}"),
     r"train\.env_steps: expected an integer, got float 1.5"),
    (("name: fake_agent", "name: fake_agnt"), r"agent\.name: unknown agent 'fake_agnt', did you mean 'fake_agent'\?"),
    (("name: fake_point", "name: fake_pont"), r"task\.name: unknown task 'fake_pont', did you mean 'fake_point'\?"),
    (("{start_radius: 0.5}", "{start_radius: -1}"), r"task\.params\.start_radius: expected a value > 0.0"),
    (("{start_radius: 0.5}", "{radius: 1}"), r"task\.params\.radius: unknown key"),
    (("{batch_size: 8}", "{batch_size: true}"), r"agent\.params\.batch_size: expected an integer, got bool True"),
    (("group: FxyR4", "group: FxyR44"), r"group: unknown group 'FxyR44', did you mean 'FxyR4'\?"),
    (("group: FxyR4", "group: {name: g, generators: [[[2, 0], [0, 1]]]}"), r"group: generator 0: not orthogonal"),
    (("eval: {episodes: 5}", "evaluation: {episodes: 5}"), r"evaluation: unknown section"),
    (("eval: {episodes: 5}", "profile: fast"), r"profile: unknown profile 'fast'"),
])
def test_errors_name_file_key_and_expectation(tmp_path, edit, message):
    path = write(tmp_path, GOOD.replace(*edit))
    with pytest.raises(SpecError, match=message) as info:
        load_spec(path)
    assert str(info.value).startswith(path) and "\n" not in str(info.value)


def test_missing_section_and_not_a_mapping(tmp_path):
    with pytest.raises(SpecError, match="agent: missing section"):
        load_spec(write(tmp_path, "task: {name: fake_point}\ngroup: R4\n"))
    with pytest.raises(SpecError, match="expected a mapping"):
        load_spec(write(tmp_path, "- 1\n- 2\n"))
    with pytest.raises(SpecError, match="no such spec file"):
        load_spec(str(tmp_path / "missing.yaml"))


def test_agent_switch_resets_params(tmp_path):
    spec = load_spec(write(tmp_path, GOOD), agent="fake_agent")
    assert spec.agent.params.batch_size == 32
