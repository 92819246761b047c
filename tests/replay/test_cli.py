"""``replay``, ``diff`` and ``trials --traces`` from the command line: outputs, exit
codes, and clear errors for bad input (no traceback, nothing half-written)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.tracefile import load_trace
from tests.replay.conftest import ROOT, synthetic_trace

TINY = ROOT / "tests" / "trials" / "data" / "tiny.etr"


@pytest.fixture()
def two(tmp_path: Path) -> tuple[Path, Path]:
    a, b = tmp_path / "a.npz", tmp_path / "b.npz"
    synthetic_trace(3000).save(a)
    synthetic_trace(3000, offset_after=(4.0, 100.0)).save(b)
    return a, b


def test_trials_traces_writes_one_trace_per_trial(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "runs" / "deeper"  # made when missing
    assert main(["trials", str(TINY), "-n", "3", "--workers", "2", "--json", "--traces", str(folder)]) == 0
    summary = json.loads(capsys.readouterr().out)
    files = sorted(folder.glob("*.npz"))
    assert [f.name for f in files] == ["tiny-000.npz", "tiny-001.npz", "tiny-002.npz"]
    traces = [load_trace(f) for f in files]
    assert sum(bool(t.meta["result"]["completed"]) for t in traces) == summary["completed"]
    assert len({len(t) for t in traces}) > 1 or len({t.meta["seed"] for t in traces}) == 3
    # then the replay of all of them
    assert main(["replay", *map(str, files), "-o", str(tmp_path / "all.html")]) == 0
    assert "3 runs" in capsys.readouterr().out


def test_trials_traces_refuses_a_file_for_a_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["trials", str(TINY), "-n", "1", "--workers", "1", "--traces", str(f)]) == 2
    assert "is a file, not a folder" in capsys.readouterr().err


def test_replay_writes_the_page_and_says_its_size(two: tuple[Path, Path], tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r.html"
    assert main(["replay", str(two[0]), "-o", str(out)]) == 0
    said = capsys.readouterr().out
    assert f"wrote {out}" in said and "MB, 1 run, 0 failed" in said
    assert out.read_text(encoding="utf-8").startswith("<!doctype html>")
    # two traces: the page carries their diff
    assert main(["replay", *map(str, two), "-o", str(out)]) == 0
    assert '"apart_in_space":{' in out.read_text(encoding="utf-8")


@pytest.mark.parametrize("case", ["missing", "not_a_trace", "bad_suffix", "no_folder", "tiny_limit"])
def test_replay_bad_input_is_a_usage_error(case: str, two: tuple[Path, Path], tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    out, trace, extra = tmp_path / "r.html", str(two[0]), []
    if case == "missing":
        trace = str(tmp_path / "nope.npz")
    elif case == "not_a_trace":
        trace = str(tmp_path / "junk.npz")
        Path(trace).write_bytes(b"not a zip")
    elif case == "bad_suffix":
        out = tmp_path / "r.png"
    elif case == "no_folder":
        out = tmp_path / "missing" / "r.html"
    else:
        extra = ["--max-size", "0.01"]
    assert main(["replay", trace, "-o", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("etrobo-dsl: error:") and "Traceback" not in err
    assert not out.exists()


def test_diff_of_a_trace_with_itself_finds_nothing(two: tuple[Path, Path], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["diff", str(two[0]), str(two[0])]) == 0
    out = capsys.readouterr().out
    assert "apart in time: never more than 30 mm apart" in out
    assert "paths part: never" in out and "the same 1" in out


def test_diff_finds_where_paths_part(two: tuple[Path, Path], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["diff", *map(str, two), "--format", "json"]) == 1
    d = json.loads(capsys.readouterr().out)
    # B moves 100 mm outwards at t = 4 s: both ways of looking find it there
    assert d["apart_in_time"]["a"]["t_s"] == pytest.approx(4.0, abs=0.005)
    # in space, A first leaves B's path once it is 30 mm past the last common point
    assert d["apart_in_space"]["a"]["t_s"] == pytest.approx(4.0 + 30 / 470, abs=0.01)
    assert d["apart_in_space"]["a"]["item"] == "part_0"
    assert d["apart_in_space"]["a"]["s_mm"] is not None  # the course distance (course L)
    assert d["events"]["first_different"] is None
    items = {r["name"]: r for r in d["durations"]["items"]}
    assert items["part_0"]["a_s"] == pytest.approx(10.0) and items["part_0"]["delta_s"] == 0
    assert main(["diff", *map(str, two), "--threshold", "150"]) == 0  # 100 mm is within 150


def test_diff_names_the_first_different_event(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a, b = tmp_path / "a.npz", tmp_path / "b.npz"
    synthetic_trace(3000).save(a)
    synthetic_trace(3000, fail_at=6.0).save(b)
    assert main(["diff", str(a), str(b)]) == 1
    out = capsys.readouterr().out
    assert "first different event" in out and "fall front wheel fell off bridge" in out
    assert "FAILED fall" in out


def test_diff_of_two_strategies_runs_them_with_one_seed(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    same, faster = tmp_path / "same.etr", tmp_path / "faster.etr"
    text = TINY.read_text(encoding="utf-8")
    same.write_text(text, encoding="utf-8")
    faster.write_text(text.replace("speed=50 %", "speed=70 %"), encoding="utf-8")
    assert main(["diff", str(TINY), str(same), "--seed", "4", "--randomize", "all", "--format", "json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["apart_in_time"] is None and d["events"]["first_different"] is None
    assert main(["diff", str(TINY), str(faster), "--seed", "4", "--format", "json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["apart_in_time"]["a"]["item"] == "lap"  # the faster one pulls ahead while tracing
    items = {r["name"]: r for r in d["durations"]["items"]}
    assert items["lap"]["delta_s"] < 0


@pytest.mark.parametrize("args", [["nope.npz", "nope2.npz"], ["--threshold", "0"]])
def test_diff_bad_input_is_a_usage_error(args: list[str], two: tuple[Path, Path],
                                         capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["diff", *args] if len(args) == 2 and not args[0].startswith("-") else ["diff", *map(str, two), *args]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("etrobo-dsl: error:") and "Traceback" not in err


def test_diff_of_a_strategy_with_lint_errors_prints_them_and_exits_1(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.etr"
    bad.write_text(TINY.read_text(encoding="utf-8").replace("speed=50 %", "speed=50"), encoding="utf-8")
    assert main(["diff", str(bad), str(TINY)]) == 1
    out = capsys.readouterr().out
    assert f"{bad}:10:" in out and "not simulated" in out
