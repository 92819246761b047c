"""``etrobo-dsl primitives``: list the catalog with parameters, units, ranges and docs."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--kind", choices=("action", "condition", "controller"),
                        help="only primitives of this kind")
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    parser.add_argument("--markdown", action="store_true",
                        help="the parameters and defaults as a Markdown table (the one in etrobo-dsl help mechanisms)")
    parser.add_argument("name", nargs="?", help="show one primitive")


def _bound(b: object) -> Any:
    from etrobo_dsl.catalog import RobotLimit

    if isinstance(b, RobotLimit):
        return f"{'-' if b.negate else ''}robot.{b.key}"
    return b


def describe(p: Any) -> dict[str, Any]:
    return {
        "name": p.name, "kind": p.kind.value, "doc": p.doc, "completes": p.completes,
        "events": list(p.events), "sensors": list(p.sensors),
        "value": p.value.value if hasattr(p.value, "value") else p.value,
        "produces": p.produces, "sensor_event": p.sensor_event, "technology": p.technology,
        "drives": list(p.drives),
        "params": [{"name": a.name, "kind": a.kind,
                    "dimension": a.dim.value if a.dim is not None else None,
                    "unit": _unit(a.dim), "default": a.default, "required": a.required,
                    "min": _bound(a.min), "max": _bound(a.max), "choices": list(a.choices),
                    "doc": a.doc, "drives": list(a.drives)} for a in p.params],
    }


def _unit(dim: Any) -> str | None:
    from etrobo_dsl.units import CANONICAL

    return (CANONICAL.get(dim) or None) if dim is not None else None


def _param_line(a: dict[str, Any]) -> str:
    kind = a["kind"]
    if kind == "enum":
        what = "|".join(a["choices"])
    elif kind == "quantity":
        what = a["dimension"] or "number"
        if a["unit"]:
            what += f" [{a['unit']}]"
    else:
        what = kind
    extra = []
    if a["required"]:
        extra.append("required")
    elif a["default"] is not None:
        unit = f" {a['unit']}" if a["unit"] and kind == "quantity" else ""
        extra.append(f"default {a['default']}{unit}")
    if a["min"] is not None or a["max"] is not None:
        lo = "" if a["min"] is None else a["min"]
        hi = "" if a["max"] is None else a["max"]
        extra.append(f"range {lo}..{hi}")
    if a.get("only"):
        extra.append(f"only {a['only']}")
    tail = f" ({', '.join(extra)})" if extra else ""
    doc = f" - {a['doc']}" if a["doc"] else ""
    return f"    {a['name']}: {what}{tail}{doc}"


def _cell(a: dict[str, Any]) -> str:
    """One parameter in the table: ``name`` default, range."""
    unit = f" {a['unit']}" if a["unit"] and a["kind"] == "quantity" else ""
    if a["required"]:
        value = "required"
    elif a["default"] is None:
        value = "optional"
    else:
        value = f"{a['default']:g}{unit}" if isinstance(a["default"], float) else str(a["default"])
    if a["kind"] == "enum":
        value += f" ({'/'.join(a['choices'])})"
    elif a["min"] is not None or a["max"] is not None:
        lo = "" if a["min"] is None else f"{a['min']:g}" if isinstance(a["min"], float) else a["min"]
        hi = "" if a["max"] is None else f"{a['max']:g}" if isinstance(a["max"], float) else a["max"]
        value += f", {lo}..{hi}"
    return f"`{a['name']}` {value}"


def markdown_table(data: list[dict[str, Any]]) -> str:
    """Every primitive's parameters with their defaults and ranges (canonical units)."""
    lines = ["| primitive | kind | parameters: default (or required/optional), range |",
             "|---|---|---|"]
    for item in data:
        params = "; ".join(_cell(a) for a in item["params"]) or "–"
        lines.append(f"| `{item['name']}` | {item['kind']} | {params.replace('|', chr(92) + '|')} |")
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.catalog import default_catalog
    from etrobo_dsl.errors import UsageError

    catalog = default_catalog(plugins=not args.markdown)  # the docs' table: built-ins only
    prims = [p for p in catalog if args.kind is None or p.kind.value == args.kind]
    if args.name:
        prims = [p for p in prims if p.name == args.name]
        if not prims:
            import difflib

            close = difflib.get_close_matches(args.name, catalog.names(), n=1)
            raise UsageError(f"no primitive '{args.name}'",
                             hint=f"did you mean '{close[0]}'?" if close else None)
    data = [describe(p) for p in prims]
    if args.markdown:
        sys.stdout.write(markdown_table(data))
        return 0
    if args.json:
        sys.stdout.write(json.dumps(data, indent=2) + "\n")
        return 0
    for item in data:
        flags = []
        if item["kind"] == "action":
            flags.append("completes" if item["completes"] else "runs until ended")
        if item["value"]:
            flags.append("detector" if item["value"] == "bool" else f"reading: {item['value']}")
        if item["produces"]:
            flags.append(f"produces {item['produces']}")
        if item["sensors"]:
            flags.append("sensors: " + ", ".join(item["sensors"]))
        flags.append("drives: " + ", ".join(item["drives"]))
        sig = ", ".join(a["name"] for a in item["params"])
        print(f"{item['name']}({sig})  [{item['kind']}; {'; '.join(flags)}]")
        print(f"    {item['doc']}")
        for a in item["params"]:
            only = ", ".join(a["drives"]) if a["drives"] != item["drives"] else ""
            print(_param_line({**a, "only": only}))
        print()
    return 0
