"""The JSON Schema (draft 2020-12) of the YAML syntax, generated from the catalog.

Editors with a YAML language server use it for completion and hover help: primitive
names and docs come from the catalog, so the schema cannot drift from it. Argument
values live inside expression strings, which the linter (not the schema) checks.
"""

from __future__ import annotations

from typing import Any

from etrobo_dsl.catalog import Catalog, Kind, Primitive, default_catalog
from etrobo_dsl.catalog.spec import DRIVES

DRAFT = "https://json-schema.org/draft/2020-12/schema"
GOAL_DOC = ("this item passes the goal gate: the target counts the budgets up to and "
            "including it")
IDENT = r"^[A-Za-z_][A-Za-z0-9_]*$"
REQ_ID = r"^[A-Za-z][A-Za-z0-9_-]*$"
#: `name(args)` with an optional `-> value` binding (the expression grammar checks the rest)
CALL = r"^\s*[A-Za-z_][A-Za-z0-9_]*\s*(\(.*\))?\s*(->\s*[A-Za-z_][A-Za-z0-9_]*\s*)?$"


def _signature(p: Primitive) -> str:
    args = ", ".join(f"{a.name}=..." for a in p.params if a.required)
    return f"{p.name}({args})"


def _drives(p: Primitive) -> str:
    """`` (drives: steered_trike)`` for a primitive or argument not on every drive."""
    only = [f"{a.name}=: {', '.join(a.drives)}" for a in p.params if a.drives != DRIVES]
    if p.drives != DRIVES:
        only.insert(0, ", ".join(p.drives))
    return f" (drives: {'; '.join(only)})" if only else ""


def _call_of(kinds: tuple[Kind, ...], catalog: Catalog, what: str, machines: bool) -> dict[str, Any]:
    prims = [p for k in kinds for p in catalog.of_kind(k)]
    names = "|".join(p.name for p in prims)
    listing = "\n".join(f"- {_signature(p)}: {p.doc}{_drives(p)}" for p in prims)
    choice: dict[str, Any] = {
        "type": "string",
        "description": f"{what}\n\n{listing}",
        "examples": [_signature(p) for p in prims],
    }
    if machines:  # a state may call a machine of the file, so any name is allowed
        choice["pattern"] = CALL
    else:
        choice["pattern"] = rf"^\s*({names})\s*(\(.*\))?\s*$"
    return choice


def _actions(ref: str) -> dict[str, Any]:
    return {"oneOf": [{"$ref": ref}, {"type": "array", "items": {"$ref": ref}}]}


