"""The tables that README.md and docs/ mark with their command are what that command prints now,
and `symrl docs` rewrites or checks them."""

from pathlib import Path

import pytest

from symrl import rundir
from symrl.cli import main
from symrl.errors import DataError
from symrl.marked_tables import markdown_files, marked_tables, refresh, stale

ROOT = Path(__file__).resolve().parent.parent


def test_every_marked_table_is_what_its_command_prints(monkeypatch):
    monkeypatch.chdir(ROOT)                 # the commands' paths are relative to the root
    files = markdown_files()
    assert sum(len(marked_tables(f)) for f in files) > 40
    assert stale(files) == []


def exported_run(folder: Path) -> None:
    folder.mkdir()
    (folder / "cpu_rsac_seed0_spec.yaml").write_text(
        "spec: {agent: {name: rsac}, train: {seed: 0, env_steps: 200}}\nsource: specs/point.yaml\n")
    rundir.write_metrics(folder, [{"env_steps": n, "success_rate": s, "mean_length": 10.0}
                                  for n, s in ((0, 0.0), (200, 1.0))])
    (folder / rundir.METRICS_FILE).rename(folder / "cpu_rsac_seed0.csv")


def test_docs_rewrites_a_stale_table_and_check_fails_on_it(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    exported_run(tmp_path / "results")
    page = tmp_path / "page.md"
    page.write_text("Before.\n\n<!-- table: symrl table --markdown results/cpu_* -->\n"
                    "| typed | by hand |\n<!-- /table -->\n\nAfter.\n")
    assert main(["docs", "--check", str(page)]) == 1
    assert capsys.readouterr().out.strip() == (f"{page}:3: differs from "
                                               "`symrl table --markdown results/cpu_*`")
    assert main(["docs", str(page)]) == 0
    text = page.read_text()
    assert "| point | rsac | 1 | 0.50 |" in text and "typed" not in text
    assert text.startswith("Before.\n\n<!-- table:") and text.endswith("<!-- /table -->\n\nAfter.\n")
    assert refresh(page) == 0 and main(["docs", "--check", str(page)]) == 0


@pytest.mark.parametrize("text,message", [
    ("<!-- table: symrl table x -->\n| a |\n", "not closed"),
    ("| a |\n<!-- /table -->\n", "without an opening table marker"),
    ("<!-- table: symrl run specs/x.yaml -->\n<!-- /table -->\n", "must be one of symrl table"),
])
def test_a_broken_marker_is_a_one_line_error(tmp_path, text, message):
    page = tmp_path / "page.md"
    page.write_text(text)
    with pytest.raises(DataError, match=message):
        stale([page])
