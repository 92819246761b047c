"""A failed or interrupted command loses nothing: the file it would have written is the
old one (or absent), never half-written, and no temporary file is left beside it."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from etrobo_dsl.errors import UsageError
from etrobo_dsl.tracefile import atomic_output, check_output_path, load_trace

from .conftest import SHORT, run_cli

OLD = b"the user's previous file\n"


def _only(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_fmt_write_refuses_a_broken_file_and_keeps_it(bad: dict[str, Path], tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "broken.etr"
    shutil.copy(bad["lasterr.etr"], path)
    before = path.read_bytes()
    got = run_cli(["fmt", "--write", str(path)], capsys)
    assert got.code == 1 and "broken.etr:24:3: E001" in got.err
    assert path.read_bytes() == before
    assert _only(tmp_path) == ["broken.etr"]


def test_convert_failure_keeps_the_existing_target(bad: dict[str, Path], tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "out.etr"
    target.write_bytes(OLD)
    got = run_cli(["convert", str(bad["list.yaml"]), "--to", "etr", "-o", str(target)], capsys)
    assert got.code == 1
    assert target.read_bytes() == OLD
    assert _only(tmp_path) == ["out.etr"]


def test_sim_refused_keeps_the_existing_trace(bad: dict[str, Path], tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    trace = tmp_path / "t.npz"
    trace.write_bytes(OLD)
    got = run_cli(["sim", str(bad["lasterr.etr"]), "--trace", str(trace)], capsys)
    assert got.code == 1
    assert trace.read_bytes() == OLD
    # a bad --plot is refused before the run, so the trace is not touched either
    got = run_cli(["sim", str(SHORT), "--trace", str(trace), "--plot", str(tmp_path / "p.txt")], capsys)
    assert got.code == 2 and "cannot draw a txt file" in got.err
    assert trace.read_bytes() == OLD
    assert _only(tmp_path) == ["t.npz"]


def test_plot_of_a_bad_trace_writes_no_picture(bad: dict[str, Path], tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    picture = tmp_path / "run.png"
    picture.write_bytes(OLD)
    got = run_cli(["plot", str(bad["other.npz"]), "-o", str(picture)], capsys)
    assert got.code == 2
    assert picture.read_bytes() == OLD
    assert _only(tmp_path) == ["run.png"]


def test_atomic_output_keeps_the_old_file_when_writing_fails(tmp_path: Path) -> None:
    target = tmp_path / "run.npz"
    target.write_bytes(OLD)
    for exc in (RuntimeError("disk on fire"), KeyboardInterrupt()):
        with pytest.raises(type(exc)):
            with atomic_output(target, "trace") as tmp:
                Path(tmp).write_bytes(b"half a tr")
                raise exc
        assert target.read_bytes() == OLD
        assert _only(tmp_path) == ["run.npz"]


def test_atomic_output_replaces_in_one_step_with_a_normal_mode(tmp_path: Path) -> None:
    target = tmp_path / "run.png"
    with atomic_output(target, "plot") as tmp:
        # on the target's file system (so the last step is a rename): anonymous
        # (O_TMPFILE) on Linux, else a hidden name beside the target
        assert os.stat(tmp).st_dev == tmp_path.stat().st_dev
        assert tmp.startswith("/proc/self/fd/") or Path(tmp).parent == tmp_path
        Path(tmp).write_bytes(b"new")
    assert target.read_bytes() == b"new"
    assert target.stat().st_mode & 0o777 != 0o600  # not mkstemp's private mode
    assert _only(tmp_path) == ["run.png"]


def test_atomic_output_turns_os_errors_into_usage_errors(tmp_path: Path) -> None:
    with pytest.raises(UsageError, match="cannot write the trace"):
        with atomic_output("/proc/etrobo-test.npz", "trace"):
            pass  # pragma: no cover - mkstemp fails first
    (tmp_path / "x.txt").write_text("")
    with pytest.raises(UsageError, match="is a file, not a folder"):
        check_output_path(tmp_path / "x.txt" / "t.npz", "trace")


def test_a_written_trace_loads_back(good_trace: Path) -> None:
    trace = load_trace(good_trace)
    assert len(trace) > 10 and trace.meta.get("strategy") == "cli_short"
