"""The IR and lint findings as plain JSON data, and back, checked field by field.

The lint result cache (:mod:`etrobo_dsl.lintcache`) keeps a checked strategy on disk
in this form. Nothing read back is trusted: :func:`decode_strategy` and
:func:`decode_diagnostics` build only the IR's own node classes, each from exactly
its fields, each field of its declared kind (a string, a whole number, a tuple of
nodes of the allowed classes...), and raise :class:`ValueError` for anything else.
No code is run and no class is named by the data beyond this module's table.

Layout: a node is ``{"t": "Call", "func": ..., "args": [...], "span": [...]}``; a
:class:`~etrobo_dsl.ir.Span` is ``[file, line, column, end_line, end_column]``;
tuples are lists. JSON keeps ``15`` and ``15.0`` apart and writes floats exactly, so
a decoded strategy equals the one encoded, spans included.
"""

from __future__ import annotations

from dataclasses import fields
from typing import Any, Callable

from etrobo_dsl import ir
from etrobo_dsl.diagnostics import Diagnostic, Fix, Severity

#: bump when the layout changes
FORMAT = 1

EXPR = ("Number", "Name", "String", "Call", "Unary", "Binary")
PLAN_ITEM = ("Section", "RunMachine")

# field kinds: a string names one check; a tuple is (kind, allowed node classes)
STR, OPT_STR, INT, NUM, BOOL, SPAN, STRS = "str", "str?", "int", "num", "bool", "span", "strs"
NODE, OPT_NODE, NODES = "node", "node?", "nodes"

#: every IR class the data may name, with the kind of each of its fields
SCHEMA: dict[str, dict[str, Any]] = {
    "Number": {"value": NUM, "unit": OPT_STR, "span": SPAN},
    "Name": {"id": STR, "span": SPAN},
    "String": {"value": STR, "span": SPAN},
    "Arg": {"name": OPT_STR, "value": (NODE, EXPR), "span": SPAN},
    "Call": {"func": STR, "args": (NODES, ("Arg",)), "span": SPAN},
    "Unary": {"op": STR, "operand": (NODE, EXPR), "span": SPAN},
    "Binary": {"op": STR, "left": (NODE, EXPR), "right": (NODE, EXPR), "span": SPAN},
    "Param": {"name": STR, "default": (NODE, EXPR), "low": (OPT_NODE, EXPR),
              "high": (OPT_NODE, EXPR), "doc": OPT_STR, "reqs": STRS, "span": SPAN},
    "Calibration": {"black": (NODE, EXPR), "white": (NODE, EXPR), "threshold": (NODE, EXPR),
                    "reqs": STRS, "span": SPAN},
    "Profile": {"name": STR, "controller": (NODE, ("Call",)), "reqs": STRS, "span": SPAN},
    "ActionRef": {"call": (NODE, ("Call",)), "bind": OPT_STR, "span": SPAN},
    "Transition": {"event": (NODE, EXPR), "target": STR, "guard": (OPT_NODE, EXPR),
                   "effects": (NODES, ("ActionRef",)), "reqs": STRS, "span": SPAN},
    "Timeout": {"after": (NODE, EXPR), "target": STR, "span": SPAN},
    "State": {"name": STR, "do": (OPT_NODE, ("ActionRef",)), "entry": (NODES, ("ActionRef",)),
              "exit": (NODES, ("ActionRef",)), "transitions": (NODES, ("Transition",)),
              "timeout": (OPT_NODE, ("Timeout",)), "final": BOOL, "reqs": STRS, "span": SPAN},
    "Machine": {"name": STR, "initial": OPT_STR, "states": (NODES, ("State",)),
                "transitions": (NODES, ("Transition",)), "params": (NODES, ("Param",)),
                "reqs": STRS, "initial_span": SPAN, "span": SPAN},
    "Section": {"name": STR, "do": (NODE, ("ActionRef",)), "until": (OPT_NODE, EXPR),
                "budget": (OPT_NODE, EXPR), "reqs": STRS, "span": SPAN, "goal": BOOL},
    "RunMachine": {"machine": (NODE, ("Call",)), "name": OPT_STR, "budget": (OPT_NODE, EXPR),
                   "reqs": STRS, "span": SPAN, "goal": BOOL},
    "Strategy": {"name": STR, "robot": OPT_STR, "course": OPT_STR, "target": (OPT_NODE, EXPR),
                 "params": (NODES, ("Param",)), "calibration": (OPT_NODE, ("Calibration",)),
                 "profiles": (NODES, ("Profile",)), "plan": (NODES, PLAN_ITEM),
                 "machines": (NODES, ("Machine",)), "reqs": STRS, "span": SPAN},
}
CLASSES: dict[str, type] = {name: getattr(ir, name) for name in SCHEMA}
#: nesting the decoder follows (the loader keeps expressions to 100 levels)
MAX_DEPTH = 400


def _bad(what: str) -> ValueError:
    return ValueError(f"cached IR: {what}")


