"""Each command's main use, on the shipped files, prints what README.md and docs promise."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
import yaml

from .conftest import ROOT, SHORT, run_cli

R, L = "strategies/r_course.etr", "strategies/l_course.etr"
REQS = "strategies/requirements.yaml"
TRIALS = ["-n", "2", "--workers", "1"]


def test_lint_the_shipped_strategies_and_examples(capsys: pytest.CaptureFixture[str]) -> None:
    # (examples/04_custom_primitive needs its plugin installed first: its README says so)
    examples = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "examples").glob("*.*")
                      if p.suffix in (".etr", ".yaml"))
    got = run_cli(["lint", "strategies", *examples], capsys)
    assert got.code == 0, got.out
    assert "All clean" in got.out
    got = run_cli(["lint", R, "--format", "json"], capsys)
    assert got.code == 0 and json.loads(got.out) == []


def test_rule_prints_a_rule_and_the_list(capsys: pytest.CaptureFixture[str]) -> None:
    got = run_cli(["rule", "E001"], capsys)
    assert got.code == 0 and "syntax-error" in got.out
    got = run_cli(["rule", "--list"], capsys)
    assert got.code == 0 and "E105" in got.out and "unknown-robot" in got.out


def test_fmt_prints_rewrites_and_checks(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "mine.etr"
    shutil.copy(ROOT / "examples" / "01_line_trace.etr", path)
    got = run_cli(["fmt", str(path)], capsys)
    assert got.code == 0 and got.out.startswith("# Tutorial 1")  # comments are kept
    run_cli(["fmt", "--write", str(path)], capsys)
    assert path.read_text(encoding="utf-8") == got.out
    got = run_cli(["fmt", "--check", str(path)], capsys)
    assert got.code == 0 and "1 file already formatted" in got.out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.etr"]


def test_shipped_etr_files_are_in_canonical_form(capsys: pytest.CaptureFixture[str]) -> None:
    files = sorted(str(p.relative_to(ROOT)) for d in ("strategies", "examples") for p in (ROOT / d).glob("*.etr"))
    got = run_cli(["fmt", "--check", *files], capsys)
    assert got.code == 0, got.out


def test_convert_both_ways(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    got = run_cli(["convert", R, "--to", "yaml"], capsys)
    assert got.code == 0
    assert yaml.safe_load(got.out)["strategy"] == "seed_r_course"
    source = "examples/02_sections.etr"
    out = tmp_path / "s.yaml"
    assert run_cli(["convert", source, "--to", "yaml", "-o", str(out)], capsys).code == 0
    back = tmp_path / "s.etr"
    assert run_cli(["convert", str(out), "--to", "etr", "-o", str(back)], capsys).code == 0
    assert run_cli(["lint", str(out), str(back)], capsys).code == 0


def test_convert_keeps_a_clean_strategy_clean(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r.yaml"
    assert run_cli(["convert", R, "--to", "yaml", "-o", str(out)], capsys).code == 0
    got = run_cli(["lint", str(out)], capsys)
    assert got.code == 0, got.out


def test_schema_and_graph_and_primitives(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    got = run_cli(["schema"], capsys)
    assert got.code == 0 and json.loads(got.out)["type"] == "object"
    target = tmp_path / "schema.json"
    assert run_cli(["schema", "-o", str(target)], capsys).code == 0
    assert json.loads(target.read_text(encoding="utf-8"))["type"] == "object"
    got = run_cli(["graph", R], capsys)
    assert got.code == 0 and got.out.startswith("stateDiagram-v2") and "figure_l" in got.out
    got = run_cli(["graph", R, "--format", "dot", "--machine", "figure_l"], capsys)
    assert got.code == 0 and got.out.startswith("digraph")
    got = run_cli(["primitives"], capsys)
    assert got.code == 0 and "line_trace(" in got.out
    got = run_cli(["primitives", "--json", "line_trace"], capsys)
    assert [p["name"] for p in json.loads(got.out)] == ["line_trace"]


def test_courses_lists_courses_and_robots(capsys: pytest.CaptureFixture[str]) -> None:
    got = run_cli(["courses"], capsys)
    assert got.code == 0
    assert "oval" in got.out and "straight" in got.out and "nxtrike" in got.out


def test_sim_prints_the_score_and_writes_trace_and_plot(tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    trace, picture = tmp_path / "run.npz", tmp_path / "run.png"
    got = run_cli(["sim", str(SHORT), "--trace", str(trace), "--plot", str(picture)], capsys)
    assert got.code == 0, got.text
    assert "cli_short" in got.out and "run time" in got.out and "result" in got.out
    assert "go" in got.out and "back" in got.out  # the plan items
    assert trace.is_file() and picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    got = run_cli(["sim", str(SHORT), "--json", "--set", "back_up=20mm", "--seed", "3"], capsys)
    run = json.loads(got.out)
    assert run["seed"] == 3 and run["overrides"] == ["back_up=20mm"]
    assert {"completed", "run_time_s", "bonus_s", "result_time_s", "sections", "failure"} <= set(run)


def test_plot_draws_a_trace(good_trace: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "p.svg"
    got = run_cli(["plot", str(good_trace), "-o", str(out), "--title", "short run"], capsys)
    assert got.code == 0 and f"wrote {out}" in got.out
    assert b"<svg" in out.read_bytes()[:400]


def test_score_l_and_r(capsys: pytest.CaptureFixture[str]) -> None:
    """The README's quick start: both seed strategies and the combined L + R result."""
    got = run_cli(["score", L, R], capsys)
    assert got.code == 0, got.text
    assert "combined result (L + R)" in got.out and "total" in got.out


def test_trials_and_sweep(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "t.jsonl"
    got = run_cli(["trials", str(SHORT), *TRIALS, "--out", str(out)], capsys)
    assert got.code == 0, got.text
    assert "trials: 2" in got.out
    assert len(out.read_text(encoding="utf-8").splitlines()) == 2
    got = run_cli(["trials", str(SHORT), *TRIALS, "--json", "--randomize", "none"], capsys)
    assert got.code == 0 and isinstance(json.loads(got.out), dict)
    got = run_cli(["sweep", str(SHORT), "-n", "1", "--workers", "1", "--grid", "back_up=0mm,10mm"], capsys)
    assert got.code == 0, got.text
    assert "back_up=0mm" in got.out and "back_up=10mm" in got.out


def test_trace_matrix(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    got = run_cli(["trace", R, L, "-r", REQS], capsys)
    assert got.code == 0 and got.out.startswith("# Requirements traceability matrix")
    out = tmp_path / "m.csv"
    assert run_cli(["trace", R, L, "-r", REQS, "-f", "csv", "-o", str(out)], capsys).code == 0
    assert out.read_text(encoding="utf-8").startswith("requirement,")


def test_run_rehearsal_on_the_fake_ev3(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    trace = tmp_path / "robot.npz"
    got = run_cli(["run", str(SHORT), "--device", "ev3dev", "--robot", "ev3", "--rehearse", "straight",
                   "--yes", "--trace", str(trace)], capsys)
    assert got.code == 0, got.text
    assert "plan_complete" in got.out and "rehearsal on straight" in got.out
    assert trace.is_file()
