"""`course` and `robot` name your own files: a quoted path, relative to the strategy
file, in both syntaxes; every command honours it; a bad path is an error naming the
path and whether it is missing or malformed."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.lang import load_file
from etrobo_dsl.lint import lint_file, lint_text

DATA = Path(__file__).resolve().parents[2] / "etrobo_dsl" / "data"

ETR = """strategy mine
robot "../mine/bot.yaml"
course "../mine/short_oval.yaml"
calibration { black = sample  white = sample  threshold = 50 % }
param lap_end = 1500 mm
profile steady = pid(kp=1.0, ki=0.0, kd=0.05, speed=50 %)
plan {
  section lap { do line_trace(edge=left, profile=steady) until course_distance >= lap_end }
}
"""

YAML = """strategy: mine
robot: ../mine/bot.yaml
course: ../mine/short_oval.yaml
calibration: {black: sample, white: sample, threshold: 50 %}
profiles:
  steady: pid(kp=1.0, ki=0.0, kd=0.05, speed=50 %)
plan:
  - section: lap
    do: line_trace(edge=left, profile=steady)
    until: course_distance >= 1500 mm
"""


@pytest.fixture()
def project(tmp_path: Path) -> Path:
    """mine/ holds the team's course (the oval with its goal gate moved to 1400 mm and a
    name of its own) and robot; strat/ the strategies that name them."""
    (tmp_path / "mine").mkdir()
    oval = (DATA / "courses" / "oval.yaml").read_text(encoding="utf-8")
    oval = oval.replace("name: oval", "name: short_oval").replace("at_s_mm: 6000", "at_s_mm: 1400")
    (tmp_path / "mine" / "short_oval.yaml").write_text(oval, encoding="utf-8")
    bot = (DATA / "robots" / "nxtrike.yaml").read_text(encoding="utf-8")
    (tmp_path / "mine" / "bot.yaml").write_text(bot.replace("name: nxtrike", "name: my_bot", 1),
                                                encoding="utf-8")
    (tmp_path / "strat").mkdir()
    (tmp_path / "strat" / "mine.etr").write_text(ETR, encoding="utf-8")
    (tmp_path / "strat" / "mine.yaml").write_text(YAML, encoding="utf-8")
    return tmp_path


@pytest.mark.parametrize("name", ["mine.etr", "mine.yaml"])
def test_both_syntaxes_load_the_paths_as_written(project: Path, name: str) -> None:
    loaded = load_file(str(project / "strat" / name))
    assert not [d for d in loaded.diagnostics if d.is_error]
    assert loaded.strategy is not None
    assert loaded.strategy.course == "../mine/short_oval.yaml"
    assert loaded.strategy.robot == "../mine/bot.yaml"
    assert not lint_file(str(project / "strat" / name)).diagnostics


def test_sim_runs_on_the_course_and_robot_the_file_names(
        project: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(project)  # relative to the strategy file, not to the working directory
    assert main(["sim", "strat/mine.yaml", "--json"]) == 0
    run = json.loads(capsys.readouterr().out)
    assert run["completed"] is True
    assert run["run_time_s"] < 6.0  # the goal gate of *this* course, 1400 mm from the start
    assert Path(run["course"]).name == "short_oval.yaml"


def test_score_trials_and_sweep_honour_it(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    strat = str(project / "strat" / "mine.etr")
    assert main(["score", strat, "--json"]) == 0
    (run,) = json.loads(capsys.readouterr().out)["runs"]
    assert run["course"].endswith("short_oval.yaml") and run["run_time_s"] < 6.0
    assert main(["trials", strat, "-n", "2", "--workers", "1", "--json"]) == 0
    rates = json.loads(capsys.readouterr().out)
    assert rates["completed"] == 2, rates
    assert rates["run_time_s"]["max"] < 6.0
    assert main(["sweep", strat, "--grid", "lap_end=1400mm..1500mm:100mm", "-n", "1", "--json"]) == 0
    assert "lap_end" in capsys.readouterr().out


def test_the_conversion_keeps_the_path_quoted(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["convert", str(project / "strat" / "mine.yaml"), "--to", "etr"]) == 0
    out = capsys.readouterr().out
    assert 'course "../mine/short_oval.yaml"' in out and 'robot "../mine/bot.yaml"' in out
    assert "course R\n" in lint_text_roundtrip("course R")


def lint_text_roundtrip(header: str) -> str:
    """A shipped name stays bare through fmt."""
    from etrobo_dsl.lang import load_text
    from etrobo_dsl.lang.writer_etr import write_etr

    loaded = load_text(f"strategy s\n{header}\nplan {{ section a {{ do stop() until done }} }}\n", "s.etr")
    assert loaded.strategy is not None
    return write_etr(loaded.strategy)


@pytest.mark.parametrize("content, words", [
    (None, "not found"),
    ("name: x\nline: [1, 2\n", "malformed"),
    ("- just\n- a list\n", "malformed"),
])
def test_a_bad_course_path_names_the_path_and_what_is_wrong(
        project: Path, content: str | None, words: str, capsys: pytest.CaptureFixture[str]) -> None:
    course = project / "mine" / "short_oval.yaml"
    if content is None:
        course.unlink()
    else:
        course.write_text(content, encoding="utf-8")
    report = lint_file(str(project / "strat" / "mine.etr"))
    found = [d for d in report.diagnostics if d.code == "E501"]
    assert found and words in found[0].message and "short_oval.yaml" in found[0].message
    assert found[0].span is not None and found[0].span.line == 3 and found[0].span.column == 9
    assert "range" not in (found[0].hint or "")
    # and sim says so too, with exit 1 (a lint error), never a traceback
    assert main(["sim", str(project / "strat" / "mine.etr")]) == 1
    assert "short_oval.yaml" in capsys.readouterr().out


@pytest.mark.parametrize("content, words", [
    (None, "not found"),
    ("name: [x\n", "malformed"),
    ("just text\n", "malformed"),
])
def test_a_bad_robot_path_names_the_path_and_what_is_wrong(project: Path, content: str | None,
                                                          words: str) -> None:
    bot = project / "mine" / "bot.yaml"
    if content is None:
        bot.unlink()
    else:
        bot.write_text(content, encoding="utf-8")
    found = [d for d in lint_file(str(project / "strat" / "mine.yaml")).diagnostics
             if d.code == "E105"]
    assert found and words in found[0].message and "bot.yaml" in found[0].message
    assert "\n" not in found[0].message


def test_lint_course_and_robot_options(project: Path, monkeypatch: pytest.MonkeyPatch,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(project)
    shipped = str(Path(__file__).resolve().parents[2] / "examples" / "01_line_trace.etr")
    assert main(["lint", shipped, "--course", "mine/short_oval.yaml", "--robot", "mine/bot.yaml"]) == 0
    capsys.readouterr()
    assert main(["lint", shipped, "--robot", "mine/none.yaml"]) == 1
    assert "mine/none.yaml' not found" in capsys.readouterr().out
    assert main(["lint", shipped, "--course", "RR"]) == 1
    assert "unknown course 'RR'" in capsys.readouterr().out


def test_the_lint_api_takes_robot_by_name_or_path(project: Path) -> None:
    text = ETR.replace('robot "../mine/bot.yaml"\n', "")
    path = str(project / "strat" / "other.etr")
    assert not lint_text(text, path, robot=str(project / "mine" / "bot.yaml")).diagnostics
    assert not lint_text(text, path, robot="ev3").diagnostics
    bad = lint_text(text, path, robot="ev4").diagnostics
    assert [d.code for d in bad] == ["E105"]


def test_shipped_names_keep_working(project: Path) -> None:
    shutil.rmtree(project / "mine")
    text = ETR.replace('"../mine/bot.yaml"', "nxtrike").replace('"../mine/short_oval.yaml"', "oval")
    assert not lint_text(text, str(project / "strat" / "x.etr")).diagnostics
