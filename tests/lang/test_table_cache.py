"""The parser-table cache is never trusted: whatever is read back is checked, and a
file that fails any check is rebuilt (etrobo_dsl/lang/tables.py, fileio.cache_dir)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from etrobo_dsl.lang import tables

ROOT = Path(__file__).resolve().parents[2]
#: lint a shipped strategy in a new process (the tables are read once per process)
_LINT = [sys.executable, "-m", "etrobo_dsl", "lint", "strategies/r_course.etr"]


def _run(cache: Path) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, XDG_CACHE_HOME=str(cache))
    env.pop("ETROBO_DSL_NO_CACHE", None)
    return subprocess.run(_LINT, cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)


def _cache_file(cache: Path) -> Path:
    first = _run(cache)
    assert first.returncode == 0, first.stdout + first.stderr
    (path,) = (cache / "etrobo-dsl").glob("etr-tables-*.json")
    return path


def _keyword_swapped(text: str) -> str:
    """Valid tables with the `strategy` keyword pointing at another terminal."""
    head, _, body = text.partition("\n")
    data = json.loads(body)
    data["keywords"]["strategy"] = data["keywords"]["robot"]
    return json.dumps(data)


@pytest.mark.parametrize("damage", ["deep", "wrong-content-old-layout", "wrong-content-new-layout",
                                    "fifo", "huge"])
def test_a_hostile_table_cache_is_rebuilt_and_lint_stays_right(tmp_path: Path, damage: str) -> None:
    path = _cache_file(tmp_path)
    good = path.read_text()
    path.unlink()
    if damage == "deep":
        path.write_text("[" * 100_000 + "]" * 100_000)
    elif damage == "wrong-content-old-layout":  # what the first cache format looked like
        path.write_text(_keyword_swapped(good))
    elif damage == "wrong-content-new-layout":  # a correct header over wrong content
        import hashlib

        body = _keyword_swapped(good).encode()
        key = path.name[len("etr-tables-"):-len(".json")]
        head = json.dumps({"format": tables.FORMAT, "key": key, "size": len(body),
                           "sha256": hashlib.sha256(body).hexdigest()})
        path.write_bytes(head.encode() + b"\n" + body)
    elif damage == "fifo":
        os.mkfifo(path)
    else:
        with open(path, "wb") as fh:
            fh.truncate(tables.MAX_CACHE_BYTES + 10)
    again = _run(tmp_path)  # the run's own timeout catches a hang on the FIFO
    assert again.returncode == 0, again.stdout + again.stderr
    assert "All clean" in again.stdout and "Traceback" not in again.stderr
    _assert_sound(path)  # rebuilt in place of the bad one


def _assert_sound(path: Path) -> None:
    import hashlib

    head, _, body = path.read_bytes().partition(b"\n")
    header = json.loads(head)
    assert header["sha256"] == hashlib.sha256(body).hexdigest() and header["size"] == len(body)
    tables.check_tables(tables.Tables.from_json(json.loads(body)))


def test_a_read_only_cache_folder_is_still_read(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from etrobo_dsl.fileio import cache_dir

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.delenv("ETROBO_DSL_NO_CACHE", raising=False)
    (tmp_path / "etrobo-dsl").mkdir()
    real_access = os.access
    # root may write anywhere, so the test says "not writable" the way the code asks
    monkeypatch.setattr(os, "access", lambda p, mode: False if mode & os.W_OK else real_access(p, mode))
    assert cache_dir() == tmp_path / "etrobo-dsl"


def test_a_relative_xdg_cache_home_is_ignored(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from etrobo_dsl.fileio import cache_dir

    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/cache")
    monkeypatch.delenv("ETROBO_DSL_NO_CACHE", raising=False)
    assert cache_dir() == tmp_path / "home" / ".cache" / "etrobo-dsl"
    assert not (tmp_path / "relative").exists()
