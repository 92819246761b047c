"""`etrobo-dsl lint --fix` and `--diff` on mutated copies of the shipped R strategy."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.lint import lint_file
from etrobo_dsl.lint.fix import fix_text

pytest.importorskip("etrobo_dsl.lang")
ROOT = Path(__file__).resolve().parents[2]

#: misspellings planted in the R strategy: (original, mutated), every occurrence
MISSPELT = {
    "etr": [("course R\n", "course RR\n"), ("robot nxtrike", "robot nxtrik"),
            ("profile=curve)", "profile=curv)"), ("-> climb\n", "-> clmb\n"),
            ("do climb_step()", "do climb_stp()"), ("edge=right, profile=board", "edge=rigt, profile=board"),
            ("on wheel_stall(", "on wheel_stal("), ("radius=210 mm", "radus=210 mm"),
            ("run figure_l(", "run figure_k("), ("  black = sample", "  blak = sample")],
    "yaml": [("course: R\n", "course: RR\n"), ("robot: nxtrike", "robot: nxtrik"),
             ("profile=curve)", "profile=curv)"), ("goto: climb\n", "goto: clmb\n"),
             ("do: climb_step()", "do: climb_stp()"), ("edge=right, profile=board", "edge=rigt, profile=board"),
             ("when: wheel_stall(", "when: wheel_stal("), ("radius=210 mm", "radus=210 mm"),
             ("    until: course_distance >= 3600 mm", "    untill: course_distance >= 3600 mm"),
             ("- run: figure_l(", "- run: figure_k("), ("  black: sample", "  blak: sample")],
}


def _mutated(syntax: str, tmp_path: Path, extra: list[tuple[str, str]] = ()) -> tuple[str, Path]:
    original = (ROOT / "strategies" / f"r_course.{syntax}").read_text(encoding="utf-8")
    text = original
    for old, new in MISSPELT[syntax] + list(extra):
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / f"r_course.{syntax}"
    path.write_text(text, encoding="utf-8")
    return original, path


@pytest.mark.parametrize("syntax", ["etr", "yaml"])
def test_fix_restores_the_misspelt_strategy_byte_for_byte(
        syntax: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    original, path = _mutated(syntax, tmp_path)
    before = lint_file(str(path)).diagnostics
    assert len(before) >= len(MISSPELT[syntax])
    assert main(["lint", str(path)]) == 1
    assert f"{len(before)} of them are fixable with `etrobo-dsl lint --fix`" \
        in capsys.readouterr().out
    assert main(["lint", "--fix", str(path)]) == 0
    out = capsys.readouterr().out
    assert f"Fixed {len(before)} findings in 1 file." in out and "All clean" in out
    assert path.read_text(encoding="utf-8") == original
    assert lint_file(str(path)).diagnostics == ()
    # a second run changes nothing
    assert main(["lint", "--fix", str(path)]) == 0
    assert "Nothing to fix." in capsys.readouterr().out
    assert path.read_text(encoding="utf-8") == original


@pytest.mark.parametrize("syntax", ["etr", "yaml"])
def test_a_missing_unit_is_suggested_not_applied(syntax: str, tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    unitless = ("distance >= 260 mm", "distance >= 260")
    original, path = _mutated(syntax, tmp_path, [unitless])
    assert main(["lint", "--fix", str(path)]) == 1
    (d,) = lint_file(str(path)).diagnostics
    assert d.code == "E303" and not d.fixes
    assert path.read_text(encoding="utf-8") == original.replace(*unitless)


def test_diff_shows_the_edits_and_writes_nothing(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    _original, path = _mutated("etr", tmp_path)
    mutated = path.read_bytes()
    assert main(["lint", "--diff", str(path)]) == 1
    out = capsys.readouterr().out
    assert f"--- {path}\n+++ {path}\n" in out
    assert "\n-course RR\n" in out and "\n+course R\n" in out
    assert "-    on done -> clmb\n+    on done -> climb\n" in out
    assert path.read_bytes() == mutated
    clean = tmp_path / "clean.etr"
    clean.write_bytes((ROOT / "strategies" / "r_course.etr").read_bytes())
    assert main(["lint", "--diff", str(clean)]) == 0
    assert capsys.readouterr().out == ""


def test_an_unparsable_file_is_left_untouched(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "broken.etr"
    text = "strategy demo\nplan {\n  section go { do line_trase(edge=left) until }\n}\n"
    path.write_text(text, encoding="utf-8")
    assert main(["lint", "--fix", str(path)]) == 1
    assert "Nothing to fix." in capsys.readouterr().out
    assert path.read_text(encoding="utf-8") == text


def test_line_ends_and_byte_order_mark_are_kept() -> None:
    text = "\ufeffstrategy demo\r\nplan {\r\n  section go { do line_trase(edge=left) " \
           "until course_distance >= 1 m }  # keep me\r\n}\r\n"
    result = fix_text(text, "t.etr")
    assert result.fixed == 1
    assert result.new == text.replace("line_trase", "line_trace")
