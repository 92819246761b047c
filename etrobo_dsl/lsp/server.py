"""``etrobo-dsl lsp``: the Language Server Protocol over stdio, on pygls.

Every feature reads one :class:`~etrobo_dsl.lsp.analysis.Analysis` per open
document, rebuilt a short moment after each change (a burst of keystrokes is linted
once). Handlers never raise to the client: a failure is logged to the client
(``window/logMessage``) and the request answers "nothing here". Nothing is printed
to stdout, which carries the protocol.

Positions: LSP lines are 0-based, ours 1-based; columns are counted in characters
(code points), which equals the protocol's UTF-16 units for every character of the
Basic Multilingual Plane.
"""

from __future__ import annotations

import asyncio
import functools
import gc
import logging
import re
import time
from pathlib import Path
from typing import Any, Callable, TypeVar

from lsprotocol import types as t
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path

from etrobo_dsl import __version__
from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Span
from etrobo_dsl.lsp import analysis as an
from etrobo_dsl.lsp.index import RENAMEABLE

#: seconds to wait after a change before linting (a burst of changes is linted once)
DEBOUNCE_S = 0.03
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_SEVERITY = {Severity.ERROR: t.DiagnosticSeverity.Error,
             Severity.WARNING: t.DiagnosticSeverity.Warning,
             Severity.INFO: t.DiagnosticSeverity.Information}
_SYMBOL_KIND = {"section": t.SymbolKind.Event, "run": t.SymbolKind.Event,
                "machine": t.SymbolKind.Class, "state": t.SymbolKind.EnumMember,
                "profile": t.SymbolKind.Function, "param": t.SymbolKind.Constant}
_COMPLETION_KIND = {"keyword": t.CompletionItemKind.Keyword,
                    "primitive": t.CompletionItemKind.Function,
                    "machine": t.CompletionItemKind.Class,
                    "argument": t.CompletionItemKind.Property,
                    "state": t.CompletionItemKind.EnumMember,
                    "profile": t.CompletionItemKind.Reference,
                    "param": t.CompletionItemKind.Constant,
                    "unit": t.CompletionItemKind.Unit,
                    "condition": t.CompletionItemKind.Event}

F = TypeVar("F", bound=Callable[..., Any])
log = logging.getLogger("etrobo_dsl.lsp")


class StrategyServer(LanguageServer):
    def __init__(self) -> None:
        super().__init__("etrobo-dsl", __version__)
        self.analyses: dict[str, an.Analysis] = {}
        self.pending: dict[str, asyncio.Task[None]] = {}

    # ------------------------------------------------------------------ documents
    def analysis(self, uri: str) -> an.Analysis | None:
        """The analysis of the document's current text (rebuilt now if a change is
        still waiting for its lint)."""
        doc = self.workspace.get_text_document(uri)
        current = self.analyses.get(uri)
        if current is None or current.text != doc.source:
            current = self.refresh(uri)
        return current

    def refresh(self, uri: str) -> an.Analysis:
        doc = self.workspace.get_text_document(uri)
        path = to_fs_path(uri) or uri
        t0 = time.perf_counter()
        # a lint builds many short-lived objects: no collections in between, and the
        # one they are due is left until the diagnostics are on their way
        previous = self.analyses.get(uri)  # freed after the publishing, too
        gc.disable()
        try:
            result = an.analyse(path, doc.source, previous)
            self.analyses[uri] = result
            self.text_document_publish_diagnostics(t.PublishDiagnosticsParams(
                uri=uri, version=doc.version, diagnostics=[to_lsp(d) for d in result.diagnostics]))
        finally:
            gc.enable()
        del previous
        log.debug("linted %s in %.0f ms", uri.rsplit("/", 1)[-1], (time.perf_counter() - t0) * 1000)
        return result

    def schedule(self, uri: str) -> None:
        old = self.pending.pop(uri, None)
        if old is not None:
            old.cancel()
        self.pending[uri] = asyncio.ensure_future(self._later(uri))

    async def _later(self, uri: str) -> None:
        try:
            await asyncio.sleep(DEBOUNCE_S)
            self.refresh(uri)
        except asyncio.CancelledError:
            pass
        except Exception:  # noqa: BLE001 - logged to the client, never raised into pygls
            log.exception("linting %s failed", uri)


