"""Hover, completion, navigation, rename, outline, formatting and code actions through
a real LSP client, on the shipped strategies (both syntaxes) and on broken copies."""

from __future__ import annotations

from pathlib import Path

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

from etrobo_dsl.lang import load_text
from etrobo_dsl.lint import lint_text
from tests.lsp.support import change, open_doc, position_of

pytestmark = pytest.mark.asyncio

BOTH = ["r_course.etr", "r_course.yaml"]
TD = types.TextDocumentIdentifier


def lang(name: str) -> str:
    return "yaml" if name.endswith(".yaml") else "etr"


async def _hover(client: LanguageClient, uri: str, pos: types.Position) -> str:
    result = await client.text_document_hover_async(types.HoverParams(TD(uri), pos))
    assert result is not None
    assert isinstance(result.contents, types.MarkupContent)
    return result.contents.value


@pytest.mark.parametrize("name", BOTH)
async def test_hover(client: LanguageClient, workdir: Path, name: str) -> None:
    path = workdir / name
    text = path.read_text()
    uri, _ = await open_doc(client, path, language=lang(name))
    # a primitive: its signature with units and its doc, from the catalog
    doc = await _hover(client, uri, position_of(text, "climb_step(", 2))
    assert "climb_step(" in doc and "done" in doc
    # a param: value, range and description
    doc = await _hover(client, uri, position_of(text, "back=back_up", 7))
    assert "back_up" in doc and "15 mm" in doc and "0 mm .. 30 mm" in doc
    # a state: its transitions
    target = "-> climb" if name.endswith(".etr") else "goto: climb"
    doc = await _hover(client, uri, position_of(text, target, len(target) - 2))
    assert "state **climb**" in doc and "figure_l" in doc and "->" in doc
    # a profile: its controller and gains
    doc = await _hover(client, uri, position_of(text, "profile=straight", 10))
    assert "advanced_pid(" in doc and "kp=" in doc
    # a requirement id: its text from the requirements file beside the strategy
    doc = await _hover(client, uri, position_of(text, "REQ01-11", 3))
    assert doc.startswith("**REQ01-11**") and len(doc) > 20


@pytest.mark.parametrize("name", BOTH)
async def test_go_to_definition_and_find_references(client: LanguageClient, workdir: Path,
                                                    name: str) -> None:
    path = workdir / name
    text = path.read_text()
    uri, _ = await open_doc(client, path, language=lang(name))
    use = "-> climb" if name.endswith(".etr") else "goto: climb"
    pos = position_of(text, use, len(use) - 1)
    loc = await client.text_document_definition_async(types.DefinitionParams(TD(uri), pos))
    assert isinstance(loc, types.Location)
    defined = "state climb" if name.endswith(".etr") else "climb:"
    want = position_of(text, defined, 0 if name.endswith(".yaml") else 6)
    assert (loc.range.start.line, loc.range.start.character) == (want.line, want.character)
    refs = await client.text_document_references_async(types.ReferenceParams(
        text_document=TD(uri), position=pos,
        context=types.ReferenceContext(include_declaration=True)))
    assert refs is not None and len(refs) == text.count(use) + 1
    # a profile used in many sections
    pos = position_of(text, "profile=straight", 9)
    refs = await client.text_document_references_async(types.ReferenceParams(
        text_document=TD(uri), position=pos,
        context=types.ReferenceContext(include_declaration=False)))
    assert refs is not None and len(refs) == text.count("profile=straight")


