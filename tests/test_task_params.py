"""Every task option acts or is refused (issue 47, point 2).

Each parameter of every task this repository registers is set, one at a time, away from its
default to a valid other value.  Then something observable changes, or the config is refused
by a one-line SpecError that names the key (the refusals expected are listed, with why).
Observable: the task's layouts, step limit and return bounds, its MuJoCo model, three short
rollouts (the scripted expert's episode and a constant push each way) and which commands the
hardware env's safety guard refuses.  A parameter that acts only with another one is walked
again from the setting that enables it.
"""

from __future__ import annotations

import dataclasses
import pickle
import typing
from functools import cache
from typing import Any, Callable, Literal

import numpy as np
import pytest

from symrl import registry
from symrl.config import build
from symrl.errors import SpecError
from symrl.tasks.peg_in_hole.config import SIMULATION_ONLY, ShapeConfig
from symrl.tasks.peg_in_hole.safety import SafetyFault

# The tasks this repository ships: a test double such as fake_point registers only when another
# test module imports it, so walking it would make the cases depend on the collection order.
TASKS = sorted(name for name, plugin in registry.tasks().items()
               if plugin.factory.__module__.startswith("symrl."))
PUSH_STEPS = 20
SQUARE = [[0.02, 0.02], [-0.02, 0.02], [-0.02, -0.02], [0.02, -0.02]]
RHOMBUS = [[0.025, 0.0], [0.0, 0.02], [-0.025, 0.0], [0.0, -0.02]]
PIECE = [[0.02, 0.0], ["0.012", "0.008"]]   # one piece of an 8-point star under R4
CUSTOM = {"part": "custom"}


def shape_keys() -> tuple[str, ...]:
    return tuple(f"shape.{f.name}" for f in dataclasses.fields(ShapeConfig))


# task → setting → (its params, the keys walked from it); "defaults" walks every key.
SETTINGS: dict[str, dict[str, tuple[dict, tuple[str, ...] | None]]] = {
    "peg_in_hole": {
        "hidden_state": ({"hidden_state": True}, ("hole_error_m", "wrist_friction_nm", "demonstrator")),
        "searcher": ({"hidden_state": True, "demonstrator": "searcher"}, ("expert_style",)),
        "polygon": ({**CUSTOM, "shape": {"kind": "polygon"}}, shape_keys()),
        "circle": ({**CUSTOM, "shape": {"kind": "circle"}}, shape_keys()),
        "outline": ({**CUSTOM, "shape": {"kind": "outline", "vertices": RHOMBUS}}, ("shape.vertices",)),
        "symmetric": ({**CUSTOM, "shape": {"kind": "symmetric", "group": "R4", "vertices": PIECE}},
                      ("shape.vertices", "shape.group")),
    },
}
# Where the rule below (flip, next choice, +1, x1.5) gives no valid or no telling value.
OTHER = {
    "insertion_depth_m": 0.02,     # x1.5 lies below the hole's bottom
    "step_xy_m": 0.005,            # x1.5 exceeds safety.max_step_m
    "allowed_distance_m": 0.06,    # x1.5 reaches past the safety workspace
    "calibration": "robot.yaml",
    "shape.vertices": SQUARE,
    "shape.group": "FxyR4",
}
_SHAPE_ELSEWHERE = "shape.vertices and shape.group are for kinds outline and symmetric"
# (task, setting) → the keys refused from there, and why.
REFUSED: dict[tuple[str, str], dict[str, str]] = {
    ("peg_in_hole", "defaults"): {
        "shape": "needs part: custom",
        "hole_error_m": "acts only with hidden_state",
        "wrist_friction_nm": "acts only with hidden_state",
        "demonstrator": "the searcher acts only with hidden_state",
    },
    ("peg_in_hole", "searcher"): {"expert_style": "only the scripted expert reads it"},
    ("peg_in_hole_hardware", "defaults"): {
        "shape": "needs part: custom",
        "hole_error_m": "acts only with hidden_state",
        "wrist_friction_nm": "acts only with hidden_state",
        "demonstrator": "the searcher acts only with hidden_state",
        "hidden_state": "not implemented on the hardware task: its reset puts the hole at the origin",
        "calibration": "only used with backend ur",
    },
    ("peg_in_hole", "polygon"): dict.fromkeys(("shape.radius", "shape.segments"), "circle only")
    | dict.fromkeys(("shape.vertices", "shape.group"), _SHAPE_ELSEWHERE),
    ("peg_in_hole", "circle"): dict.fromkeys(("shape.sides", "shape.inradius", "shape.rotation_deg"),
                                             "polygon only")
    | dict.fromkeys(("shape.vertices", "shape.group"), _SHAPE_ELSEWHERE),
}
# Keys not walked here, and why.
NOT_WALKED = {
    ("peg_in_hole_hardware", "backend"): "ur needs a robot (a calibration file and ur_rtde): "
    "test_ur_backend.py runs the task on a fake one, test_robot_backend.py refuses it alone (naming "
    "params.calibration), and the test below what only the simulation reads",
}


