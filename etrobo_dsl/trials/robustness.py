"""Robustness windows: how far each param, numeric literal or robot-profile
assumption may move before the strategy stops clearing its sections.

An *item* is a declared ``param`` (moved with a ``--set`` override, inside its
declared range), a numeric literal of the plan or a machine, in ``.etr`` or YAML
(moved by rewriting its text at its source span in a temporary copy of the file;
every other byte stays the same), or a number the robot profile marks as an
assumption (:mod:`etrobo_dsl.trials.robot_items`). A *probe* runs N randomized
trials at one value and passes when the run completes and every difficult section
clears in at least ``target`` of them (its trials stop once the first ones decide
that: :func:`verdict`). Each edge of the window is found by expanding steps from the
current value (step, 2 step, 4 step, ... up to the search limit) until a probe
fails, then by bisection down to half the knife-edge threshold.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Generator, Iterator, Mapping, Sequence

from etrobo_dsl.errors import UsageError
from etrobo_dsl.ir import Number, RunMachine, Section, Span, Strategy

#: units by dimension; the knife-edge threshold of a dimension is in its first unit
DISTANCE = {"mm": 1.0, "cm": 10.0, "m": 1000.0}
ANGLE = {"deg": 1.0, "rad": 180.0 / math.pi}
#: default knife-edge thresholds: 10 mm, 3 deg, 10 % of the value (times, powers, the rest)
KNIFE_EDGE = {"distance": 10.0, "angle": 3.0, "relative": 0.10}
#: the farthest a search moves an item from its current value, in knife-edge thresholds
#: (steps 1, 2, 4, 8, 16 times the threshold); ``robustness --search-limit`` changes it
SEARCH_LIMIT = 16.0


def moves(limit: float = SEARCH_LIMIT) -> list[float]:
    """The expanding steps of a search, in thresholds: doubling from 1, the last one
    ``limit`` itself (``[1, 2, 4, 8, 10]`` for 10)."""
    out: list[float] = []
    k = 1.0
    while k < limit:
        out.append(k)
        k *= 2
    return [*out, limit]


@dataclass(frozen=True)
class Item:
    """One thing to move: a param (``name``) or a literal (``file:line:col``)."""

    name: str
    kind: str  # "param" or "literal"
    value: float
    unit: str | None
    low: float | None = None  # the declared range (params)
    high: float | None = None
    span: Span | None = None
    index: int = -1  # the literal's position in walk order (rewrites are checked by it)
    range_is_limit: bool = False  # low..high is how far the search goes, not a declared range


@dataclass
class Probe:
    value: float
    passed: bool
    rate: float  # the worst of completion and every difficult section
    reason: str  # why the trials that failed failed (most frequent), "" when all passed
    trials: int = 0  # the trials it was judged on (fewer than -n when they decided early)
    out_of_range: bool = False  # the value is outside what the catalog allows (E305): a range end


@dataclass
class Window:
    item: Item
    low: float | None = None
    high: float | None = None
    low_reason: str = ""
    high_reason: str = ""
    low_bound: bool = False  # the edge is the end of the declared range, not a failure
    high_bound: bool = False
    probes: list[Probe] = field(default_factory=list)
    current: Probe | None = None

    @property
    def margin(self) -> float | None:
        if self.low is None or self.high is None:
            return None
        return min(self.item.value - self.low, self.high - self.item.value)


def dimension(unit: str | None) -> str:
    if unit in DISTANCE:
        return "distance"
    if unit in ANGLE:
        return "angle"
    return "relative"


def threshold(item: Item, knife: Mapping[str, float] = KNIFE_EDGE) -> float:
    """The knife-edge margin of ``item`` in its own unit (never zero)."""
    dim = dimension(item.unit)
    if dim == "distance":
        return knife["distance"] / DISTANCE[item.unit or "mm"]
    if dim == "angle":
        return knife["angle"] / ANGLE[item.unit or "deg"]
    return knife["relative"] * abs(item.value) or knife["relative"]


# --------------------------------------------------------------------------- items


def _numbers(node: Any) -> Iterator[Number]:
    """Every numeric literal under ``node``, in field order; budgets are left out
    (a budget is a checkpoint, not something the robot does)."""
    if isinstance(node, Number):
        yield node
    elif isinstance(node, (tuple, list)):
        for x in node:
            yield from _numbers(x)
    elif dataclasses.is_dataclass(node) and not isinstance(node, type):
        for f in dataclasses.fields(node):
            if f.name in ("span", "initial_span") or (
                    f.name == "budget" and isinstance(node, (Section, RunMachine))):
                continue
            yield from _numbers(getattr(node, f.name))


def literals(strategy: Strategy) -> list[Number]:
    return [n for n in _numbers((strategy.plan, strategy.machines)) if n.span is not None]


def collect_items(strategy: Strategy, path: str) -> list[Item]:
    items: list[Item] = []
    for p in strategy.params:
        if isinstance(p.default, Number):
            low = p.low.value if isinstance(p.low, Number) else None
            high = p.high.value if isinstance(p.high, Number) else None
            items.append(Item(p.name, "param", p.default.value, p.default.unit, low, high, p.span))
    # .etr and YAML alike: a YAML literal's span is its text inside the scalar
    for i, n in enumerate(literals(strategy)):
        assert n.span is not None
        items.append(Item(f"{path}:{n.span.line}:{n.span.column}", "literal", n.value, n.unit,
                          span=n.span, index=i))
    return items


def select(items: Sequence[Item], wanted: Sequence[str]) -> list[Item]:
    """The items named by ``wanted`` (a param name or ``line:col`` / ``file:line:col``)."""
    if not wanted:
        return list(items)
    chosen = []
    for w in wanted:
        hits = [it for it in items if it.name == w or (it.kind == "literal" and it.name.endswith(":" + w))]
        if not hits:
            raise UsageError(f"--items: no param or literal '{w}'",
                             hint="a param name, a literal's LINE:COL or a robot value robot:SECTION.KEY "
                                  "(see the full report)")
        chosen.extend(h for h in hits if h not in chosen)
    return chosen


# --------------------------------------------------------------------------- rewriting


def format_value(value: float, unit: str | None) -> str:
    if abs(value) < 1e-9:  # a step back to zero leaves a rounding error: 6 - 0.6 * 10
        value = 0.0
    text = f"{value:.12g}"
    if "e" in text:
        text = f"{value:.12f}".rstrip("0").rstrip(".")
    return f"{text} {unit}" if unit else text


def rewrite_literal(source: str, span: Span, text: str) -> str:
    """``source`` with the characters of ``span`` replaced by ``text``."""
    lines = source.splitlines(keepends=True)
    if span.line != span.end_line or span.line > len(lines):
        raise UsageError(f"{span}: cannot rewrite a literal spanning lines")
    line = lines[span.line - 1]
    lines[span.line - 1] = line[:span.column - 1] + text + line[span.end_column - 1:]
    return "".join(lines)


def check_rewrite(new_source: str, path: str, item: Item, value: float) -> str | None:
    """None when ``new_source`` parses and the item's literal now reads ``value``;
    else the first problem (a lint or parse message)."""
    from etrobo_dsl.lang import load_text

    loaded = load_text(new_source, path)
    if loaded.strategy is None:
        bad = next(iter(loaded.diagnostics), None)
        return bad.message if bad is not None else "does not parse"
    nums = literals(loaded.strategy)
    if item.index >= len(nums):
        return "the rewritten file has fewer literals"
    got = nums[item.index]
    if not math.isclose(got.value, value, rel_tol=1e-9, abs_tol=1e-9):
        return f"the literal reads {got.value} after the rewrite, not {value}"
    return None


# --------------------------------------------------------------------------- judging


def judge(records: Sequence[Mapping[str, Any]], target: float) -> tuple[bool, float, str]:
    """(passed, worst rate, most frequent failure reason) of one probe's records."""
    from collections import Counter

    from etrobo_dsl.trials.summary import summarize

    s = summarize(records)
    if s["n"] == 0:
        first = next((r.get("error") or {} for r in records), {})
        return False, 0.0, f"every trial raised: {first.get('type', '?')}: {first.get('message', '')}"
    rates = [s["completion"]["rate"], *(sec["rate"] for sec in s["sections"])]
    worst = min(rates)
    reasons = Counter(str(r.get("reason")) for r in records
                      if r.get("status", "ok") == "ok" and r.get("reason_key") not in (None, "ok"))
    for sec in s["section_reasons"]:
        reasons[f"{sec['section']}: {sec['example']['reason']}"] += sec.get("count", 1)
    reason = reasons.most_common(1)[0][0] if reasons else ""
    return worst >= target - 1e-12, worst, reason


