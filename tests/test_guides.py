"""The guides in docs/ stay true: their commands run and their example files and tests pass.

A fenced block whose first line is `# some/path.ext` is a file: it is written into a temporary
project (with the repository's specs/).  ```bash lines are commands that must succeed; a
```console block shows `$ command` and the one line it prints when it fails with exit code 2.
`symrl run` gets a tiny budget appended.  Example tests (`# tests/...`) are run; an example
agent module is executed with `register_agent` captured, and the agent it registers is built.
"""

import re
import shlex
import subprocess
import sys
from pathlib import Path

import jax
import numpy as np
import pytest

from markers import slow_cases
from symrl import registry
from symrl.api import Spaces
from symrl.groups import load_group
from symrl.tasks.cartpole import CartpoleTask

REPO = Path(__file__).parents[1]
GUIDES = ["new-part-shape", "adding-a-group", "adding-a-task", "adding-an-agent"]
BLOCK = re.compile(r"^```(\w+)\n(.*?)^```", re.S | re.M)
TINY_RUN = ["--set", "train.env_steps=20", "--set", "train.eval_every=20", "--set", "eval.episodes=1",
            "--set", "train.updates_per_step=0.1", "--quiet"]


def blocks(guide: str) -> list[tuple[str, str]]:
    return BLOCK.findall((REPO / "docs" / f"{guide}.md").read_text())


def file_path(body: str) -> str | None:
    first = body.splitlines()[0]
    return first[2:].split()[0] if re.fullmatch(r"# [\w./-]+\.\w+.*", first) else None


@pytest.fixture(scope="module")
def project(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("guide")
    (root / "specs").symlink_to(REPO / "specs")
    for guide in GUIDES:
        for _, body in blocks(guide):
            if (path := file_path(body)) and not path.startswith("specs/"):
                (root / path).parent.mkdir(parents=True, exist_ok=True)
                (root / path).write_text(body)
    return root


def symrl(command: str, cwd: Path) -> subprocess.CompletedProcess:
    argv = shlex.split(command)
    assert argv[0] == "symrl", command
    if argv[1] == "run":
        argv += TINY_RUN
    return subprocess.run([sys.executable, "-m", "symrl.cli", *argv[1:]], cwd=cwd,
                          capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("guide", slow_cases(GUIDES, ["new-part-shape"]))
def test_guide_commands_run(guide, project):
    for lang, body in blocks(guide):
        if lang == "bash":
            for line in filter(None, (ln.strip() for ln in body.splitlines())):
                result = symrl(line, project)
                assert result.returncode == 0, f"{line}\n{result.stderr}"
        elif lang == "console":
            lines = body.strip().splitlines()
            result = symrl(lines[0].removeprefix("$ "), project)
            assert (result.returncode, result.stderr.strip()) == (2, lines[1].strip())
    if guide == "new-part-shape":
        assert (project / "cross.png").stat().st_size > 10_000
        assert len(list((project / "demos" / "cross").glob("*.npz"))) == 5
        assert (project / "runs/cross_FxyR4/rsac_aug_aux/seed0/learning_curve.png").exists()


def example_tests() -> list[tuple[str, str]]:
    return [(path, body) for guide in GUIDES for lang, body in blocks(guide)
            if lang == "python" and (path := file_path(body) or "").startswith("tests/")]


@pytest.mark.parametrize("path, body", example_tests(), ids=[p for p, _ in example_tests()])
def test_guide_example_test_passes(path, body, project, monkeypatch):
    monkeypatch.chdir(project)
    namespace: dict = {}
    exec(compile(body, path, "exec"), namespace)
    tests = [fn for name, fn in namespace.items() if name.startswith("test_")]
    assert tests, f"{path}: no test functions"
    for test in tests:
        test()


def test_guide_example_agent_registers_and_builds(monkeypatch):
    (body,) = [b for _, b in blocks("adding-an-agent") if file_path(b) == "agents/my_agent.py"]
    registered = []
    monkeypatch.setattr(registry, "register_agent", lambda *args, **kw: registered.append(args))
    exec(compile(body, "agents/my_agent.py", "exec"), {})
    (name, config_cls, factory, _doc), = registered
    spaces = Spaces.build(CartpoleTask.obs_layout, CartpoleTask.action_layout, load_group("Z2"))
    config = config_cls(hidden=(8, 8), rnn_hidden=8)
    agent = factory(config, spaces)
    action, _ = agent.act(agent.init(jax.random.PRNGKey(0)), agent.initial_carry(),
                          np.zeros(3, np.float32), np.zeros(1, np.float32), jax.random.PRNGKey(1),
                          True)
    assert name == "my_agent" and config.rnn == "gru" and np.shape(action) == (1,)
