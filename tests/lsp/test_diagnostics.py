"""Diagnostics through a real client: the same findings as `lint`, as the user types."""

from __future__ import annotations

from pathlib import Path

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

from etrobo_dsl.lint import lint_file
from tests.lsp.support import change, open_doc

pytestmark = pytest.mark.asyncio


async def test_a_shipped_strategy_has_no_findings(client: LanguageClient, workdir: Path) -> None:
    for name in ("r_course.etr", "r_course.yaml"):
        _uri, diags = await open_doc(client, workdir / name,
                                     language="yaml" if name.endswith("yaml") else "etr")
        assert diags == [], (name, [d.message for d in diags])


@pytest.mark.parametrize("name,wrong,right", [
    ("r_course.etr", "on done -> climb", "on done -> clmb"),
    ("r_course.yaml", "goto: climb", "goto: clmb"),
])
async def test_a_change_gets_the_findings_lint_gives(client: LanguageClient, workdir: Path,
                                                    name: str, wrong: str, right: str) -> None:
    path = workdir / name
    text = path.read_text()
    uri, _ = await open_doc(client, path)
    broken = text.replace(wrong, right, 1)
    diags = await change(client, uri, 2, broken)
    path.write_text(broken)
    want = [d for d in lint_file(str(path)).diagnostics]
    assert [(d.code, d.range.start.line + 1, d.range.start.character + 1) for d in diags] == \
        [(d.code, d.span.line, d.span.column) for d in want if d.span]
    e104 = [d for d in diags if d.code == "E104"]
    assert e104 and e104[0].severity == types.DiagnosticSeverity.Error
    assert "clmb" in e104[0].message
    related = e104[0].related_information or []  # the hint comes along, as related information
    assert related and "climb" in related[0].message and related[0].message.startswith("hint: ")
    assert related[0].location.range == e104[0].range
    assert e104[0].source == "etrobo-dsl"
    # fixing it clears the findings again
    assert await change(client, uri, 3, text) == []


async def test_a_file_that_does_not_parse_gets_its_syntax_error(client: LanguageClient,
                                                                workdir: Path) -> None:
    path = workdir / "r_course.etr"
    text = path.read_text().replace("state square {", "state square {{", 1)
    _uri, diags = await open_doc(client, path, text)
    e001 = [d for d in diags if d.code == "E001"]
    assert e001 and e001[0].range.start.line == text[:text.index("{{")].count("\n")


async def test_inline_suppressions_and_project_config_apply(client: LanguageClient,
                                                            tmp_path: Path) -> None:
    (tmp_path / "pyproject.toml").write_text('[tool.etrobo-dsl]\nignore = ["W110"]\n')
    text = ("strategy s\ncourse oval\nprofile unused = pid(kp=1, speed=40 %)\n"
            "plan {\n  section a {\n    do line_trace(edge=left)\n"
            "    until course_distance >= 100 mm\n  }\n}\n")
    _uri, diags = await open_doc(client, tmp_path / "s.etr", text)
    assert [d.code for d in diags] == []
    (tmp_path / "pyproject.toml").write_text("[tool.etrobo-dsl]\n")
    _uri, diags = await open_doc(client, tmp_path / "t.etr", text)
    assert [d.code for d in diags] == ["W110"]


async def test_garbage_never_takes_the_server_down(client: LanguageClient, tmp_path: Path) -> None:
    inputs = ["", "\x00\x01", "strategy", "machine m { state", "{" * 500, "plan: [[[",
              "strategy: s\nplan: !!python/object:os.system ls\n", "é" * 1000,
              "strategy s\nplan { section a { do line_trace( } }"]
    for i, text in enumerate(inputs):
        suffix = ".yaml" if ":" in text else ".etr"
        _uri, diags = await open_doc(client, tmp_path / f"g{i}{suffix}", text)
        assert isinstance(diags, list)
    # the server still answers
    _uri, diags = await open_doc(client, tmp_path / "ok.etr",
                                 "strategy s\ncourse oval\nplan {\n  section a {\n"
                                 "    do line_trace(edge=left)\n"
                                 "    until course_distance >= 100 mm\n  }\n}\n")
    assert diags == []


async def test_a_syntax_error_does_not_make_suppressions_look_unused(client: LanguageClient,
                                                                     workdir: Path) -> None:
    """r_course.etr holds an `ignore[W211]`: while the file does not parse, no rule ran,
    so the suppression cannot be judged unused (W901) — only the syntax error shows."""
    path = workdir / "r_course.etr"
    assert "ignore[W211]" in path.read_text()
    text = path.read_text().replace("state square {", "state square {{", 1)
    _uri, diags = await open_doc(client, path, text)
    assert [d.code for d in diags] == ["E001"]
