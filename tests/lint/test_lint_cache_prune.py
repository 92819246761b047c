"""The lint result cache stays bounded: each write removes the least recently used
entries beyond the cap, never the one just written, and processes pruning the same
folder at once do not trip over each other (etrobo_dsl.cacheprune)."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

import etrobo_dsl.lint
from etrobo_dsl import cacheprune, lintcache
from etrobo_dsl.simulate import load_checked

ROOT = Path(__file__).resolve().parents[2]


def _files(folder: Path, n: int, size: int = 10) -> list[Path]:
    """``n`` entries, the first the least recently used (times a minute apart)."""
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for i in range(n):
        path = folder / f"{i:032x}.json"
        path.write_bytes(b"x" * size)
        os.utime(path, (1_000_000 + 60 * i, 1_000_000 + 60 * i))
        out.append(path)
    return out


def _left(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.glob("*.json"))


def test_the_least_recently_used_go_first(tmp_path: Path) -> None:
    files = _files(tmp_path, 10)
    os.utime(files[2], (1_000_000 + 6000, 1_000_000))  # read after all the others were written
    (tmp_path / "notes.txt").write_text("not an entry")
    assert cacheprune.prune(tmp_path, files[9], "*.json", 4, 1 << 20) == 6
    assert _left(tmp_path) == sorted(p.name for p in (files[2], files[7], files[8], files[9]))
    assert (tmp_path / "notes.txt").exists()
    assert cacheprune.prune(tmp_path, files[9], "*.json", 4, 1 << 20) == 0  # within the cap


def test_the_entry_just_written_stays_and_bytes_are_capped(tmp_path: Path) -> None:
    files = _files(tmp_path, 5, size=100)
    # the oldest by time is the one just written (a clock set back): it stays
    assert cacheprune.prune(tmp_path, files[0], "*.json", 100, 250) == 3
    assert _left(tmp_path) == sorted([files[0].name, files[4].name])


def test_an_entry_gone_before_it_is_looked_at_or_removed_is_skipped(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    files = _files(tmp_path, 6)
    real_glob, real_unlink = Path.glob, os.unlink

    def listing(self: Path, pattern: str) -> list[Path]:
        found = list(real_glob(self, pattern))
        if files[5].exists():
            real_unlink(files[5])  # another process removes one after the listing
        return found

    def racing_unlink(path: os.PathLike[str] | str) -> None:
        if Path(path) == files[1]:
            real_unlink(path)  # another process removed this one first
        real_unlink(path)

    monkeypatch.setattr(Path, "glob", listing)
    monkeypatch.setattr(cacheprune.os, "unlink", racing_unlink)
    removed = cacheprune.prune(tmp_path, files[4], "*.json", 2, 1 << 20)
    assert removed == 2  # files[0] and files[2]; files[1] went under our feet
    assert _left(tmp_path) == sorted([files[3].name, files[4].name])


def test_a_folder_that_cannot_be_listed_is_left_alone(tmp_path: Path) -> None:
    assert cacheprune.prune(tmp_path / "absent", tmp_path / "absent" / "k.json", "*.json", 0, 0) == 0


def test_sim_s_lint_cache_keeps_at_most_its_cap(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.delenv("ETROBO_DSL_NO_CACHE", raising=False)
    monkeypatch.setattr(lintcache, "MAX_ENTRIES", 3)
    folder = tmp_path / "cache" / "etrobo-dsl" / "lint"
    strategy = tmp_path / "s.etr"
    shutil.copy(ROOT / "strategies" / "r_course.etr", strategy)
    calls = []
    real = etrobo_dsl.lint.lint_file
    monkeypatch.setattr(etrobo_dsl.lint, "lint_file", lambda *a, **kw: calls.append(1) or real(*a, **kw))
    for i in range(5):  # five override sets: five keys
        load_checked(str(strategy), [f"park_back={10 + i}mm"] if i else [])
        assert len(_left(folder)) == min(i + 1, 3)
    assert len(calls) == 5
    load_checked(str(strategy), ["park_back=14mm"])  # the last one written: still a hit
    assert len(calls) == 5
    load_checked(str(strategy))  # the first: pruned, linted again
    assert len(calls) == 6 and len(_left(folder)) == 3


def test_processes_pruning_one_folder_at_once_all_succeed(tmp_path: Path) -> None:
    import subprocess
    import sys

    files = _files(tmp_path, 300)
    code = ("import sys; from pathlib import Path; from etrobo_dsl import cacheprune\n"
            "f = Path(sys.argv[1]); cacheprune.prune(f, f / sys.argv[2], '*.json', 10, 1 << 30)\n")
    procs = [subprocess.Popen([sys.executable, "-c", code, str(tmp_path), files[-1].name],
                              stderr=subprocess.PIPE, text=True) for _ in range(4)]
    for p in procs:
        _, err = p.communicate(timeout=60)
        assert p.returncode == 0, err
    assert _left(tmp_path) == sorted(p.name for p in files[-10:])  # the 10 most recently used
