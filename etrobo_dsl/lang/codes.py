"""Diagnostic codes the language layer emits (the E0xx family: syntax and schema).

One table, so the linter's rule documentation, ``etrobo-dsl rule E003`` and the tests
all read the same names. Every loader stage builds its findings through :func:`diag`.
"""

from __future__ import annotations

from etrobo_dsl.diagnostics import Diagnostic, Fix, Severity
from etrobo_dsl.ir import Span

#: code -> (readable name, one-line description)
SYNTAX_CODES: dict[str, tuple[str, str]] = {
    "E001": ("syntax-error", "the text (an .etr file or an expression) does not follow the grammar"),
    "E002": ("yaml-syntax", "the YAML file is not well-formed YAML"),
    "E003": ("yaml-duplicate-key", "a YAML mapping has the same key twice"),
    "E004": ("yaml-boolean-key", "a YAML key that YAML reads as a boolean (on, off, yes, no)"),
    "E005": ("unknown-key", "a key or setting the language does not have"),
    "E006": ("yaml-shape", "a value of the wrong kind (a list where a mapping belongs, ...)"),
    "E007": ("yaml-tag", "a YAML tag that would construct objects (!!python/object, ...)"),
    "E008": ("input-too-large", "input over the size, nesting or alias-expansion limits"),
    "E009": ("missing-key", "a required key or statement is missing"),
    "E010": ("bad-override", "a --set name=value item that cannot be parsed"),
    "E011": ("duplicate-setting", "a setting given twice where only one is allowed"),
}


def diag(code: str, message: str, span: Span | None, hint: str | None = None,
         fixes: tuple[Fix, ...] = ()) -> Diagnostic:
    """Build an error-level :class:`Diagnostic` for one of :data:`SYNTAX_CODES`."""
    name = SYNTAX_CODES[code][0]
    return Diagnostic(code, name, Severity.ERROR, message, span, hint, fixes)


def did_you_mean(word: str, choices: "list[str] | tuple[str, ...] | set[str]") -> str | None:
    """The closest of ``choices`` to ``word`` (difflib), or ``None``."""
    import difflib

    close = difflib.get_close_matches(word, sorted(choices), n=1, cutoff=0.6)
    return close[0] if close else None