def leaf_keys(cls: type, prefix: str = "") -> list[str]:
    """The config's dotted keys; a field whose default is itself a config is walked into."""
    keys = []
    for f in dataclasses.fields(cls):
        if dataclasses.is_dataclass(f.default_factory):
            keys += leaf_keys(f.default_factory, f"{prefix}{f.name}.")
        else:
            keys.append(prefix + f.name)
    return keys


def settings(task: str) -> dict[str, tuple[dict, tuple[str, ...] | None]]:
    return {"defaults": ({}, None), **SETTINGS.get(task, {})}


def cases() -> list[tuple[str, str, str]]:
    return [(task, setting, key) for task in TASKS for setting, (_, keys) in settings(task).items()
            for key in keys or leaf_keys(registry.get_task(task).config)
            if (task, key) not in NOT_WALKED]


def setting_params(task: str, setting: str) -> dict:
    return settings(task)[setting][0]


def declared(cls: type, key: str) -> tuple[Any, Any]:
    """(type hint, default) of a dotted key, through nested configs (optional ones included)."""
    head, _, rest = key.partition(".")
    f = next(f for f in dataclasses.fields(cls) if f.name == head)
    hint = typing.get_type_hints(cls)[head]
    if rest:
        inner = f.default_factory if dataclasses.is_dataclass(f.default_factory) else next(
            a for a in typing.get_args(hint) if dataclasses.is_dataclass(a))
        return declared(inner, rest)
    return hint, f.default_factory() if f.default is dataclasses.MISSING else f.default


def current(params: dict, cls: type, key: str) -> Any:
    """The key's value in a setting's params, else its declared default."""
    node: Any = params
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return declared(cls, key)[1]
        node = node[part]
    return node


def other_value(hint: Any, value: Any, key: str) -> Any:
    """A valid value other than `value`, in the plain form a spec writes."""
    if key in OTHER:
        return OTHER[key]
    options = [a for a in typing.get_args(hint) if a is not type(None)]
    if hint is bool:
        return not value
    if typing.get_origin(hint) is Literal:
        return next(a for a in options if a != value)
    if hint is int:
        return value + 1
    if hint is float:
        return value * 1.5 if value else 0.5
    if typing.get_origin(hint) is tuple:
        return [v * 1.5 for v in value]
    if value is None and len(options) == 1 and dataclasses.is_dataclass(options[0]):
        return {}   # the nested config at its defaults
    raise LookupError(f"{key}: no rule gives another value for {hint}; add one to OTHER")


def with_key(params: dict, key: str, value: Any) -> dict:
    """A copy of nested `params` with the dotted `key` set."""
    head, _, rest = key.partition(".")
    inner = params.get(head) if isinstance(params.get(head), dict) else {}
    return {**params, head: with_key(inner, rest, value) if rest else value}


def make(task: str, params: dict) -> Any:
    plugin = registry.get_task(task)
    return plugin.factory(build(plugin.config, params, "task.params", "walk"))


