"""docs/cli.md is generated from the parsers (tools/gen_cli_doc.py) and must be current;
its examples must parse and name files that exist."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

from etrobo_dsl.cli.main import COMMANDS

from .conftest import ROOT


def _tool() -> ModuleType:
    spec = importlib.util.spec_from_file_location("gen_cli_doc", ROOT / "tools" / "gen_cli_doc.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("gen_cli_doc", module)
    spec.loader.exec_module(module)
    return module


GEN = _tool()


def test_docs_cli_md_is_current() -> None:
    current = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    assert current == GEN.render(), "docs/cli.md is out of date: run python tools/gen_cli_doc.py --write"


def test_check_mode_reports_a_stale_page(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    stale = tmp_path / "cli.md"
    stale.write_text("# old\n", encoding="utf-8")
    monkeypatch.setattr(GEN, "DOC", stale)
    monkeypatch.setattr(GEN, "ROOT", tmp_path)
    assert GEN.main(["--check"]) == 1
    assert "out of date" in capsys.readouterr().err
    assert GEN.main(["--write"]) == 0 and GEN.main(["--check"]) == 0


@pytest.mark.parametrize("name", list(COMMANDS))
def test_every_command_is_documented_with_a_valid_example(name: str) -> None:
    page = GEN.render()
    parser = GEN.command_parser(name)
    assert f"## etrobo-dsl {name}\n" in page
    for action in parser._actions:  # every option of the parser is on the page
        for flag in action.option_strings:
            if flag not in ("-h", "--help"):
                assert f"`{flag}" in page.split(f"## etrobo-dsl {name}\n")[1].split("\n## ")[0]
    args = GEN.example_args(name)
    parser.parse_args(args)  # SystemExit (a usage error) fails the test
    for word in args:  # the files an example names exist in the repository
        if word.startswith(("strategies/", "examples/")):
            assert (ROOT / word).exists(), word
    assert set(GEN.EXIT_CODES[name]) <= {0, 1, 2} and 0 in GEN.EXIT_CODES[name]
