"""Output files written in one step (trace -o, schema -o, fmt --write), fmt on folders,
and messages that stay short and say what to do (rule, long lines, unknown primitives)."""

from __future__ import annotations

import stat
from pathlib import Path

import pytest

from .conftest import ROOT, run_cli

R = "strategies/r_course.etr"
REQS = "strategies/requirements.yaml"
EX1 = ROOT / "examples" / "01_line_trace.etr"


def _names(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_old_names_in_tracefile_are_the_fileio_helpers() -> None:
    from etrobo_dsl import fileio, tracefile

    assert tracefile.atomic_output is fileio.atomic_output
    assert tracefile.check_output_path is fileio.check_output_path
    assert tracefile.OutputError is fileio.OutputError


def test_trace_and_schema_write_the_file_they_print(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    shown = run_cli(["trace", R, "-r", REQS], capsys)
    assert run_cli(["trace", R, "-r", REQS, "-o", str(tmp_path / "m.md")], capsys).code == shown.code
    assert (tmp_path / "m.md").read_text(encoding="utf-8") == shown.out
    shown = run_cli(["schema"], capsys)
    assert run_cli(["schema", "-o", str(tmp_path / "s.json")], capsys).code == 0
    assert (tmp_path / "s.json").read_text(encoding="utf-8") == shown.out
    assert _names(tmp_path) == ["m.md", "s.json"]  # no temporary file left behind


def test_trace_refuses_an_unwritable_output_and_keeps_the_old_file(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "m.md"
    target.write_text("old", encoding="utf-8")
    (tmp_path / "sub").write_text("a file, not a folder", encoding="utf-8")
    got = run_cli(["trace", R, "-r", REQS, "-o", str(tmp_path / "sub" / "m.md")], capsys)
    assert got.code == 2 and "cannot write the matrix" in got.err and "hint:" in got.err
    assert target.read_text(encoding="utf-8") == "old"
    assert _names(tmp_path) == ["m.md", "sub"]


def test_trace_names_a_broken_strategy_once(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "list.yaml"
    bad.write_text("- strategy\n- oval\n", encoding="utf-8")
    got = run_cli(["trace", str(bad), "-r", REQS], capsys)
    assert got.code == 2
    first = got.err.splitlines()[0]
    assert f"{bad}:1:1:" in first and first.count(str(bad)) == 1, first


def test_fmt_on_a_folder_formats_the_etr_files_under_it(tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "sub").mkdir()
    (tmp_path / ".hidden").mkdir()
    text = EX1.read_text(encoding="utf-8")
    for rel in ("b.etr", "sub/a.etr", ".hidden/c.etr"):
        (tmp_path / rel).write_text(text, encoding="utf-8")
    (tmp_path / "notes.yaml").write_text("not: a strategy\n", encoding="utf-8")
    (tmp_path / "b.etr").chmod(0o755)
    got = run_cli(["fmt", "--check", str(tmp_path)], capsys)
    checked = [line.split()[-1] for line in got.out.splitlines() if line.startswith("would reformat")]
    if got.code == 0:  # the example is already canonical
        assert "2 files already formatted" in got.out
    else:
        assert checked == [str(tmp_path / "b.etr"), str(tmp_path / "sub" / "a.etr")]
    assert run_cli(["fmt", "--write", str(tmp_path)], capsys).code == 0
    assert run_cli(["fmt", "--check", str(tmp_path)], capsys).out.strip() == "2 files already formatted"
    assert stat.S_IMODE((tmp_path / "b.etr").stat().st_mode) == 0o755  # the file keeps its mode
    assert (tmp_path / ".hidden" / "c.etr").read_text(encoding="utf-8") == text  # hidden: untouched
    assert _names(tmp_path) == [".hidden", "b.etr", "notes.yaml", "sub"]


def test_rule_without_a_code_says_what_to_type(capsys: pytest.CaptureFixture[str]) -> None:
    got = run_cli(["rule"], capsys)
    assert got.code == 2
    assert got.err.startswith("usage: etrobo-dsl rule")
    assert "etrobo-dsl rule E101" in got.err and "--list" in got.err
    assert "E001" not in got.text  # not the whole list
    assert run_cli(["rule", "--list"], capsys).out.startswith("E001")


def _long_line_strategy(tmp_path: Path) -> Path:
    """A strategy whose 9,000-character line has an error at column 4,500."""
    path = tmp_path / "long.etr"
    path.write_text(f"strategy demo\nparam a = 1 # {'x' * 4470}\nparam b = @ # {'y' * 4500}\n",
                    encoding="utf-8")
    return path


def test_lint_cuts_a_long_source_line_around_the_caret(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    path = _long_line_strategy(tmp_path)
    got = run_cli(["lint", str(path)], capsys)
    assert got.code == 1
    lines = got.out.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith(f"{path}:3:11: E001"))
    source, caret = lines[at + 1], lines[at + 2]
    assert len(source) < 120 and source.rstrip().endswith("…")
    assert source[caret.index("^")] == "@"  # the caret still points at the error


def test_lint_keeps_a_short_line_whole() -> None:
    from etrobo_dsl.lint.output import SNIPPET_WIDTH, _clip

    line = "    do line_trase(edge=left)"
    assert _clip(line, 8, 18) == (line, 8, 18)
    long_line = "a" * 50 + "@" + "b" * 5000
    shown, col, stop = _clip(long_line, 51, 52)
    assert shown.startswith("…") and shown.endswith("…") and shown[col - 1] == "@"
    assert len(shown) == SNIPPET_WIDTH + 2 and stop == col + 1


def test_unknown_primitive_hint_mentions_a_missing_plugin(capsys: pytest.CaptureFixture[str]) -> None:
    got = run_cli(["lint", "examples/04_custom_primitive/creep_demo.etr"], capsys)
    if "E101" not in got.out:  # the example's plugin is installed here: nothing to say
        pytest.skip("the etrobo-creep plugin is installed")
    assert "plugin package" in got.out and "pip install" in got.out
    assert "primitives" in got.out  # where to see what is installed


def test_a_close_name_keeps_its_short_hint(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "typo.etr"
    path.write_text("strategy demo\nplan {\n  section go { do line_trase(edge=left) "
                    "until course_distance >= 1000 mm }\n}\n", encoding="utf-8")
    got = run_cli(["lint", str(path)], capsys)
    hint = next(line for line in got.out.splitlines() if line.startswith("  hint:"))
    assert hint == "  hint: did you mean 'line_trace'?"


def test_sim_header_keeps_a_long_course_path_on_one_line(tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    """A path in the run's header is never broken at the console width (80 when piped)."""
    deep = tmp_path.joinpath(*["a-rather-long-folder-name"] * 6)
    deep.mkdir(parents=True)
    course = deep / "straight.yaml"
    course.write_text((ROOT / "etrobo_dsl/data/courses/straight.yaml").read_text())
    got = run_cli(["sim", "tests/cli/data/short.etr", "--course", str(course)], capsys)
    assert got.code == 0, got.text
    header = got.out.splitlines()[0]
    assert header.endswith(f"on course {course}, seed 0: not completed"), got.out


def test_sim_prints_the_trace_path_as_written_not_as_markup(tmp_path: Path,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    """Square brackets in a path are not rich markup: the path is printed as it is."""
    trace = tmp_path / "run[red]1.npz"
    got = run_cli(["sim", "tests/cli/data/short.etr", "--trace", str(trace)], capsys)
    assert got.code == 0, got.text
    assert trace.exists()
    assert f"  trace: {trace}\n" in got.out, got.out
