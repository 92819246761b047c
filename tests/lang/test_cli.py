"""``etrobo-dsl fmt`` and ``etrobo-dsl convert``, run in-process."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.lang import load_file

from .conftest import DATA

UGLY = "strategy t\nmachine m { initial a   # start here\n state a { do stop() on done -> b } final b }\n"


def test_fmt_prints_canonical_text(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "s.etr"
    f.write_text(UGLY)
    assert main(["fmt", str(f)]) == 0
    out = capsys.readouterr().out
    assert "  initial a  # start here\n" in out
    assert f.read_text() == UGLY  # printing changes nothing


def test_fmt_check_lists_files_that_would_change(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    ugly, clean = tmp_path / "ugly.etr", tmp_path / "clean.etr"
    ugly.write_text(UGLY)
    assert main(["fmt", str(ugly)]) == 0
    clean.write_text(capsys.readouterr().out)
    assert main(["fmt", "--check", str(ugly), str(clean)]) == 1
    out = capsys.readouterr().out
    assert f"would reformat {ugly}" in out and str(clean) not in out
    assert main(["fmt", "--check", str(clean)]) == 0


def test_fmt_write_rewrites_in_place(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "s.etr"
    f.write_text(UGLY)
    assert main(["fmt", "--write", str(f)]) == 0
    first = f.read_text()
    assert first != UGLY and "# start here" in first
    assert main(["fmt", "--write", str(f)]) == 0
    assert f.read_text() == first  # idempotent
    assert [p.name for p in tmp_path.iterdir()] == ["s.etr"]  # no temporary file left


def test_fmt_refuses_a_file_with_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "bad.etr"
    f.write_text("strategy t\nmachine m { state a { on done b } }\n")
    assert main(["fmt", "--write", str(f)]) == 1
    err = capsys.readouterr().err
    assert f"{f}:2:" in err and "E001" in err and "^" in err
    assert f.read_text() == "strategy t\nmachine m { state a { on done b } }\n"


@pytest.mark.parametrize("argv", [["fmt", "nope.etr"], ["convert", "nope.etr", "--to", "yaml"],
                                  ["fmt", "x.yaml"]])
def test_unreadable_or_wrong_file_exits_2(argv: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "x.yaml").write_text("strategy: t\n")
    assert main(argv) == 2
    assert "Traceback" not in capsys.readouterr().err


@pytest.mark.parametrize("source, to", [("full.etr", "yaml"), ("full.yaml", "etr")])
def test_convert_there_and_back(source: str, to: str, tmp_path: Path) -> None:
    out = tmp_path / f"converted.{to}"
    assert main(["convert", str(DATA / source), "--to", to, "-o", str(out)]) == 0
    assert load_file(out).strategy == load_file(DATA / source).strategy
    back = tmp_path / f"back{Path(source).suffix}"
    assert main(["convert", str(out), "--to", "etr" if to == "yaml" else "yaml", "-o", str(back)]) == 0
    assert load_file(back).strategy == load_file(DATA / source).strategy


def test_convert_refuses_a_file_with_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "bad.yaml"
    f.write_text("strategy: t\nrobto: x\n")
    assert main(["convert", str(f), "--to", "etr"]) == 1
    captured = capsys.readouterr()
    assert "E005" in captured.err and captured.out == ""


def test_convert_to_stdout(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["convert", str(DATA / "full.yaml"), "--to", "etr"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("# A strategy that uses every feature of the language")  # the header comment
    assert "\nstrategy full_demo\n" in out


def test_output_with_another_meaning_is_never_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    """A writer bug must not reach the user's file: fmt checks its output loads back equal."""
    from etrobo_dsl.lang import writer_etr

    f = tmp_path / "s.etr"
    f.write_text(UGLY)
    real = writer_etr.transition
    monkeypatch.setattr(writer_etr, "transition", lambda t: real(t).replace("-> b", "-> a"))
    assert main(["fmt", "--write", str(f)]) == 2
    assert f.read_text() == UGLY
    assert "different meaning" in capsys.readouterr().err