def json_schema(catalog: Catalog | None = None) -> dict[str, Any]:
    """The schema as a JSON-compatible dict."""
    cat = catalog if catalog is not None else default_catalog()
    conditions = ", ".join(cat.names(Kind.CONDITION))
    quantity = {"type": ["string", "number"],
                "description": "a number with a unit: `15 mm`, `200 ms`, `50 %`, `0.8`; "
                               "or an expression of params"}
    one = REQ_ID.strip("^$")
    reqs = {"description": "requirement ids this element realises (traceability)",
            "oneOf": [{"type": "array", "items": {"type": "string", "pattern": REQ_ID}},
                      {"type": "string", "pattern": rf"^\s*{one}(\s*,\s*{one})*\s*$"}]}
    defs: dict[str, Any] = {
        "quantity": quantity,
        "reqs": reqs,
        "action": _call_of((Kind.ACTION,), cat, "An action, or a machine of this file "
                           "(a sub-machine); `read_barcode() -> layout` binds its value.", True),
        "controller": _call_of((Kind.CONTROLLER,), cat, "A line-trace controller.", False),
        "condition": {"type": "string", "minLength": 1,
                      "description": "A condition: detectors and readings combined with "
                                     f"and/or/not and comparisons. Conditions: {conditions}.",
                      "examples": ["distance >= 300 mm", "wheel_stall(for=200 ms)",
                                   "t_junction", "elapsed >= 8 s or done"]},
        "param": {"oneOf": [
            {"$ref": "#/$defs/quantity"},
            {"type": "object", "additionalProperties": False, "required": ["value"],
             "properties": {"value": {"$ref": "#/$defs/quantity"},
                            "range": {"type": "array", "minItems": 2, "maxItems": 2,
                                      "items": {"$ref": "#/$defs/quantity"}},
                            "doc": {"type": "string"}, "req": {"$ref": "#/$defs/reqs"}}}]},
        "transition": {
            "type": "object", "additionalProperties": False, "required": ["when", "goto"],
            "properties": {"when": {"$ref": "#/$defs/condition",
                                    "description": "the event (YAML reads `on:` as a boolean)"},
                           "if": {"$ref": "#/$defs/condition", "description": "guard"},
                           "goto": {"type": "string", "pattern": IDENT},
                           "effect": _actions("#/$defs/action"),
                           "req": {"$ref": "#/$defs/reqs"}}},
        "state": {"oneOf": [
            {"const": "final", "description": "a final state"},
            {"type": "object", "additionalProperties": False,
             "properties": {
                 "do": {"$ref": "#/$defs/action"},
                 "entry": _actions("#/$defs/action"), "exit": _actions("#/$defs/action"),
                 "transitions": {"type": "array", "items": {"$ref": "#/$defs/transition"}},
                 "timeout": {"type": "object", "additionalProperties": False,
                             "required": ["after", "goto"],
                             "properties": {"after": {"$ref": "#/$defs/quantity"},
                                            "goto": {"type": "string", "pattern": IDENT}}},
                 "final": {"type": "boolean"}, "req": {"$ref": "#/$defs/reqs"}}}]},
        "machine": {
            "type": "object", "additionalProperties": False, "required": ["states"],
            "properties": {
                "params": {"type": "object", "propertyNames": {"pattern": IDENT},
                           "additionalProperties": {"$ref": "#/$defs/param"}},
                "req": {"$ref": "#/$defs/reqs"},
                "initial": {"type": "string", "pattern": IDENT},
                "transitions": {"type": "array", "items": {"$ref": "#/$defs/transition"},
                                "description": "machine-level: checked first, in every state"},
                "states": {"type": "object", "propertyNames": {"pattern": IDENT},
                           "additionalProperties": {"$ref": "#/$defs/state"}}}},
        "section": {
            "type": "object", "additionalProperties": False, "required": ["section", "do"],
            "properties": {"section": {"type": "string", "pattern": IDENT},
                           "do": {"$ref": "#/$defs/action"},
                           "until": {"$ref": "#/$defs/condition"},
                           "budget": {"$ref": "#/$defs/quantity",
                                      "description": "REQ02 checkpoint time"},
                           "goal": {"type": "boolean", "description": GOAL_DOC},
                           "req": {"$ref": "#/$defs/reqs"}}},
        "run": {
            "type": "object", "additionalProperties": False, "required": ["run"],
            "properties": {"run": {"type": "string", "pattern": CALL,
                                   "description": "a machine of this file, with arguments"},
                           "as": {"type": "string", "pattern": IDENT},
                           "budget": {"$ref": "#/$defs/quantity"},
                           "goal": {"type": "boolean", "description": GOAL_DOC},
                           "req": {"$ref": "#/$defs/reqs"}}},
    }
    return {
        "$schema": DRAFT,
        "title": "etrobo-dsl strategy (YAML syntax)",
        "description": "A line-tracing robot's whole contest run: header, params, "
                       "calibration, control profiles, the course plan and state machines.",
        "type": "object",
        "additionalProperties": False,
        "required": ["strategy"],
        "properties": {
            "strategy": {"type": "string", "pattern": IDENT, "description": "strategy name"},
            "robot": {"type": "string", "description": "robot profile: a shipped name, or a "
                      "path to a profile file relative to the strategy file"},
            "course": {"type": "string", "description": "course: a shipped name, or a path to "
                       "a course file relative to the strategy file"},
            "target": {"$ref": "#/$defs/quantity", "description": "REQ02 course target time"},
            "req": {"$ref": "#/$defs/reqs"},
            "params": {"type": "object", "propertyNames": {"pattern": IDENT},
                       "additionalProperties": {"$ref": "#/$defs/param"}},
            "calibration": {
                "type": "object", "additionalProperties": False,
                "properties": {"black": {"type": ["string", "number"]},
                               "white": {"type": ["string", "number"]},
                               "threshold": {"$ref": "#/$defs/quantity"},
                               "req": {"$ref": "#/$defs/reqs"}}},
            "profiles": {"type": "object", "propertyNames": {"pattern": IDENT},
                         "additionalProperties": {"oneOf": [
                             {"$ref": "#/$defs/controller"},
                             {"type": "object", "additionalProperties": False,
                              "required": ["controller"],
                              "properties": {"controller": {"$ref": "#/$defs/controller"},
                                             "req": {"$ref": "#/$defs/reqs"}}}]}},
            "plan": {"type": "array",
                     "items": {"oneOf": [{"$ref": "#/$defs/section"}, {"$ref": "#/$defs/run"}]}},
            "machines": {"type": "object", "propertyNames": {"pattern": IDENT},
                         "additionalProperties": {"$ref": "#/$defs/machine"}},
        },
        "$defs": defs,
    }