@pytest.mark.parametrize("name", BOTH)
async def test_rename_a_state_across_the_file(client: LanguageClient, workdir: Path,
                                              name: str) -> None:
    path = workdir / name
    text = path.read_text()
    uri, _ = await open_doc(client, path, language=lang(name))
    pos = position_of(text, "climb", 1, nth=text.count("climb_step") and 0)
    occurrence = text.index("-> climb" if name.endswith(".etr") else "goto: climb")
    pos = position_of(text, "climb", 1, nth=text[:occurrence].count("climb"))
    edit = await client.text_document_rename_async(types.RenameParams(TD(uri), pos, "mount"))
    assert edit is not None and edit.changes is not None
    new = _apply(text, edit.changes[uri])
    before = load_text(text, str(path)).strategy
    after = load_text(new, str(path)).strategy
    assert before is not None and after is not None
    m_before, m_after = before.machine("figure_l"), after.machine("figure_l")
    assert m_before and m_after
    assert [s.name for s in m_after.states] == \
        [("mount" if s.name == "climb" else s.name) for s in m_before.states]
    assert "climb_step()" in new  # the primitive of the same stem is not touched
    # every use moved with the definition: the renamed file lints as clean as before
    assert not [d.code for d in lint_text(new, str(path)).diagnostics if d.is_error]
    assert new.count("mount") == len(edit.changes[uri]) >= 2
    # a clash with an existing state of the same machine is refused with a reason
    with pytest.raises(Exception, match="exists already"):
        await client.text_document_rename_async(types.RenameParams(TD(uri), pos, "approach"))


def _apply(text: str, edits: list[types.TextEdit]) -> str:
    lines = text.split("\n")
    offsets = [0]
    for line in lines:
        offsets.append(offsets[-1] + len(line) + 1)

    def off(p: types.Position) -> int:
        return offsets[p.line] + p.character

    for e in sorted(edits, key=lambda e: off(e.range.start), reverse=True):
        text = text[:off(e.range.start)] + e.new_text + text[off(e.range.end):]
    return text


async def _complete(client: LanguageClient, uri: str, pos: types.Position) -> list[str]:
    result = await client.text_document_completion_async(types.CompletionParams(TD(uri), pos))
    assert result is not None
    items = result.items if isinstance(result, types.CompletionList) else result
    return [i.label for i in items]


async def test_completion_in_context(client: LanguageClient, workdir: Path) -> None:
    path = workdir / "r_course.etr"
    text = path.read_text()
    uri, _ = await open_doc(client, path)
    anchor = "    on done -> climb\n"
    at = text.index(anchor)

    async def typed(snippet: str) -> list[str]:
        new = text[:at] + snippet + "\n" + text[at:]
        await change(client, uri, 10 + len(snippet), new)
        return await _complete(client, uri, types.Position(text[:at].count("\n"), len(snippet)))

    assert {"climb", "approach", "finish"} <= set(await typed("    on done -> "))
    assert {"straight"} <= set(await typed("    do line_trace(edge=left, profile="))
    args = await typed("    do line_trace(")
    assert {"edge", "profile"} <= set(args)
    assert {"mm", "cm", "deg", "s", "%"} <= set(await typed("    timeout 10 "))
    conditions = await typed("    on ")
    assert {"done", "wheel_stall", "t_junction"} <= set(conditions)
    assert {"line_trace", "drive", "climb_step"} <= set(await typed("    do "))


async def test_outline_and_completion_survive_a_broken_edit(client: LanguageClient,
                                                            workdir: Path) -> None:
    path = workdir / "r_course.etr"
    text = path.read_text()
    uri, _ = await open_doc(client, path)
    symbols = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(TD(uri)))
    assert symbols is not None
    names = [s.name for s in symbols]  # type: ignore[union-attr]
    assert "start_straight" in names and "figure_l" in names
    figure_l = next(s for s in symbols if s.name == "figure_l" and s.detail == "machine")  # type: ignore[union-attr]
    assert "climb" in [c.name for c in figure_l.children or []]  # type: ignore[union-attr]
    # now break the file: it no longer parses
    at = text.index("    on done -> climb\n")
    broken = text[:at] + "    on done -> \n" + text[at:].replace("state square {", "state {", 1)
    diags = await change(client, uri, 2, broken)
    assert any(d.code.startswith("E0") for d in diags if isinstance(d.code, str))
    symbols = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(TD(uri)))
    assert symbols and "figure_l" in [s.name for s in symbols]  # type: ignore[union-attr]
    labels = await _complete(client, uri, types.Position(text[:at].count("\n"), 15))
    assert "climb" in labels  # from the last version that loaded