def verdict(records: Sequence[Mapping[str, Any]], n: int, target: float) -> bool | None:
    """The probe's verdict when ``records`` are its first trials of ``n``, if they
    already decide it whatever the other trials do: False when a criterion (completion,
    a difficult section) cannot reach ``target`` even if every other trial clears it,
    True when every criterion reaches it even if every other trial fails; else None.
    (With -n 10 and 90 %, two failures decide a failure.)"""
    from etrobo_dsl.trials.summary import summarize

    left = n - len(records)
    if left <= 0:
        return judge(records, target)[0]
    s = summarize(records)
    if s["n"] == 0:
        return None
    counts = [s["completion"]["successes"], *(sec["successes"] for sec in s["sections"])]
    total = s["n"] + left
    if any((c + left) / total < target - 1e-12 for c in counts):
        return False
    if all(c / total >= target - 1e-12 for c in counts):
        return True
    return None


def decisive(records: Sequence[Mapping[str, Any]], n: int, target: float) -> int:
    """How many of the first ``records`` (of ``n``, in trial order) the probe is judged
    on: the fewest that decide its verdict, else all of them. The same for any engine,
    worker count or resumed file, so the report does not depend on which trial came
    back first."""
    for k in range(1, len(records) + 1):
        if verdict(records[:k], n, target) is not None:
            return k
    return len(records)


