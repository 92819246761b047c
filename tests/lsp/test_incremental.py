"""The server's incremental loading gives the findings a whole `lint` gives, edit by edit."""

from __future__ import annotations

from pathlib import Path

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

from etrobo_dsl.ir import Span
from etrobo_dsl.lang import convert_source, load_text
from etrobo_dsl.lint import lint_text
from etrobo_dsl.lsp.analysis import Analysis, analyse, outline
from tests.lsp.support import change, open_doc, position_of

ROOT = Path(__file__).resolve().parents[2]
TD = types.TextDocumentIdentifier


def test_each_version_gets_the_whole_lint_findings(tmp_path: Path) -> None:
    path = str(tmp_path / "r_course.etr")
    text = (ROOT / "strategies" / "r_course.etr").read_text(encoding="utf-8")
    steps = [
        text.replace("on done -> climb", "on done -> clmb", 1),  # inside one machine
        # across machines: a state target and a parameter in two of them
        text.replace("on done -> climb", "on done -> clmb", 1)
            .replace("do circle_turn(angle=-120 deg", "do circle_turn(angle=-120 mm", 1),
        "# a line added on top moves every statement\n" + text,
        text.replace("state square {", "state square ", 1),  # does not parse
        text.replace("state square {", "state squar {", 1),  # mended, another finding
        text.replace("# etrobo: ignore[W211]", "# etrobo: ignore[W212]", 1),  # a suppression
        text,
    ]
    a = analyse(path, text)
    assert a.diagnostics == lint_text(text, path).diagnostics == ()
    for k, new in enumerate(steps):
        a = analyse(path, new, a)
        want = lint_text(new, path)
        assert a.diagnostics == want.diagnostics, k
        assert a.strategy == want.strategy, k
        assert bool(a.diagnostics) == (k not in (2, 6)), k  # the edits were seen
    assert a.loader.reparsed == 1  # only the statement whose comment changed back


def _names(a: Analysis) -> list[tuple[object, ...]]:
    """The index of a version: every occurrence and outline entry with its range."""
    assert a.index is not None and not a.stale
    def at(s: Span) -> tuple[int, int, int, int]:
        return (s.line, s.column, s.end_line, s.end_column)
    occ = [(o.kind, o.name, o.scope, o.definition, at(o.span)) for o in a.index.occurrences]
    return occ + [(o.kind, o.name, o.line, o.column, o.end_line, o.end_column) for o in outline(a)]


def test_the_index_after_lines_added_and_removed_is_the_fresh_one(tmp_path: Path) -> None:
    """Hover, definition, references, rename and the outline read the index: after lines
    move, it is the one a freshly opened document gets; so is the conversion."""
    path = str(tmp_path / "r_course.etr")
    text = (ROOT / "strategies" / "r_course.etr").read_text(encoding="utf-8")
    lines = text.split("\n")
    middle = next(n for n, line in enumerate(lines) if line.startswith("machine "))
    inside = next(n for n, line in enumerate(lines) if line.startswith("  state "))
    steps = ["# one\n# two\n" + text, text, "\n".join(lines[:middle] + ["", "# mid"] + lines[middle:]),
             "\n".join(lines[:inside] + ["  # inside"] + lines[inside:]), "\n" + text]
    a = analyse(path, text)
    _names(a)  # built, as after a hover: the next versions move the spans under it
    for k, new in enumerate(steps):
        a = analyse(path, new, a)
        assert a.loader.moved > 0, k  # the moving path answered
        assert _names(a) == _names(analyse(path, new)), k
        # "convert to the other syntax" places the comments by the strategy's spans
        assert a.strategy is not None
        assert convert_source(a.strategy, new, "etr", "yaml", path) == \
            convert_source(load_text(new, path).strategy, new, "etr", "yaml", path), k


@pytest.mark.asyncio
async def test_navigation_through_the_client_after_a_line_added_on_top(
        client: LanguageClient, workdir: Path) -> None:
    path = workdir / "r_course.etr"
    text = path.read_text()
    uri, _ = await open_doc(client, path)
    new = "# a new first line\n" + text
    assert await change(client, uri, 2, new) == []
    use = position_of(new, "-> climb", 7)
    loc = await client.text_document_definition_async(types.DefinitionParams(TD(uri), use))
    assert isinstance(loc, types.Location)
    want = position_of(new, "state climb", 6)
    assert (loc.range.start.line, loc.range.start.character) == (want.line, want.character)
    hover = await client.text_document_hover_async(types.HoverParams(TD(uri), use))
    assert hover is not None and "state **climb**" in str(hover.contents)
    edit = await client.text_document_rename_async(types.RenameParams(TD(uri), use, "mount"))
    assert edit is not None and edit.changes is not None
    lines = new.split("\n")
    for e in edit.changes[uri]:  # every edit covers the word "climb" of the moved text
        r = e.range
        assert r.start.line == r.end.line
        assert lines[r.start.line][r.start.character:r.end.character] == "climb"
    assert len(edit.changes[uri]) == new.count("-> climb") + 1
