"""Builders of small strategies in both syntaxes from the same parts."""

from __future__ import annotations

import json

SYNTAXES = ("etr", "yaml")


def q(text: str) -> str:
    return json.dumps(text)


def section(syntax: str, do: str, until: str | None = "course_distance >= 1000 mm",
            header: dict[str, str] | None = None, params: dict[str, str] | None = None,
            profiles: dict[str, str] | None = None) -> str:
    """One plan section, with optional header lines, params and profiles."""
    header, params, profiles = header or {}, params or {}, profiles or {}
    if syntax == "etr":
        lines = ["strategy demo"] + [f"{k} {v}" for k, v in header.items()]
        lines += [f"param {k} = {v}" for k, v in params.items()]
        lines += [f"profile {k} = {v}" for k, v in profiles.items()]
        tail = f" until {until}" if until is not None else ""
        lines += ["plan {", f"  section go {{ do {do}{tail} }}", "}"]
        return "\n".join(lines) + "\n"
    lines = ["strategy: demo"] + [f"{k}: {q(v)}" for k, v in header.items()]
    if params:
        lines += ["params:"] + [f"  {k}: {q(v)}" for k, v in params.items()]
    if profiles:
        lines += ["profiles:"] + [f"  {k}: {q(v)}" for k, v in profiles.items()]
    lines += ["plan:", "  - section: go", f"    do: {q(do)}"]
    if until is not None:
        lines.append(f"    until: {q(until)}")
    return "\n".join(lines) + "\n"


def machine(syntax: str, states: list[tuple[str, str, list[tuple[str, str]]]],
            run: str = "m()", mparams: dict[str, str] | None = None,
            params: dict[str, str] | None = None) -> str:
    """A plan that runs machine ``m``; ``states`` = [(name, do, [(event, target)])];
    a final state ``finish`` is added."""
    mparams, params = mparams or {}, params or {}
    if syntax == "etr":
        lines = ["strategy demo"] + [f"param {k} = {v}" for k, v in params.items()]
        sig = "(" + ", ".join(f"{k} = {v}" for k, v in mparams.items()) + ")" if mparams else ""
        lines += ["plan {", f"  run {run}", "}", f"machine m{sig} {{",
                  f"  initial {states[0][0]}"]
        for name, do, trans in states:
            ons = " ".join(f"on {e} -> {t}" for e, t in trans)
            lines.append(f"  state {name} {{ do {do} {ons} }}")
        lines += ["  final finish", "}"]
        return "\n".join(lines) + "\n"
    lines = ["strategy: demo"]
    if params:
        lines += ["params:"] + [f"  {k}: {q(v)}" for k, v in params.items()]
    lines += ["plan:", f"  - run: {q(run)}", "machines:", "  m:"]
    if mparams:
        lines += ["    params:"] + [f"      {k}: {q(v)}" for k, v in mparams.items()]
    lines += [f"    initial: {states[0][0]}", "    states:"]
    for name, do, trans in states:
        lines += [f"      {name}:", f"        do: {q(do)}", "        transitions:"]
        lines += [f"          - {{when: {q(e)}, goto: {t}}}" for e, t in trans]
    lines.append("      finish: final")
    return "\n".join(lines) + "\n"