ProbeFn = Callable[[Item, float], Probe]
#: probes several (item, value) settings at once; the probes in the same order
ProbesFn = Callable[[Sequence[tuple[Item, float]]], Sequence[Probe]]
#: a search: yields the values to probe, is sent each one's probe, returns its answer
EdgeSteps = Generator[float, Probe, tuple[float, str, bool]]


def edge_steps(item: Item, direction: int, step: float, resolution: float,
               bound: float | None, limit: float = SEARCH_LIMIT) -> EdgeSteps:
    """The search of one edge as a generator: it yields each value to probe and is sent
    that value's probe; it returns (the last passing value, the reason beyond it,
    whether it is the range's end). Each value depends only on the probes before it,
    so two edges (or items) searched side by side probe the values they would alone."""
    good = item.value
    bad: float | None = None
    reason = ""
    bad_is_end = False
    for k in moves(limit):
        value = item.value + direction * step * k
        if bound is not None and (value - bound) * direction >= 0:
            value = bound
        p = yield value
        if not p.passed:
            bad, reason, bad_is_end = value, p.reason, p.out_of_range
            break
        good = value
        if bound is not None and value == bound:
            note = f"still clears at {format_value(good, item.unit)} (search limit)"
            return good, note if item.range_is_limit else "", True
    if bad is None:  # never failed within the expansion: the window is at least this wide
        return good, f"still clears at {format_value(good, item.unit)} (search limit)", True
    while abs(bad - good) > resolution:
        mid = (good + bad) / 2
        p = yield mid
        if p.passed:
            good = mid
        else:
            bad, reason, bad_is_end = mid, p.reason, p.out_of_range
    if bad_is_end:  # the argument's allowed range ends between good and bad: not a failure
        return good, "", True
    return good, reason, False


#: a window's search: yields the values to probe together, is sent their probes
WindowSteps = Generator[list[float], list[Probe], Window]


def window_steps(item: Item, knife: Mapping[str, float] = KNIFE_EDGE,
                 limit: float = SEARCH_LIMIT) -> WindowSteps:
    """The search of ``item``'s window as a generator: first its current value, then
    both edges side by side (each round yields the edges' next values and is sent their
    probes); returns the window, its probes listed below-edge first as one at a time."""
    window = Window(item)
    [window.current] = yield [item.value]
    if not window.current.passed:
        return window  # no window: it already fails where it stands
    step = threshold(item, knife)
    searches = {d: edge_steps(item, d, step, step / 2, item.low if d < 0 else item.high, limit)
                for d in (-1, 1)}
    pending = {d: next(s) for d, s in searches.items()}
    probes: dict[int, list[Probe]] = {-1: [], 1: []}
    while pending:
        sides = list(pending)
        got = yield [pending[d] for d in sides]
        for d, p in zip(sides, got):
            probes[d].append(p)
            try:
                pending[d] = searches[d].send(p)
            except StopIteration as stop:
                del pending[d]
                edge, reason, at_bound = stop.value
                if d < 0:
                    window.low, window.low_reason, window.low_bound = edge, reason, at_bound
                else:
                    window.high, window.high_reason, window.high_bound = edge, reason, at_bound
    window.probes = probes[-1] + probes[1]
    return window


def find_window(item: Item, probe: ProbeFn, knife: Mapping[str, float] = KNIFE_EDGE,
                limit: float = SEARCH_LIMIT) -> Window:
    """``item``'s window, probing one value at a time."""
    return find_windows([item], lambda asks: [probe(it, v) for it, v in asks], knife, limit, 1)[0]


