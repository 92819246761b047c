"""The README's "Five minutes with etrobo-dsl", run as a new user runs it: the file as
shown, the lint output as shown (line numbers included), the fixes, and every command
of the tour; `trials` explains each of its failures in words."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text(encoding="utf-8")
TOUR = README[README.index("## Five minutes with etrobo-dsl"):README.index("## Documentation")]
BLOCKS = re.findall(r"```(\w*)\n(.*?)```", TOUR, re.S)


def _sessions() -> list[tuple[str, list[str]]]:
    """Every ``$ command`` of the tour's console blocks with the lines shown after it."""
    out: list[tuple[str, list[str]]] = []
    for lang, body in BLOCKS:
        if lang != "console":
            continue
        for line in body.splitlines():
            if line.startswith("$ "):
                out.append((line[2:].split("  #")[0].strip(), []))
            elif out:
                out[-1][1].append(line)
    return out


@pytest.fixture()
def tour(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    assert BLOCKS[0][1].startswith("# my_first.etr\n")
    (tmp_path / "my_first.etr").write_text(BLOCKS[0][1], encoding="utf-8")
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    monkeypatch.chdir(tmp_path)
    return tmp_path / "my_first.etr"


def _run(command: str, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    argv = command.split()
    assert argv[0] == "etrobo-dsl"
    code = main(argv[1:])
    return code, capsys.readouterr().out


def _fix_as_the_readme_says(tour: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """"`etrobo-dsl lint --fix my_first.etr` writes `profile=gentle`; ... write `6000 mm`
    yourself" (or, in an older wording, fix both lines by hand)."""
    if "lint --fix my_first.etr" in TOUR:
        main(["lint", "--fix", tour.name])
        capsys.readouterr()
        assert "profile=gentle)" in tour.read_text(encoding="utf-8")
    else:
        tour.write_text(tour.read_text(encoding="utf-8").replace("profile=gentel", "profile=gentle"),
                        encoding="utf-8")
    tour.write_text(tour.read_text(encoding="utf-8").replace(">= 6000\n", ">= 6000 mm\n"),
                    encoding="utf-8")


def test_the_tour_runs_as_written(tour: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sessions = _sessions()
    first_lint, shown = sessions[0]
    code, out = _run(first_lint, capsys)
    assert code == 1
    assert out.rstrip("\n").splitlines() == shown  # every line, line numbers included
    _fix_as_the_readme_says(tour, capsys)
    for command, shown in sessions[1:]:
        if command.startswith("etrobo-dsl trials"):
            continue  # below, with its explanation of the failures
        if command.startswith("etrobo-dsl sweep"):
            command = command.replace("-n 10", "-n 1")  # the same command, fewer trials
        code, out = _run(command, capsys)
        assert code == 0, (command, out)
        lines = out.splitlines()
        for i, want in enumerate(shown):
            if want == "...":
                break
            assert lines[i] == want, command


def test_trials_on_the_tour_strategy_explains_both_failures(tour: Path,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    (command,) = [c for c, _ in _sessions() if c.startswith("etrobo-dsl trials")]
    _fix_as_the_readme_says(tour, capsys)
    code, out = _run(command + " --workers 2", capsys)
    assert code == 0
    assert "completed               28/30" in out
    reasons = out[out.index("runs that failed, by reason"):].splitlines()[1:5]
    assert reasons[0] == "  front wheel left the mat in lap: 1  (trials 21)"
    assert reasons[1].startswith("    trial 21: front wheel left the mat at 0.9 s in lap, x ")
    assert reasons[2] == "  plan ended before the goal gate: 1  (trials 28)"
    assert reasons[3].startswith("    trial 28: plan ended at 18.3 s at odometry 6000 mm (course s ")


def test_the_tutorial_paths_commands_run(monkeypatch: pytest.MonkeyPatch,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    path = README[README.index("## Tutorial path"):README.index("## The language, both syntaxes")]
    commands = [line[2:].split("  #")[0].strip() for line in path.splitlines() if line.startswith("$ ")]
    assert len(commands) >= 3
    for row in re.findall(r"\| `(examples/[^`]+)`", path):
        assert (ROOT / row.split(" ")[0]).exists(), row
    monkeypatch.chdir(ROOT)
    for command in commands:
        code, out = _run(command, capsys)
        assert code == 0, (command, out)
