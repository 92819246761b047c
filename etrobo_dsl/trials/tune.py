"""Tuning declared params with Optuna: the search space, the objective and the rewrite.

Each Optuna trial runs the same ``n`` randomized simulations (trial indices ``0..n-1``
of ``--seed``: common random numbers, so the points are compared on the same
disturbances) and scores the point by the median result time, subject to the
completion rate's lower Wilson bound reaching the target rate. The best point is
then re-checked on trials whose indices start at :data:`HOLDOUT_FIRST`, seeds the
search never used; only that figure is the result.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

from etrobo_dsl.errors import UsageError
from etrobo_dsl.units import dimension_of, from_canonical, to_canonical

#: the first trial index of the held-out re-check (the search uses 0..n-1)
HOLDOUT_FIRST = 1_000_000
#: the score of a point at which no run gave a result time (worse than any real one)
NO_RESULT_S = 1e6


@dataclass(frozen=True)
class Space:
    """One tuned param: its declared range in the unit of its default."""

    name: str
    low: float
    high: float
    unit: str | None
    default: float


def _number(expr: Any) -> tuple[float, str | None] | None:
    value = getattr(expr, "value", None)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value), getattr(expr, "unit", None)
    return None


def search_space(strategy: Any, names: Sequence[str], where: str) -> list[Space]:
    """The tuned params' ranges; a usage error for an unknown param, one without a
    range or one whose default or range is not a plain number."""
    params = {p.name: p for p in strategy.params}
    spaces = []
    for name in names:
        param = params.get(name)
        if param is None:
            known = ", ".join(sorted(params)) or "none"
            raise UsageError(f"{where}: --param '{name}': no such param", hint=f"params: {known}")
        loc = f"{param.span}" if param.span is not None else where
        if param.low is None or param.high is None:
            raise UsageError(f"{loc}: param '{name}' has no range; tune searches a declared range",
                             hint=f"declare one: param {name} = ... range LOW .. HIGH")
        default, low, high = _number(param.default), _number(param.low), _number(param.high)
        if default is None or low is None or high is None:
            raise UsageError(f"{loc}: param '{name}': its default and range must be numbers to tune it")
        unit = default[1]
        lo, hi = (from_canonical(to_canonical(v, u), unit) for v, u in (low, high))
        if dimension_of(low[1]) is not dimension_of(unit) or not lo < hi:
            raise UsageError(f"{loc}: param '{name}': range {lo:g} .. {hi:g} cannot be searched")
        spaces.append(Space(name, lo, hi, unit, default[0]))
    return spaces


def value_text(value: float, unit: str | None, sep: str = "") -> str:
    """``17.5mm`` (a ``--set`` value; ``sep=" "`` gives the source form ``17.5 mm``)."""
    text = f"{value:.2f}".rstrip("0").rstrip(".")
    text = "0" if text in ("", "-0") else text
    return text if unit is None else f"{text}{sep}{unit}"


def score(summary: Mapping[str, Any]) -> tuple[float, float]:
    """(median result time, completion lower bound) of a trials summary."""
    median = summary["result_time_s"]["median"]
    return (NO_RESULT_S if median is None else float(median)), float(summary["completion"]["ci_low"])


def rewrite_defaults(path: Path, strategy: Any, values: Mapping[str, str]) -> str:
    """The strategy text with each param's default replaced by ``values[name]`` (source
    form, ``17.5 mm``): span edits, so everything else, comments too, is kept."""
    text = path.read_text(encoding="utf-8")
    lines = text.splitlines(keepends=True)
    starts = [0]
    for line in lines:
        starts.append(starts[-1] + len(line))
    edits = []
    for param in strategy.params:
        if param.name not in values:
            continue
        span = getattr(param.default, "span", None)
        if span is None:
            raise UsageError(f"{path}: param '{param.name}': no source position to rewrite")
        begin = starts[span.line - 1] + span.column - 1
        end = starts[span.end_line - 1] + span.end_column - 1
        edits.append((begin, end, values[param.name]))
    for begin, end, new in sorted(edits, reverse=True):
        text = text[:begin] + new + text[end:]
    return text
