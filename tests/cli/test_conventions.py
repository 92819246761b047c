"""CLI conventions: -V, exit codes in every command's --help, consistent metavars,
--color where colour is printed, help TOPIC for the installed reference pages, what
score adds up, and what sim names several traces."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from etrobo_dsl import __version__
from etrobo_dsl.cli.main import COMMANDS, _command_parser, main

ROOT = Path(__file__).resolve().parents[2]
STRATEGIES = ROOT / "strategies"


def _help(name: str) -> str:
    parser, _module = _command_parser(name)
    return parser.format_help()


def test_dash_capital_v_prints_the_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as end:
        main(["-V"])
    assert end.value.code == 0
    assert capsys.readouterr().out.strip() == f"etrobo-dsl {__version__}"


@pytest.mark.parametrize("name", list(COMMANDS))
def test_every_command_states_its_exit_codes(name: str) -> None:
    text = " ".join(_help(name).split())
    assert "Exit codes: 0 " in text or "Exit codes. 0" in text or re.search(r"[Ee]xit codes:? 0", text), name


def test_metavars_agree_across_commands() -> None:
    seen: dict[str, set[str]] = {}
    for name in COMMANDS:
        parser, _ = _command_parser(name)
        for action in parser._actions:  # noqa: SLF001 - argparse has no public listing
            for opt in action.option_strings:
                if opt in ("--seed", "--randomize", "--trials", "--workers", "--robot", "--course",
                           "--set", "--color"):
                    seen.setdefault(opt, set()).add(str(action.metavar or action.choices))
    assert seen["--seed"] == {"N"} and seen["--trials"] == {"N"} and seen["--workers"] == {"N"}
    assert seen["--randomize"] == {"KEYS"} and seen["--robot"] == {"ROBOT"}
    assert seen["--course"] == {"COURSE"} and seen["--set"] == {"NAME=VALUE"}
    assert len(seen["--color"]) == 1


@pytest.mark.parametrize("name", ["lint", "sim", "score", "trials", "sweep"])
def test_commands_that_print_colour_take_color(name: str) -> None:
    assert "--color {auto,always,never}" in _help(name)


def test_color_never_and_always(capsys: pytest.CaptureFixture[str]) -> None:
    r = str(STRATEGIES / "r_course.etr")
    assert main(["score", r, "--color", "always"]) == 0
    assert "\x1b[" in capsys.readouterr().out
    assert main(["score", r, "--color", "never"]) == 0
    assert "\x1b[" not in capsys.readouterr().out


def test_score_titles_what_it_was_given(capsys: pytest.CaptureFixture[str]) -> None:
    r = str(STRATEGIES / "r_course.etr")
    assert main(["score", r]) == 0
    assert capsys.readouterr().out.startswith("result (R)")
    assert main(["score", r, r]) == 0
    assert capsys.readouterr().out.startswith("combined result (R + R): not a team result")


def test_sim_with_several_files_names_each_trace(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    ex = ROOT / "examples"
    trace = tmp_path / "run.npz"
    assert main(["sim", str(ex / "01_line_trace.etr"), str(ex / "02_sections.etr"), "--trace", str(trace)]) == 0
    out = capsys.readouterr().out
    for stem in ("01_line_trace", "02_sections"):
        written = tmp_path / f"run-{stem}.npz"
        assert written.is_file() and f"trace: {written}" in out
    assert not trace.exists()
    assert "-STRATEGY_STEM" in " ".join(_help("sim").split())


def test_help_lists_and_prints_the_installed_pages(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["help"]) == 0
    listing = capsys.readouterr().out
    for page in sorted((ROOT / "docs").glob("*.md")):
        assert f"  {page.stem} " in listing
    assert main(["help", "language"]) == 0
    assert capsys.readouterr().out == (ROOT / "docs" / "language.md").read_text(encoding="utf-8")
    assert main(["help", "languag"]) == 2
    assert "did you mean 'language'?" in capsys.readouterr().err


def test_help_texts_name_only_what_is_installed(capsys: pytest.CaptureFixture[str]) -> None:
    pages = {p.stem for p in (ROOT / "docs").glob("*.md")}
    texts = [_help(name) for name in COMMANDS]
    assert main(["--help"]) == 0
    texts.append(capsys.readouterr().out)
    for text in texts:
        assert "README" not in text
        for page in re.findall(r"docs/([a-z-]+)\.md", text):
            assert page in pages
        for topic in re.findall(r"etrobo-dsl help ([a-z-]+)", " ".join(text.split())):
            assert topic in pages, topic


def test_convert_without_to_writes_the_other_syntax(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["convert", str(ROOT / "examples" / "02_sections.etr")]) == 0
    assert "\nstrategy: oval_sections\n" in capsys.readouterr().out
    assert main(["convert", str(ROOT / "examples" / "02_sections.yaml")]) == 0
    assert "\nstrategy oval_sections\n" in capsys.readouterr().out