def rollout(env: Any, policy: Callable[[Any], np.ndarray], steps: int) -> tuple:
    """The observations, rewards, discounts and step types of up to `steps` steps."""
    timesteps = [env.reset()]
    while not timesteps[-1].last() and len(timesteps) <= steps:
        timesteps.append(env.step(policy(env)))
    return (np.array([t.observation for t in timesteps]),
            np.array([t.reward or 0.0 for t in timesteps[1:]]),
            np.array([t.discount for t in timesteps[1:]]), tuple(t.step_type for t in timesteps))


def guard_refusals(env: Any) -> tuple[bool, ...]:
    """Which of a ladder of commands the env's safety guard refuses.  The hardware task's hard
    limits lie beyond what its own limits let an episode reach, so only commands meet them."""
    guard = getattr(getattr(env, "backend", None), "guard", None)
    if guard is None:
        return ()
    ladder = np.linspace(0.0, 0.3, 61)
    probes = ([(guard.check_target, [r, 0.0, 0.0]) for r in ladder]
              + [(guard.check_target, [0.0, 0.0, z]) for z in np.r_[-ladder, ladder]]
              + [(guard.check_step, [s / 10, 0.0, 0.0]) for s in ladder]
              + [(guard.check_force, [f * 1000, 0.0, 0.0]) for f in ladder])
    refused = []
    for check, command in probes:
        try:
            check(np.array(command))
            refused.append(False)
        except SafetyFault:
            refused.append(True)
        guard.rearm()
    return tuple(refused)


def observe(task: Any) -> dict[str, Any]:
    """What a user of the task can observe, by aspect."""
    seen = {"layouts": (repr(task.obs_layout), repr(task.action_layout)),
            "max_episode_steps": task.max_episode_steps, "return_bounds": task.return_bounds(0.99)}
    if hasattr(task, "mjcf_model"):
        seen["model"] = task.mjcf_model.to_xml_string()
    expert = task.expert(0)
    if expert is not None:
        seen["expert"] = rollout(task.make_env(0), expert, task.max_episode_steps)
    for sign in (1.0, -1.0):
        env = task.make_env(0)
        push = np.full(env.action_spec().shape, sign)
        seen[f"push {sign:+g}"] = rollout(env, lambda _: push, PUSH_STEPS)
    seen["guard"] = guard_refusals(task.make_env(0))
    return seen


def changed(before: dict[str, Any], after: dict[str, Any]) -> list[str]:
    return [k for k in before.keys() | after.keys()
            if pickle.dumps(before.get(k)) != pickle.dumps(after.get(k))]


@cache
def observed_at(task: str, setting: str) -> dict[str, Any]:
    return observe(make(task, setting_params(task, setting)))


def test_the_walk_covers_the_shipped_tasks():
    assert {"peg_in_hole", "peg_in_hole_hardware", "cartpole"} <= set(TASKS)


@pytest.mark.parametrize("task, setting", [(t, s) for t in TASKS for s in settings(t)])
def test_what_is_observed_is_reproducible(task, setting):
    """Otherwise every option would seem to act."""
    assert changed(observed_at(task, setting), observe(make(task, setting_params(task, setting)))) == []


@pytest.mark.parametrize("task, setting, key", cases())
def test_every_option_acts_or_is_refused_naming_its_key(task, setting, key):
    params = setting_params(task, setting)
    cls = registry.get_task(task).config
    value = other_value(declared(cls, key)[0], current(params, cls, key), key)
    moved = with_key(params, key, value)
    refusal = REFUSED.get((task, setting), {}).get(key)
    if refusal is not None:
        with pytest.raises(SpecError) as caught:
            make(task, moved)
        message = str(caught.value)
        assert f"task.params.{key}:" in message and "\n" not in message, message
        return
    assert changed(observed_at(task, setting), observe(make(task, moved))), \
        f"{task}: {key}: {value!r} changes nothing observable; make it act or refuse it"


@pytest.mark.parametrize("key", SIMULATION_ONLY)
def test_backend_ur_refuses_what_only_the_simulation_reads(key):
    cls = registry.get_task("peg_in_hole_hardware").config
    value = other_value(declared(cls, key)[0], current({}, cls, key), key)
    with pytest.raises(SpecError, match=rf"task\.params\.{key}: simulation only"):
        build(cls, {"backend": "ur", "calibration": "robot.yaml", key: value}, "task.params", "walk")