@pytest.mark.parametrize("name", BOTH)
async def test_formatting(client: LanguageClient, workdir: Path, name: str) -> None:
    """Formatting is `fmt`'s: .etr files to canonical layout; YAML is left alone."""
    path = workdir / name
    text = path.read_text()
    uri, _ = await open_doc(client, path, language=lang(name))
    opts = types.FormattingOptions(tab_size=2, insert_spaces=True)
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(TD(uri), opts))
    assert not edits  # the shipped files are in canonical form
    messy = text.replace("\n", "\n\n\n", 3) if name.endswith(".etr") else text
    if name.endswith(".etr"):
        await change(client, uri, 2, messy)
        edits = await client.text_document_formatting_async(
            types.DocumentFormattingParams(TD(uri), opts))
        assert edits and _apply(messy, edits) == text
    # a file that does not parse is refused, not mangled
    await change(client, uri, 3, text + "\n}}}{{{\n")
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(TD(uri), opts))
    assert not edits


@pytest.mark.parametrize("name,good,bad", [
    ("r_course.etr", "profile=straight", "profile=straigt"),
    ("r_course.yaml", "profile=straight", "profile=straigt"),
])
async def test_code_actions_apply_the_linters_fix(client: LanguageClient, workdir: Path,
                                                  name: str, good: str, bad: str) -> None:
    path = workdir / name
    text = path.read_text()
    uri, _ = await open_doc(client, path, language=lang(name))
    broken = text.replace(good, bad, 1)
    diags = await change(client, uri, 2, broken)
    e102 = [d for d in diags if d.code == "E102"]
    assert e102, [d.code for d in diags]
    actions = await client.text_document_code_action_async(types.CodeActionParams(
        TD(uri), e102[0].range, types.CodeActionContext(diagnostics=e102)))
    assert actions
    fixes = [a for a in actions if isinstance(a, types.CodeAction)
             and a.kind == types.CodeActionKind.QuickFix]
    assert fixes and fixes[0].edit is not None and fixes[0].edit.changes is not None
    assert _apply(broken, fixes[0].edit.changes[uri]) == text


async def test_convert_to_the_other_syntax(client: LanguageClient, tmp_path: Path,
                                           workdir: Path) -> None:
    path = tmp_path / "only.etr"
    path.write_text((workdir / "r_course.etr").read_text())
    uri, _ = await open_doc(client, path)
    actions = await client.text_document_code_action_async(types.CodeActionParams(
        TD(uri), types.Range(types.Position(0, 0), types.Position(0, 0)),
        types.CodeActionContext(diagnostics=[])))
    convert = [a for a in actions or [] if isinstance(a, types.CodeAction)
               and a.title.startswith("Convert to YAML")]
    assert convert and convert[0].edit and convert[0].edit.document_changes
    created, edit = convert[0].edit.document_changes
    assert isinstance(created, types.CreateFile) and created.uri.endswith("only.yaml")
    assert isinstance(edit, types.TextDocumentEdit)
    yaml_text = edit.edits[0].new_text
    assert load_text(yaml_text, "only.yaml").strategy == load_text(path.read_text(), "x.etr").strategy


async def test_fix_all_repairs_every_misspelling(client: LanguageClient, workdir: Path) -> None:
    path = workdir / "r_course.etr"
    text = path.read_text()
    uri, _ = await open_doc(client, path)
    broken = text.replace("profile=straight", "profile=straigt", 1).replace(
        "on done -> climb", "on done -> clim", 1).replace("climb_step()", "clim_step()", 1)
    diags = await change(client, uri, 2, broken)
    assert len(diags) == 3, [d.code for d in diags]
    actions = await client.text_document_code_action_async(types.CodeActionParams(
        TD(uri), types.Range(types.Position(0, 0), types.Position(0, 0)),
        types.CodeActionContext(diagnostics=[])))
    fix_all = [a for a in actions or [] if isinstance(a, types.CodeAction)
               and a.kind == types.CodeActionKind.SourceFixAll]
    assert fix_all and fix_all[0].edit and fix_all[0].edit.changes
    assert _apply(broken, fix_all[0].edit.changes[uri]) == text