# --------------------------------------------------------------------------- encoding


def _span_json(span: ir.Span | None) -> list[Any] | None:
    if span is None:
        return None
    return [span.file, span.line, span.column, span.end_line, span.end_column]


def encode(node: Any) -> Any:
    """An IR node as JSON data (see the module docstring)."""
    name = type(node).__name__
    if name not in SCHEMA or CLASSES[name] is not type(node):
        raise TypeError(f"not an IR node: {node!r}")
    out: dict[str, Any] = {"t": name}
    for f in fields(CLASSES[name]):
        kind = SCHEMA[name][f.name]
        value = getattr(node, f.name)
        if kind == SPAN:
            out[f.name] = _span_json(value)
        elif isinstance(kind, tuple):
            if kind[0] == NODES:
                out[f.name] = [encode(v) for v in value]
            else:
                out[f.name] = None if value is None else encode(value)
        else:
            out[f.name] = list(value) if kind == STRS else value
    return out


# --------------------------------------------------------------------------- decoding


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _span(v: Any) -> ir.Span | None:
    if v is None:
        return None
    if not (isinstance(v, list) and len(v) == 5 and isinstance(v[0], str)
            and all(_is_int(x) for x in v[1:])):
        raise _bad(f"span {v!r:.60}")
    return ir.Span(*v)


_SCALAR: dict[str, Callable[[Any], bool]] = {
    STR: lambda v: isinstance(v, str),
    OPT_STR: lambda v: v is None or isinstance(v, str),
    INT: _is_int,
    NUM: lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
    BOOL: lambda v: isinstance(v, bool),
    STRS: lambda v: isinstance(v, list) and all(isinstance(x, str) for x in v),
}


def decode(data: Any, allowed: tuple[str, ...], depth: int = 0) -> Any:
    """The IR node ``data`` encodes; its class must be one of ``allowed``."""
    if depth > MAX_DEPTH:
        raise _bad("nested too deeply")
    if not isinstance(data, dict):
        raise _bad(f"a node is a mapping, got {type(data).__name__}")
    name = data.get("t")
    if name not in allowed:
        raise _bad(f"{name!r:.40} where {'/'.join(allowed)} belongs")
    schema = SCHEMA[name]
    if len(data) != len(schema) + 1 or any(k not in data for k in schema):
        raise _bad(f"{name}: fields {sorted(data)!r:.80}")
    kwargs: dict[str, Any] = {}
    for field_name, kind in schema.items():
        v = data[field_name]
        if kind == SPAN:
            kwargs[field_name] = _span(v)
        elif isinstance(kind, tuple):
            how, classes = kind
            if how == NODES:
                if not isinstance(v, list):
                    raise _bad(f"{name}.{field_name} is a list")
                kwargs[field_name] = tuple(decode(x, classes, depth + 1) for x in v)
            elif v is None and how == OPT_NODE:
                kwargs[field_name] = None
            else:
                kwargs[field_name] = decode(v, classes, depth + 1)
        elif not _SCALAR[kind](v):
            raise _bad(f"{name}.{field_name}: {v!r:.40}")
        else:
            kwargs[field_name] = tuple(v) if kind == STRS else v
    return CLASSES[name](**kwargs)


def encode_strategy(strategy: ir.Strategy) -> Any:
    return encode(strategy)


def decode_strategy(data: Any) -> ir.Strategy:
    """The strategy ``data`` encodes, or :class:`ValueError`."""
    out = decode(data, ("Strategy",))
    assert isinstance(out, ir.Strategy)
    return out


def encode_diagnostics(diags: tuple[Diagnostic, ...] | list[Diagnostic]) -> list[Any]:
    return [[d.code, d.name, d.severity.value, d.message, _span_json(d.span), d.hint,
             [[_span_json(f.span), f.replacement] for f in d.fixes]] for d in diags]


def decode_diagnostics(data: Any) -> tuple[Diagnostic, ...]:
    """The findings ``data`` encodes, or :class:`ValueError`."""
    if not isinstance(data, list):
        raise _bad("findings are a list")
    out = []
    severities = {s.value: s for s in Severity}
    for item in data:
        if not (isinstance(item, list) and len(item) == 7
                and all(isinstance(x, str) for x in item[:4])
                and item[2] in severities and (item[5] is None or isinstance(item[5], str))
                and isinstance(item[6], list)):
            raise _bad(f"finding {item!r:.60}")
        fixes = []
        for fix in item[6]:
            if not (isinstance(fix, list) and len(fix) == 2 and fix[0] is not None
                    and isinstance(fix[1], str)):
                raise _bad(f"fix {fix!r:.60}")
            fixes.append(Fix(_span(fix[0]), fix[1]))  # type: ignore[arg-type]
        out.append(Diagnostic(item[0], item[1], severities[item[2]], item[3], _span(item[4]),
                              item[5], tuple(fixes)))
    return tuple(out)
