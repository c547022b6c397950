"""Malformed specs generated from the shipped ones: every case is accepted, or refused in one line
that names the file and the section, with exit code 2.  Never a traceback, never a hang."""

import contextlib
import copy
import io
import math
import time

import pytest
import yaml

from markers import slow_cases
from symrl.cli import main
from symrl.spec import find_spec_file

REPLACEMENTS = ["x", math.nan, 1e30, -1, [1], {"a": 1}, None, 10 ** 30]
SHIPPED = ["cross_FxyR4", "square_FxyR4", "round_FxyR4", "cartpole_balance_Z2"]


def _paths(node, prefix=()):
    """Every key and list index below `node`, as paths, leaves and inner nodes alike."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, child in items:
        yield prefix + (key,), child
        yield from _paths(child, prefix + (key,))


def _at(data, path):
    for key in path[:-1]:
        data = data[key]
    return data


def malformed(data):
    """(label, section, spec data): every scalar replaced, every key dropped, a key added."""
    for path, value in _paths(data):
        if not isinstance(value, (dict, list)):
            for new in REPLACEMENTS:
                case = copy.deepcopy(data)
                _at(case, path)[path[-1]] = new
                yield f"{path} = {new!r}", path[0], case
        if isinstance(path[-1], str):
            case = copy.deepcopy(data)
            del _at(case, path)[path[-1]]
            yield f"drop {path}", path[0], case
        if isinstance(value, dict):
            case = copy.deepcopy(data)
            _at(case, path + ("x",))["bogus_key"] = 1
            yield f"add {path}.bogus_key", path[0], case


@pytest.mark.parametrize("name", slow_cases(SHIPPED, ["round_FxyR4"]))
def test_every_malformed_variant_is_one_line_and_exit_2(tmp_path, name):
    data = yaml.safe_load(find_spec_file(name).read_text())
    path = tmp_path / f"{name}.yaml"
    with contextlib.redirect_stdout(io.StringIO()):   # imports and caches: not the cases' time
        assert main(["check", name]) == 0
    failures, cases = [], 0
    for label, section, case in malformed(data):
        cases += 1
        path.write_text(yaml.safe_dump(case))
        err, out = io.StringIO(), io.StringIO()
        started = time.perf_counter()
        try:
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
                code = main(["check", str(path)])
        except Exception as exc:  # the very thing this test exists to catch
            failures.append(f"{label}: {type(exc).__name__}: {exc}")
            continue
        elapsed = time.perf_counter() - started
        message = err.getvalue().strip()
        if code == 2:
            if "\n" in message or not message.startswith(f"symrl: {path}: ") or \
                    (section not in message and section != "description"):
                failures.append(f"{label}: {message!r}")
        elif code != 0:
            failures.append(f"{label}: exit {code}")
        if elapsed > 10:
            failures.append(f"{label}: {elapsed:.1f} s")
    assert cases > 80
    assert not failures, "\n".join(failures[:20])


@pytest.mark.parametrize("key,value,expected", [
    ("train.env_steps", 10 ** 12, "≤ 100,000,000"),
    ("train.demos", 10 ** 9, "≤ 100,000"),
    ("eval.episodes", 10 ** 6, "≤ 10,000"),
    ("agent.params.batch_size", 10 ** 30, "at most 2147483647"),
    ("agent.params.lr", ".inf", "finite"),
])
def test_absurd_counts_are_refused_with_the_cap(capsys, key, value, expected):
    assert main(["check", "square_FxyR4", "--set", f"{key}={value}"]) == 2
    message = capsys.readouterr().err
    assert key in message and expected in message


def test_a_description_must_be_a_string(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    data = yaml.safe_load(find_spec_file("square_FxyR4").read_text())
    path.write_text(yaml.safe_dump({**data, "description": ["a", "list"]}))
    assert main(["check", str(path)]) == 2
    assert "description: expected a string" in capsys.readouterr().err
