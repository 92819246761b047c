"""``etrobo-dsl tune``: a tiny strategy, 2 runs a point, 2 points a search (seconds)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.lint import lint_file

pytest.importorskip("optuna")

STRATEGY = """# one lap of the oval at a tunable pace
strategy oval_pace
robot nxtrike
course oval
param lap = 6100 mm
param pace = 50 % range 30 % .. 100 %  # how fast the whole lap runs
calibration { black = sample  white = sample  threshold = 50 % }
profile steady = pid(kp=1.0, ki=0.0, kd=0.05, speed=pace)
plan {
  section first { do line_trace(edge=left, profile=steady) until distance >= 1 m budget 5 s }
  section rest  { do line_trace(edge=left, profile=steady) until course_distance >= lap budget 1 s }
}
"""

FAST = ["-n", "2", "--trials-budget", "2", "--holdout", "2", "--target-rate", "0.3", "--workers", "1"]


@pytest.fixture
def strategy(tmp_path: Path) -> Path:
    path = tmp_path / "oval_pace.etr"
    path.write_text(STRATEGY, encoding="utf-8")
    return path


def tune(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(["tune", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_resumes_holds_out_and_rewrites(strategy: Path, tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    db, out = tmp_path / "study.db", tmp_path / "tuned.etr"
    code, text, _ = tune(capsys, str(strategy), "--param", "pace", *FAST, "--storage", str(db), "--json")
    assert code == 0
    first = json.loads(text)
    assert first["search_trials"] == 2
    code, text, err = tune(capsys, str(strategy), "--param", "pace", *FAST, "--storage", str(db),
                           "--json", "--write-strategy", str(out))
    assert code == 0, err
    second = json.loads(text)
    assert second["search_trials"] == 4  # the stored study grew: it resumed
    seeds = second["seeds"]
    assert len(seeds["search"]) == 2 and len(seeds["holdout"]) == 2
    assert not set(seeds["search"]) & set(seeds["holdout"])
    assert second["holdout"]["n"] == 2 and second["baseline"]["n"] == 2
    # the declared 50 % is slower, on the same held-out runs, than what the search found
    assert second["holdout"]["median_result_time_s"] < second["baseline"]["median_result_time_s"]
    value = second["set"]["pace"]
    assert value.endswith("%") and 30 <= float(value[:-1]) <= 100
    tuned = out.read_text(encoding="utf-8")
    assert f"param pace = {value[:-1]} % range 30 % .. 100 %  # how fast the whole lap runs" in tuned
    assert tuned.startswith("# one lap of the oval at a tunable pace\n")
    assert tuned.replace(f"{value[:-1]} %", "50 %", 1) == STRATEGY  # nothing else changed
    assert strategy.read_text(encoding="utf-8") == STRATEGY
    report = lint_file(str(out))
    assert not report.diagnostics
    assert {p.name: p.default.value for p in report.strategy.params}["pace"] == float(value[:-1])


def test_plots(strategy: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    prefix = tmp_path / "tune"
    code, text, err = tune(capsys, str(strategy), "--param", "pace", *FAST, "--plot", str(prefix))
    assert code == 0, err
    for kind in ("history", "importance"):
        assert (tmp_path / f"tune-{kind}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "--set pace=" in text and "held-out" in text
    assert "ExperimentalWarning" not in err


def test_refuses_a_param_without_a_range(strategy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = tune(capsys, str(strategy), "--param", "lap", *FAST)
    assert code == 2
    assert "oval_pace.etr:5:1: param 'lap' has no range" in err


def test_refuses_a_study_searched_otherwise(strategy: Path, tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    db = tmp_path / "study.db"
    assert tune(capsys, str(strategy), "--param", "pace", *FAST, "--storage", str(db))[0] == 0
    code, _, err = tune(capsys, str(strategy), "--param", "pace", *FAST, "--storage", str(db),
                        "--seed", "5")
    assert code == 2 and "searched with another setting" in err


def test_never_overwrites_the_input(strategy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = tune(capsys, str(strategy), "--param", "pace", *FAST, "--write-strategy", str(strategy))
    assert code == 2
    assert strategy.read_text(encoding="utf-8") == STRATEGY


def test_names_the_extra_without_optuna(strategy: Path, monkeypatch: pytest.MonkeyPatch,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setitem(sys.modules, "optuna", None)
    code, _, err = tune(capsys, str(strategy), "--param", "pace")
    assert code == 2 and "etrobo-dsl[tune]" in err


def test_refuses_a_storage_that_is_not_a_study(strategy: Path, tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    db = tmp_path / "notes.db"
    db.write_text("my notes\n", encoding="utf-8")
    code, _, err = tune(capsys, str(strategy), "--param", "pace", *FAST, "--storage", str(db))
    assert code == 2 and "cannot open the study: (sqlite3.DatabaseError)" in err
    assert db.read_text(encoding="utf-8") == "my notes\n"


def test_rewrites_a_yaml_default_in_place() -> None:
    from etrobo_dsl.trials.tune import rewrite_defaults

    path = Path(__file__).parents[2] / "strategies" / "r_course.yaml"
    before = path.read_text(encoding="utf-8")
    after = rewrite_defaults(path, lint_file(str(path)).strategy, {"back_up": "16.5 mm"})
    changed = [(a, b) for a, b in zip(before.splitlines(), after.splitlines()) if a != b]
    assert changed == [("    value: 15 mm", "    value: 16.5 mm")]


def test_the_held_out_runs_never_reuse_a_search_seed(strategy: Path, monkeypatch: pytest.MonkeyPatch,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    """The seeds the simulator was really given, call by call (not tune's own account):
    every searched point runs the same seeds, the best point and the declared defaults
    run the same held-out seeds, and no held-out seed is a search seed."""
    import etrobo_dsl.trials.runner as runner

    calls: list[list[int]] = []
    real = runner.run_trials

    def spy(trials, **kw):  # type: ignore[no-untyped-def]
        calls.append([t.seed for t in trials])
        return real(trials, **kw)

    monkeypatch.setattr(runner, "run_trials", spy)
    code, text, err = tune(capsys, str(strategy), "--param", "pace", *FAST, "--trials-budget", "3",
                           "--holdout", "3", "--json")
    assert code == 0, err
    *search, best, baseline = calls
    assert len(search) == 3 and all(s == search[0] for s in search) and len(search[0]) == 2
    assert best == baseline and len(best) == 3
    assert not set(best) & set(search[0])
    assert json.loads(text)["seeds"] == {"search": sorted(search[0]), "holdout": sorted(best)}
