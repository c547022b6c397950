"""The restart that asks glibc for transparent huge pages: when it happens, and what it sets."""

from symrl.machine import hugepages


def test_adds_the_tunable_to_what_the_user_set():
    assert hugepages.tunables_with_huge_pages("") == "glibc.malloc.hugetlb=1"
    assert hugepages.tunables_with_huge_pages("glibc.malloc.arena_max=2") == \
        "glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1"


def test_restarts_only_where_huge_pages_come_on_request(monkeypatch):
    monkeypatch.setattr(hugepages.sys, "platform", "linux")
    monkeypatch.setattr(hugepages.platform, "libc_ver", lambda: ("glibc", "2.36"))
    for mode, expected in (("madvise", True), ("always", False), ("never", False), (None, False)):
        monkeypatch.setattr(hugepages, "thp_mode", lambda mode=mode: mode)
        assert hugepages.needs_reexec({}) is expected, mode
    monkeypatch.setattr(hugepages, "thp_mode", lambda: "madvise")
    assert not hugepages.needs_reexec({"GLIBC_TUNABLES": "glibc.malloc.hugetlb=1"})
    assert not hugepages.needs_reexec({"SYMRL_HUGE_PAGES": "0"})
    monkeypatch.setattr(hugepages.platform, "libc_ver", lambda: ("", ""))
    assert not hugepages.needs_reexec({})


def test_reads_the_bracketed_mode(tmp_path, monkeypatch):
    mode_file = tmp_path / "enabled"
    mode_file.write_text("always [madvise] never\n")
    monkeypatch.setattr(hugepages, "THP_MODE", mode_file)
    assert hugepages.thp_mode() == "madvise"
    monkeypatch.setattr(hugepages, "THP_MODE", tmp_path / "missing")
    assert hugepages.thp_mode() is None


def test_tests_and_library_calls_never_restart(monkeypatch):
    """main(argv) from Python (tests, notebooks) must not replace the caller's process."""
    from symrl import cli
    calls = []
    monkeypatch.setattr(cli, "reexec_with_huge_pages", lambda: calls.append(1))
    assert cli.main(["groups"]) == 0
    assert calls == []
