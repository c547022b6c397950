"""The CPU name every benchmark table carries tells machines apart (issue 32, point 4)."""

import importlib.util
from pathlib import Path

_SPEC = importlib.util.spec_from_file_location(
    "report", Path(__file__).parents[1] / "benchmarks" / "report.py")
report = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(report)


def _processor(number: int, family: int, model: int, flags: str) -> str:
    return (f"processor\t: {number}\nvendor_id\t: AuthenticAMD\ncpu family\t: {family}\n"
            f"model\t\t: {model}\nmodel name\t: AMD EPYC\nflags\t\t: fpu sse2 {flags}\n\n")


def test_two_vms_with_the_same_name_and_extensions_are_told_apart():
    zen1 = report.describe_cpu(_processor(0, 23, 1, "avx avx2"))
    zen2 = report.describe_cpu(_processor(0, 23, 49, "avx avx2"))
    assert zen1 == "AMD EPYC (AVX2; family 23 model 1)"
    assert zen2 == "AMD EPYC (AVX2; family 23 model 49)"


def test_the_first_processor_names_the_machine_and_every_extension_is_listed():
    text = _processor(0, 25, 17, "avx2 avx512f amx_tile") + _processor(1, 23, 1, "avx2")
    assert report.describe_cpu(text) == "AMD EPYC (AVX2, AVX-512, AMX; family 25 model 17)"


def test_without_avx2_or_a_model_name():
    assert report.describe_cpu("processor\t: 0\nmodel name\t: Old CPU\nflags\t: sse2\n") == \
        "Old CPU (no AVX2)"
    assert report.describe_cpu("processor\t: 0\nCPU implementer\t: 0x41\n") is None


def test_a_new_sitting_goes_above_the_older_ones_and_keeps_them(tmp_path, capsys):
    path = tmp_path / "speed.md"
    report.add_section(path, "Speed", "first sitting", ["| 1 |"])
    assert path.read_text() == "# Speed\n\n## first sitting\n\n| 1 |\n"
    path.write_text("# Speed\n\nEvery sitting names its CPU.\n\n## first sitting\n\n| 1 |\n")
    report.add_section(path, "Speed", "second sitting", ["| 2 |"])
    assert path.read_text() == ("# Speed\n\nEvery sitting names its CPU.\n\n## second sitting\n\n"
                                "| 2 |\n\n## first sitting\n\n| 1 |\n")
    assert capsys.readouterr().out.split() == [str(path), str(path)]


def test_a_benchmarks_reference_csv_reads_back_as_its_per_episode_mean_and_std(tmp_path):
    """What a benchmark writes for `symrl plot --reference` is what symrl reads: the mean and
    std over episodes, and how many."""
    from symrl import references
    path = tmp_path / "reference.csv"
    report.write_references(path, [("square_FxyR4_hidden", "spiral (press_n 7.5)",
                                    "success_rate", [1.0, 1.0, 1.0, 0.0])])
    (row,) = references.read(path)
    assert row == references.Reference("square_FxyR4_hidden", "spiral (press_n 7.5)",
                                       "success_rate", 0.75, 0.433, 4)
