"""Parameter sweeps: grids of settings, a table of success rates, and a plot.

``--grid back_up=0mm..40mm:5mm`` is a range (START..STOP:STEP, STOP included, units
on every part), ``--grid wait=0s,0.5s,1s`` a list; several grids give their cartesian
product.  The values are passed to the linter as ``--set`` values, so a wrong unit or
an unknown parameter is reported the same way.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

from etrobo_dsl.errors import UsageError
from etrobo_dsl.trials.summary import format_rate, summarize
from etrobo_dsl.trials.tally import Tally
from etrobo_dsl.units import (UNITS, dimension_of, format_quantity, from_canonical, number_message,
                              number_problem, to_canonical)

_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?)\s*([^\s\d.][^\s]*)?\s*$")
#: a range longer than this is almost certainly a typo in STEP
MAX_GRID_VALUES = 1000

GRID_HINT = "write NAME=START..STOP:STEP (e.g. back_up=0mm..40mm:5mm) or NAME=V1,V2,… (e.g. wait=0s,0.5s,1s)"


@dataclass(frozen=True)
class Grid:
    """One swept parameter and its values (as ``--set`` value text)."""

    name: str
    values: tuple[str, ...]
    #: numeric values in the unit of the first value, for plotting (None: not numbers)
    numbers: tuple[float, ...] | None = None
    unit: str | None = None


def _quantity(text: str, spec: str) -> tuple[float, str | None]:
    m = _QUANTITY.match(text)
    if not m:
        raise UsageError(f"--grid {spec}: '{text.strip()}' is not a number with a unit", hint=GRID_HINT)
    value, unit = float(m.group(1)), m.group(2)
    if unit is not None and unit not in UNITS:
        raise UsageError(f"--grid {spec}: unknown unit '{unit}'",
                         hint="known units: " + ", ".join(UNITS))
    problem = number_problem(m.group(1), value, unit)
    if problem is not None:
        raise UsageError(f"--grid {spec}: {number_message(m.group(1), unit, problem)}",
                         hint="write it with another unit or a value nearer 1")
    return value, unit


def parse_grid(spec: str) -> Grid:
    """Parse one ``--grid`` argument; a bad one raises :class:`UsageError` saying why."""
    name, sep, body = spec.partition("=")
    name = name.strip()
    if not sep or not _NAME.match(name) or not body.strip():
        raise UsageError(f"--grid '{spec}': expected NAME=VALUES", hint=GRID_HINT)
    if ".." in body:
        start_text, _, rest = body.partition("..")
        stop_text, colon, step_text = rest.partition(":")
        if not colon:
            raise UsageError(f"--grid {spec}: a range needs a step (START..STOP:STEP)", hint=GRID_HINT)
        (start, su), (stop, tu), (step, pu) = (_quantity(t, spec) for t in (start_text, stop_text, step_text))
        dims = {dimension_of(u) for u in (su, tu, pu)}
        if len(dims) != 1:
            raise UsageError(f"--grid {spec}: START, STOP and STEP must have units of one kind "
                             f"(got {su or 'none'}, {tu or 'none'}, {pu or 'none'})", hint=GRID_HINT)
        unit = su
        start_c, stop_c, step_c = (to_canonical(v, u) for v, u in ((start, su), (stop, tu), (step, pu)))
        if step_c <= 0:
            raise UsageError(f"--grid {spec}: STEP must be positive", hint=GRID_HINT)
        if stop_c < start_c:
            raise UsageError(f"--grid {spec}: STOP is below START", hint=GRID_HINT)
        steps = (stop_c - start_c) / step_c
        if not steps < MAX_GRID_VALUES:  # an infinite ratio too (1e300 mm .. by 1e-300 mm)
            many = f"{math.floor(steps + 1e-9) + 1:,}" if math.isfinite(steps) else "endlessly many"
            raise UsageError(f"--grid {spec}: {many} values is too many (limit {MAX_GRID_VALUES})",
                             hint="use a larger STEP")
        count = math.floor(steps + 1e-9) + 1
        numbers = tuple(round(from_canonical(start_c + k * step_c, unit), 9) for k in range(count))
        values = tuple(format_quantity(v, unit) for v in numbers)
        return Grid(name, values, numbers, unit)
    values = tuple(v.strip() for v in body.split(","))
    if any(not v for v in values):
        raise UsageError(f"--grid {spec}: empty value in the list", hint=GRID_HINT)
    return Grid(name, values, *_list_numbers(values))


def _list_numbers(values: Sequence[str]) -> tuple[tuple[float, ...] | None, str | None]:
    """Plot positions of a list of values: numbers in the first value's unit, if all
    values are quantities of one dimension; otherwise None (categorical axis)."""
    parsed = []
    for v in values:
        m = _QUANTITY.match(v)
        if not m or (m.group(2) is not None and m.group(2) not in UNITS):
            return None, None
        parsed.append((float(m.group(1)), m.group(2)))
    unit = parsed[0][1]
    if len({dimension_of(u) for _, u in parsed}) != 1:
        return None, None
    return tuple(from_canonical(to_canonical(v, u), unit) for v, u in parsed), unit


def grid_points(grids: Sequence[Grid]) -> list[tuple[tuple[str, str], ...]]:
    """The cartesian product of the grids: each point is ((name, value), …)."""
    names = [g.name for g in grids]
    if len(set(names)) != len(names):
        raise UsageError("--grid: a parameter is swept twice", hint="give each parameter one --grid")
    return [tuple(zip(names, combo)) for combo in itertools.product(*(g.values for g in grids))]


def point_label(point: Sequence[tuple[str, str]]) -> str:
    return " ".join(f"{k}={v}" for k, v in point)


def sweep_rows(points: Sequence[Sequence[tuple[str, str]]],
               records: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """One summary per grid point, from records whose overrides include the point."""
    rows = []
    for point in points:
        want = dict(point)
        mine = [r for r in records if all((r.get("overrides") or {}).get(k) == v for k, v in want.items())]
        rows.append({"setting": dict(point), "summary": summarize(mine)})
    return rows


class PointTallies(Tally):
    """The summary of every record (a :class:`Tally`) and one per grid point, filled
    as the records arrive: a record counts for each point its overrides include (the
    rule of :func:`sweep_rows`), so a sweep keeps no record per trial."""

    def __init__(self, points: Sequence[Sequence[tuple[str, str]]]) -> None:
        super().__init__()
        self.points = [tuple(p) for p in points]
        self.per_point = [Tally() for _ in self.points]

    def add(self, record: Mapping[str, Any], position: int) -> None:
        super().add(record, position)
        overrides = record.get("overrides") or {}
        for point, tally in zip(self.points, self.per_point):
            if all(overrides.get(k) == v for k, v in point):
                tally.add(record, position)

    def rows(self) -> list[dict[str, Any]]:
        """:func:`sweep_rows` of the records added, in trial order."""
        return [{"setting": dict(p), "summary": t.summary()} for p, t in zip(self.points, self.per_point)]


def shown_sections(rows: Sequence[Mapping[str, Any]], section: str | None) -> list[str]:
    """Which success rates the table shows: one section, or every difficult section
    and completion. An unknown ``--section`` names the ones there are."""
    names: list[str] = []
    for row in rows:
        for s in row["summary"]["sections"]:
            if s["name"] not in names:
                names.append(s["name"])
    if section is None:
        return names + ["completed"]
    if section not in names and section != "completed":
        import difflib

        close = difflib.get_close_matches(section, names + ["completed"], n=1)
        raise UsageError(f"--section: no difficult section '{section}' in the results"
                         + (f" (did you mean '{close[0]}'?)" if close else ""),
                         hint="sections: " + ", ".join(names + ["completed"]))
    return [section]


def row_rate(row: Mapping[str, Any], name: str) -> dict[str, Any]:
    summary = row["summary"]
    if name == "completed":
        return dict(summary["completion"])
    for s in summary["sections"]:
        if s["name"] == name:
            return dict(s)
    from etrobo_dsl.trials.summary import rate

    return rate(0, summary["n"])


def format_sweep(rows: Sequence[Mapping[str, Any]], names: Sequence[str]) -> str:
    """The sweep table: setting → success rate [95 % interval] per section, median time."""
    labels = [point_label(tuple(r["setting"].items())) for r in rows]
    width = max([len("setting"), *(len(label) for label in labels)])
    lines = []
    for name in names:
        lines.append(f"{name}: cleared / n, 95 % Wilson interval, median result time")
        lines.append(f"  {'setting':<{width}}  {'success':<26}  median s")
        for label, row in zip(labels, rows):
            med = row["summary"]["result_time_s"]["median"]
            lines.append(f"  {label:<{width}}  {format_rate(row_rate(row, name)):<26}  "
                         + ("-" if med is None else f"{med:.2f}"))
    return "\n".join(lines)


def sweep_json(rows: Sequence[Mapping[str, Any]], names: Sequence[str]) -> dict[str, Any]:
    """``sweep --json``: every grid point with its rates and its full summary."""
    return {"sections": list(names), "points": [
        {"setting": r["setting"], "rates": {n: row_rate(r, n) for n in names},
         "result_time_s": r["summary"]["result_time_s"], "summary": r["summary"]}
        for r in rows]}
