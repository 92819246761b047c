"""``--set name=value`` items: parsed with the expression grammar (E010 when bad).

Only the text is checked here; whether ``name`` is a declared param and the value
fits its dimension and range is the linter's job.
"""

from __future__ import annotations

import re

from etrobo_dsl.diagnostics import Diagnostic
from etrobo_dsl.ir import Expr, Span
from etrobo_dsl.lang.codes import diag
from etrobo_dsl.lang.parser import parse

_ITEM = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*=(.*)\Z", re.S)
_PATH = "--set"


def parse_overrides(items: "list[str] | tuple[str, ...]") -> tuple[dict[str, Expr], tuple[Diagnostic, ...]]:
    """``["back_up=20mm"]`` -> ``({"back_up": Number(20, "mm")}, ())``.

    Spans point into the item text (file ``--set``, line = the item's position in
    the list, so several bad items can be told apart).
    """
    values: dict[str, Expr] = {}
    diags: list[Diagnostic] = []
    for number, item in enumerate(items, start=1):
        m = _ITEM.match(item)
        if m is None:
            diags.append(diag("E010", f"--set {item!r}: expected NAME=VALUE",
                              Span(_PATH, number, 1, number, len(item) + 1),
                              "e.g. --set back_up=20mm (a param name, '=', then a value with its unit)"))
            continue
        name, text = m.group(1), m.group(2)
        if not text.strip():
            diags.append(diag("E010", f"--set {item!r}: no value after '='",
                              Span(_PATH, number, 1, number, len(item) + 1), "e.g. --set back_up=20mm"))
            continue
        node, found = parse(text, "expr_start", _PATH, number, m.start(2) + 1,
                            context=f"--set {item!r}: ")
        if node is None or found:  # a value with a finding (a number too large) is not used
            for d in found:
                diags.append(diag("E010", d.message, d.span, d.hint))
            continue
        if name in values:
            diags.append(diag("E010", f"--set {item!r}: '{name}' is set twice",
                              Span(_PATH, number, 1, number, len(item) + 1), "keep one --set per param"))
        values[name] = node
    return values, tuple(diags)