def safe(default: Any = None) -> Callable[[F], F]:
    """A handler that logs its failure to the client and answers ``default``."""

    def wrap(fn: F) -> F:
        @functools.wraps(fn)
        def inner(*args: Any, **kwargs: Any) -> Any:
            try:
                return fn(*args, **kwargs)
            except Exception:  # noqa: BLE001 - the server must never go down on an input
                log.exception("%s failed", fn.__name__)
                return default
        return inner  # type: ignore[return-value]
    return wrap


# ---------------------------------------------------------------------- conversions
def lsp_range(span: Span | None) -> t.Range:
    if span is None:
        return t.Range(t.Position(0, 0), t.Position(0, 0))
    return t.Range(t.Position(span.line - 1, span.column - 1),
                   t.Position(span.end_line - 1, max(span.end_column - 1, 0)))


@functools.cache
def _rules_doc() -> str | None:
    """The URI of docs/rules.md in a development checkout (looked up once), else None."""
    docs = Path(__file__).resolve().parents[2] / "docs" / "rules.md"
    return from_fs_path(str(docs)) if docs.is_file() else None


def _rule_href(code: str, name: str) -> str | None:
    docs = _rules_doc()
    return f"{docs}#{code.lower()}-{name}" if docs else None


def to_lsp(d: Diagnostic) -> t.Diagnostic:
    rng = lsp_range(d.span)
    related = None
    if d.hint and d.span is not None:
        uri = from_fs_path(d.span.file) or d.span.file
        related = [t.DiagnosticRelatedInformation(t.Location(uri, rng), f"hint: {d.hint}")]
    href = _rule_href(d.code, d.name)
    return t.Diagnostic(
        # the hint goes with the finding as related information (editors show it beneath);
        # without a location to attach it to, it stays in the message
        range=rng, message=d.message + (f"\nhint: {d.hint}" if d.hint and related is None else ""),
        severity=_SEVERITY.get(d.severity, t.DiagnosticSeverity.Error), code=d.code,
        code_description=t.CodeDescription(href=href) if href else None,
        source="etrobo-dsl", related_information=related,
        data={"name": d.name, "fixes": len(d.fixes)})


def _pos(p: t.Position) -> tuple[int, int]:
    return p.line + 1, p.character + 1


# ---------------------------------------------------------------------- the server
def build() -> StrategyServer:
    server = StrategyServer()
    _features(server)
    return server


