"""The command line: outputs, one-line errors and exit codes."""

import pytest

import fake_plugins  # noqa: F401  (registers the test-only plugins)
from symrl.cli import build_parser, main

ORDERS = {"Fxy": 4, "R5": 5, "FxyR4": 8, "FxyR6": 12, "FxR3": 6, "Fx": 2, "R3": 3, "D6": 12,
          "Fxy*R4": 8, "Z2": 2}


@pytest.mark.parametrize("name,order", sorted(ORDERS.items()))
def test_group_check_prints_the_order(capsys, name, order):
    assert main(["group", "check", name]) == 0
    out = capsys.readouterr().out
    assert f"order {order}\n" in out and f"name {name}" in out and "abelian" in out
    assert out.count("\n  ") == order  # one line per element


def test_group_check_of_a_file(tmp_path, capsys):
    path = tmp_path / "mine.yaml"
    path.write_text("name: mine\ngenerators:\n  - [[0, -1], [1, 0]]\n  - [[1, 0], [0, -1]]\n")
    assert main(["group", "check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "order 8" in out and "abelian no" in out and "rotation by 90.0°" in out


@pytest.mark.parametrize("body,reason", [
    ("name: bad\ngenerators:\n  - [[cos(1), -sin(1)], [sin(1), cos(1)]]\n", "not of finite order"),
    ("name: bad\ngenerators:\n  - [[1, 2], [0, 1]]\n", "not orthogonal"),
    ("name: bad\ngenerators:\n  - [[0, 0], [0, 0]]\n", "singular"),
    ("name: bad\ngenerators:\n  - [[1]]\n  - [[1, 0], [0, 1]]\n", "mixed sizes"),
    ("name: bad\ngenerators:\n  - [[1, 0]]\n", "not square"),
    ("name: bad\ngenerators: []\n", "empty"),
    ("name: bad\ngenerators: [[1, 0\n", "not valid YAML"),
    ("name: bad\ngenerators:\n  - [[1, 0], [0, 'cos(']]\n", "cannot parse"),
    ("generators:\n  - [[1]]\n", "missing key 'name'"),
    ("name: bad\n", "missing key 'generators'"),
])
def test_an_invalid_group_is_one_line_and_exit_2(tmp_path, capsys, body, reason):
    path = tmp_path / "bad.yaml"
    path.write_text(body)
    assert main(["group", "check", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    err = captured.err.strip()
    assert "\n" not in err and str(path) in err and reason in err


def test_groups_lists_every_shipped_group(capsys):
    assert main(["groups"]) == 0
    out = capsys.readouterr().out
    assert "FxyR6      order  12" in out and "R5         order   5" in out


def test_check_of_a_spec(tmp_path, capsys):
    spec = tmp_path / "s.yaml"
    spec.write_text("task: {name: fake_point}\ngroup: R4\nagent: {name: fake_agent}\n")
    assert main(["check", str(spec)]) == 0
    assert "ok" in capsys.readouterr().out
    assert main(["check", str(spec), "--set", "group=Z2"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "Z2" in err and str(spec) in err
    assert main(["check", str(spec), "--set", "train.eval_every=0"]) == 2
    assert "train.eval_every: expected a value ≥ 1, got 0 (from --set)" in capsys.readouterr().err


def test_every_command_has_help(capsys):
    parser = build_parser()
    commands = parser._subparsers._group_actions[0].choices
    assert {"groups", "group", "check", "run", "demos", "render", "eval", "plot", "table",
            "replay", "sweep"} <= set(commands)
    for name in commands:
        with pytest.raises(SystemExit) as info:
            main([name, "--help"])
        assert info.value.code == 0
    with pytest.raises(SystemExit):
        main(["group", "check", "--help"])
    assert "order" in capsys.readouterr().out
