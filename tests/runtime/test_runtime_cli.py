"""``etrobo-dsl sim`` and ``score`` in-process: refusal of lint errors, usage errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main

BAD = """strategy bad
robot nxtrike
course oval
plan {
  section s {
    do line_trace(edge=middle, speed=50 %)
    until distance >= 10
  }
}
"""


def test_sim_refuses_a_strategy_with_lint_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.etr"
    bad.write_text(BAD, encoding="utf-8")
    assert main(["sim", str(bad)]) == 1
    out = capsys.readouterr().out
    assert f"{bad}:6:" in out and "E302" in out and "middle" in out
    assert f"{bad}:7:" in out and "not simulated" in out
    assert "Traceback" not in out


def test_score_refuses_too(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.etr"
    bad.write_text(BAD, encoding="utf-8")
    assert main(["score", str(bad), str(bad)]) == 1
    assert "E302" in capsys.readouterr().out


def test_sim_of_a_missing_file_is_a_usage_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sim", str(tmp_path / "nope.etr")]) == 2
    err = capsys.readouterr().err
    assert "nope.etr" in err and "Traceback" not in err


def test_sim_unknown_override_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good = Path(__file__).resolve().parents[2] / "examples" / "01_line_trace.etr"
    assert main(["sim", str(good), "--set", "nothing=3mm"]) == 1
    assert "nothing" in capsys.readouterr().out


def test_several_runs_get_their_own_trace_files() -> None:
    from etrobo_dsl.cli.cmd_sim import per_run_path

    assert per_run_path("run.npz", 0, 1, "r_course") == "run.npz"
    assert per_run_path("out/run.npz", 1, 2, "l_course") == "out/run-l_course.npz"
    assert per_run_path(None, 0, 2, "x") is None