def find_windows(items: Sequence[Item], probes: ProbesFn, knife: Mapping[str, float] = KNIFE_EDGE,
                 limit: float = SEARCH_LIMIT, width: int = 1) -> list[Window]:
    """The windows of ``items`` (in their order), ``width`` items searched side by side:
    each round asks ``probes`` for the next value of every edge under way, so an engine
    can keep all its workers busy; a finished item's place goes to the next item. The
    windows are those :func:`find_window` finds one value at a time."""
    windows: list[Window | None] = [None] * len(items)
    todo = iter(enumerate(items))
    active: dict[int, tuple[WindowSteps, list[float]]] = {}

    def start() -> None:
        while len(active) < max(1, width):
            nxt = next(todo, None)
            if nxt is None:
                return
            steps = window_steps(nxt[1], knife, limit)
            active[nxt[0]] = (steps, next(steps))

    start()
    while active:
        order = list(active)
        asks = [(items[i], v) for i in order for v in active[i][1]]
        got = iter(probes(asks))
        for i in order:
            steps, values = active[i]
            try:
                active[i] = (steps, steps.send([next(got) for _ in values]))
            except StopIteration as stop:
                windows[i] = stop.value
                del active[i]
        start()
    return [w for w in windows if w is not None]


def knife_edge(window: Window, knife: Mapping[str, float] = KNIFE_EDGE) -> bool:
    """Below the threshold on a side that fails (a range end is not a failure)."""
    t = threshold(window.item, knife)
    if window.current is None or not window.current.passed:
        return True
    v = window.item.value
    low_tight = not window.low_bound and window.low is not None and v - window.low < t
    high_tight = not window.high_bound and window.high is not None and window.high - v < t
    return low_tight or high_tight


def window_json(window: Window, knife: Mapping[str, float] = KNIFE_EDGE,
                explained: str | None = None) -> dict[str, Any]:
    """The report's row of ``window``. ``explained`` is the reason of the literal's
    ``# etrobo: narrow[...]`` comment (:mod:`etrobo_dsl.lang.narrow`): a narrow window
    it explains is not knife-edge (unless the item fails where it stands), and an
    explanation of a window that is not narrow is stale."""
    it = window.item
    narrow = knife_edge(window, knife)
    passes = bool(window.current and window.current.passed)
    return {
        "item": it.name, "kind": it.kind, "value": it.value, "unit": it.unit,
        "passes_now": passes,
        "rate_now": window.current.rate if window.current else None,
        "trials_now": window.current.trials if window.current else 0,
        "reason_now": window.current.reason if window.current else "",
        "low": window.low, "high": window.high, "margin": window.margin,
        "low_is_range_end": window.low_bound, "high_is_range_end": window.high_bound,
        "beyond_low": window.low_reason, "beyond_high": window.high_reason,
        "threshold": threshold(it, knife),
        "knife_edge": narrow and (explained is None or not passes),
        "narrow": narrow, "explained": explained,
        "stale_explanation": explained is not None and not narrow,
        "probes": [{"value": p.value, "passed": p.passed, "rate": p.rate, "trials": p.trials}
                   for p in window.probes],
    }


def _end(at_end: bool, reason: str) -> str:
    if not at_end:
        return ""
    return " (search limit)" if reason else " (range end)"


def format_report(rows: Sequence[Mapping[str, Any]], title: str, warnings: Sequence[str] = ()) -> str:
    from etrobo_dsl.textsafe import escape_controls

    out = [escape_controls(title)]
    for r in rows:
        name = escape_controls(str(r["item"]))
        unit = r["unit"]
        now = format_value(r["value"], unit)
        if not r["passes_now"]:
            out.append(f"  KNIFE-EDGE {name} = {now}: fails at its current value "
                       f"({r['rate_now']:.0%}): {escape_controls(r['reason_now'])}")
            continue
        lo = format_value(r["low"], unit) + _end(r["low_is_range_end"], r["beyond_low"])
        hi = format_value(r["high"], unit) + _end(r["high_is_range_end"], r["beyond_high"])
        why = r.get("explained")
        flag = "KNIFE-EDGE " if r["knife_edge"] else (
            f"narrow (explained: {escape_controls(why)}) " if r.get("narrow") else "")
        out.append(f"  {flag}{name} = {now}: window {lo} .. {hi}, margin "
                   f"{format_value(r['margin'], unit)} ({len(r['probes']) + 1} probes)")
        if r.get("stale_explanation"):
            out.append(f"      warning: stale explanation: the margin reaches the threshold "
                       f"{format_value(r['threshold'], unit)}; drop its '# etrobo: narrow' comment")
        for side, key in (("below", "beyond_low"), ("above", "beyond_high")):
            if r[key]:
                out.append(f"      {side}: {escape_controls(r[key])}")
    out.extend(f"  warning: {escape_controls(w)}" for w in warnings)
    flagged = sum(1 for r in rows if r["knife_edge"])
    explained = sum(1 for r in rows if r.get("narrow") and not r["knife_edge"])
    stale = sum(1 for r in rows if r.get("stale_explanation"))
    tail = f", {explained} narrow (explained)" if explained else ""
    tail += f", {stale} stale explanation{'s' if stale != 1 else ''}" if stale else ""
    out.append(f"{len(rows)} items, {flagged} knife-edge{tail}")
    return "\n".join(out)