def _features(server: StrategyServer) -> None:  # noqa: C901 - one registration per feature
    @server.feature(t.TEXT_DOCUMENT_DID_OPEN)
    @safe()
    def did_open(ls: StrategyServer, params: t.DidOpenTextDocumentParams) -> None:
        ls.refresh(params.text_document.uri)

    @server.feature(t.TEXT_DOCUMENT_DID_CHANGE)
    @safe()
    def did_change(ls: StrategyServer, params: t.DidChangeTextDocumentParams) -> None:
        ls.schedule(params.text_document.uri)

    @server.feature(t.TEXT_DOCUMENT_DID_SAVE)
    @safe()
    def did_save(ls: StrategyServer, params: t.DidSaveTextDocumentParams) -> None:
        ls.refresh(params.text_document.uri)  # the folder's configuration may have changed

    @server.feature(t.TEXT_DOCUMENT_DID_CLOSE)
    @safe()
    def did_close(ls: StrategyServer, params: t.DidCloseTextDocumentParams) -> None:
        uri = params.text_document.uri
        ls.analyses.pop(uri, None)
        task = ls.pending.pop(uri, None)
        if task is not None:
            task.cancel()
        ls.text_document_publish_diagnostics(t.PublishDiagnosticsParams(uri=uri, diagnostics=[]))

    @server.feature(t.TEXT_DOCUMENT_HOVER)
    @safe()
    def hover(ls: StrategyServer, params: t.HoverParams) -> t.Hover | None:
        a = ls.analysis(params.text_document.uri)
        text = an.hover(a, *_pos(params.position)) if a is not None else None
        if not text:
            return None
        return t.Hover(contents=t.MarkupContent(kind=t.MarkupKind.Markdown, value=text))

    @server.feature(t.TEXT_DOCUMENT_COMPLETION,
                    t.CompletionOptions(trigger_characters=[">", "=", "(", ",", " ", ":"]))
    @safe()
    def completion(ls: StrategyServer, params: t.CompletionParams) -> t.CompletionList | None:
        a = ls.analysis(params.text_document.uri)
        if a is None:
            return None
        items = [t.CompletionItem(
            label=c.label, kind=_COMPLETION_KIND.get(c.kind), detail=c.detail or None,
            documentation=t.MarkupContent(kind=t.MarkupKind.Markdown, value=c.doc) if c.doc else None,
            insert_text=c.insert) for c in an.complete(a, *_pos(params.position))]
        return t.CompletionList(is_incomplete=False, items=items)

    @server.feature(t.TEXT_DOCUMENT_DEFINITION)
    @safe()
    def definition(ls: StrategyServer, params: t.DefinitionParams) -> t.Location | None:
        a = ls.analysis(params.text_document.uri)
        if a is None or a.index is None:
            return None
        occ = a.index.at(*_pos(params.position))
        target = a.index.definition(occ) if occ is not None else None
        if target is None:
            return None
        return t.Location(params.text_document.uri, lsp_range(target.span))

    @server.feature(t.TEXT_DOCUMENT_REFERENCES)
    @safe()
    def references(ls: StrategyServer, params: t.ReferenceParams) -> list[t.Location] | None:
        a = ls.analysis(params.text_document.uri)
        if a is None or a.index is None:
            return None
        occ = a.index.at(*_pos(params.position))
        if occ is None:
            return None
        found = a.index.references(occ, params.context.include_declaration)
        return [t.Location(params.text_document.uri, lsp_range(o.span)) for o in found]

    @server.feature(t.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    @safe()
    def symbols(ls: StrategyServer, params: t.DocumentSymbolParams) -> list[t.DocumentSymbol] | None:
        a = ls.analysis(params.text_document.uri)
        return [_symbol(o) for o in an.outline(a)] if a is not None else None

    @server.feature(t.TEXT_DOCUMENT_PREPARE_RENAME)
    @safe()
    def prepare_rename(ls: StrategyServer, params: t.PrepareRenameParams) -> t.Range | None:
        a = ls.analysis(params.text_document.uri)
        occ = a.index.at(*_pos(params.position)) if a is not None and a.index else None
        if occ is None or occ.kind not in RENAMEABLE or a is None or a.stale:
            return None
        return lsp_range(occ.span)

    @server.feature(t.TEXT_DOCUMENT_RENAME)
    def rename(ls: StrategyServer, params: t.RenameParams) -> t.WorkspaceEdit | None:
        return _rename(ls, params)

    @server.feature(t.TEXT_DOCUMENT_FORMATTING)
    @safe()
    def formatting(ls: StrategyServer, params: t.DocumentFormattingParams) -> list[t.TextEdit] | None:
        return _format(ls, params.text_document.uri)

    @server.feature(t.TEXT_DOCUMENT_CODE_ACTION,
                    t.CodeActionOptions(code_action_kinds=[t.CodeActionKind.QuickFix,
                                                           t.CodeActionKind.SourceFixAll,
                                                           t.CodeActionKind.RefactorRewrite]))
    @safe()
    def code_action(ls: StrategyServer, params: t.CodeActionParams) -> list[t.CodeAction] | None:
        return _code_actions(ls, params)


def _symbol(o: an.Outline) -> t.DocumentSymbol:
    rng = t.Range(t.Position(o.line - 1, o.column - 1), t.Position(o.end_line - 1, o.end_column - 1))
    return t.DocumentSymbol(name=o.name, detail=o.kind,
                            kind=_SYMBOL_KIND.get(o.kind, t.SymbolKind.Variable),
                            range=rng, selection_range=t.Range(rng.start, rng.start),
                            children=[_symbol(c) for c in o.children] or None)


def _rename(ls: StrategyServer, params: t.RenameParams) -> t.WorkspaceEdit | None:
    from pygls.exceptions import JsonRpcInvalidParams

    uri = params.text_document.uri
    a = ls.analysis(uri)
    occ = a.index.at(*_pos(params.position)) if a is not None and a.index else None
    if a is None or a.index is None or occ is None or occ.kind not in RENAMEABLE:
        raise JsonRpcInvalidParams("nothing to rename here: put the cursor on a state, "
                                   "machine, profile or param name")
    if a.stale:
        raise JsonRpcInvalidParams("the file does not parse at the moment; fix it before renaming")
    new = params.new_name
    if not _IDENT.match(new):
        raise JsonRpcInvalidParams(f"'{new}' is not a name (letters, digits and _, "
                                   "not starting with a digit)")
    if new in an.KEYWORDS:
        raise JsonRpcInvalidParams(f"'{new}' is a keyword")
    if new != occ.name and new in a.index.names(occ.kind, occ.scope):
        where = f" in machine '{occ.scope}'" if occ.scope else ""
        raise JsonRpcInvalidParams(f"a {occ.kind} '{new}' exists already{where}")
    edits = [t.TextEdit(lsp_range(o.span), new) for o in a.index.references(occ)]
    return t.WorkspaceEdit(changes={uri: edits})


def _whole(text: str) -> t.Range:
    lines = text.split("\n")
    return t.Range(t.Position(0, 0), t.Position(len(lines) - 1, len(lines[-1])))


def _format(ls: StrategyServer, uri: str) -> list[t.TextEdit] | None:
    from etrobo_dsl.errors import EtroboError
    from etrobo_dsl.lang import format_source

    a = ls.analysis(uri)
    if a is None:
        return None
    if a.syntax != "etr":  # as `etrobo-dsl fmt`: YAML has no canonical layout of its own
        ls.window_show_message(t.ShowMessageParams(
            t.MessageType.Info, "etrobo-dsl: formatting is for .etr files (as `etrobo-dsl fmt`)"))
        return None
    if a.strategy is None or any(d.is_error and d.code.startswith("E0") for d in a.diagnostics):
        ls.window_show_message(t.ShowMessageParams(
            t.MessageType.Warning, "etrobo-dsl: the file has syntax errors; not formatted"))
        return None
    try:
        new = format_source(a.text, a.path)
    except EtroboError as exc:
        ls.window_show_message(t.ShowMessageParams(t.MessageType.Warning,
                                                   f"etrobo-dsl: not formatted: {exc}"))
        return None
    return [] if new == a.text else [t.TextEdit(_whole(a.text), new)]


def _overlaps(span: Span | None, rng: t.Range) -> bool:
    if span is None:
        return False
    start, end = (span.line - 1, span.column - 1), (span.end_line - 1, span.end_column - 1)
    return not (end < (rng.start.line, rng.start.character) or
                start > (rng.end.line, rng.end.character))


def _code_actions(ls: StrategyServer, params: t.CodeActionParams) -> list[t.CodeAction]:
    uri = params.text_document.uri
    a = ls.analysis(uri)
    if a is None:
        return []
    out: list[t.CodeAction] = []
    for d in a.diagnostics:
        if not d.fixes or not _overlaps(d.span, params.range):
            continue
        for fix in d.fixes:
            out.append(t.CodeAction(
                title=f"{d.code}: replace with '{fix.replacement}'", kind=t.CodeActionKind.QuickFix,
                diagnostics=[to_lsp(d)], is_preferred=len(d.fixes) == 1,
                edit=t.WorkspaceEdit(changes={uri: [t.TextEdit(lsp_range(fix.span), fix.replacement)]})))
    fix_all = _fix_all_action(a, uri)
    if fix_all is not None:
        out.append(fix_all)
    convert = _convert_action(a, uri)
    if convert is not None:
        out.append(convert)
    return out


def _fix_all_action(a: an.Analysis, uri: str) -> t.CodeAction | None:
    """What `etrobo-dsl lint --fix` would do to the document, as one edit."""
    from etrobo_dsl.lint import load_config
    from etrobo_dsl.lint.fix import fix_text, fixable

    if not any(fixable(d) for d in a.diagnostics):
        return None
    result = fix_text(a.text, a.path, config=load_config(Path(a.path).parent))
    if not result.changed:
        return None
    return t.CodeAction(
        title=f"Fix all: {result.fixed} finding{'s' if result.fixed != 1 else ''} "
              "(etrobo-dsl lint --fix)",
        kind=t.CodeActionKind.SourceFixAll,
        edit=t.WorkspaceEdit(changes={uri: [t.TextEdit(_whole(a.text), result.new)]}))


def _convert_action(a: an.Analysis, uri: str) -> t.CodeAction | None:
    """"Convert to the other syntax": a new file beside this one, when there is none."""
    from etrobo_dsl.errors import EtroboError
    from etrobo_dsl.lang import convert_source

    if a.strategy is None or a.stale or any(d.is_error for d in a.diagnostics):
        return None
    target = "yaml" if a.syntax == "etr" else "etr"
    path = Path(to_fs_path(uri) or a.path)
    new_path = path.with_suffix(".yaml" if target == "yaml" else ".etr")
    if new_path.exists() or new_path == path:
        return None
    try:
        text = convert_source(a.strategy, a.text, a.syntax, target, a.path)
    except EtroboError:
        return None
    new_uri = from_fs_path(str(new_path)) or str(new_path)
    return t.CodeAction(
        title=f"Convert to {'YAML' if target == 'yaml' else '.etr'} ({new_path.name})",
        kind=t.CodeActionKind.RefactorRewrite,
        edit=t.WorkspaceEdit(document_changes=[
            t.CreateFile(uri=new_uri, options=t.CreateFileOptions(overwrite=False,
                                                                  ignore_if_exists=True)),
            t.TextDocumentEdit(
                text_document=t.OptionalVersionedTextDocumentIdentifier(uri=new_uri, version=None),
                edits=[t.TextEdit(t.Range(t.Position(0, 0), t.Position(0, 0)), text)])]))


class _ClientLog(logging.Handler):
    """Log records to the client as ``window/logMessage`` (stdout is the protocol)."""

    LEVELS = {logging.ERROR: t.MessageType.Error, logging.WARNING: t.MessageType.Warning,
              logging.INFO: t.MessageType.Info}

    def __init__(self, server: StrategyServer) -> None:
        super().__init__(logging.INFO)
        self.server = server

    def emit(self, record: logging.LogRecord) -> None:
        try:
            self.server.window_log_message(t.LogMessageParams(
                self.LEVELS.get(record.levelno, t.MessageType.Log), self.format(record)))
        except Exception:  # noqa: BLE001 - logging must never take the server down
            pass


def serve() -> int:
    server = build()
    handler = _ClientLog(server)
    handler.setFormatter(logging.Formatter("%(name)s: %(message)s"))
    log.addHandler(handler)
    log.setLevel(logging.INFO)
    log.propagate = False
    logging.getLogger("pygls").addHandler(handler)
    logging.getLogger("pygls").propagate = False
    server.start_io()
    return 0
