"""Summaries of many trials: success rates with intervals, result times, failure causes.

The seed judged its settings by successes out of 30 runs (docs/facts.md); with 30 runs a
rate of 24/30 is only known to about ±15 %, so every rate here carries its 95 % Wilson
score interval, which stays inside 0..1 and behaves at 0/n and n/n.
"""

from __future__ import annotations

import math
from typing import Any, Iterable, Mapping, Sequence

#: two-sided 95 % normal quantile
Z95 = 1.959963984540054


def wilson_interval(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate; ``(0, 1)`` when ``n == 0``."""
    if n <= 0:
        return (0.0, 1.0)
    if not 0 <= successes <= n:
        raise ValueError(f"successes must be in 0..{n}, got {successes}")
    p = successes / n
    z2 = z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    # exact bounds at the edges (rounding would otherwise give 1e-17 instead of 0)
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return (low, high)


def rate(successes: int, n: int) -> dict[str, Any]:
    """A success count as the summary reports it."""
    low, high = wilson_interval(successes, n)
    return {"successes": successes, "n": n, "rate": (successes / n) if n else None,
            "ci_low": low, "ci_high": high}


def quantile(sorted_values: Sequence[float], q: float) -> float:
    """Linear-interpolation quantile of already sorted values (numpy's default)."""
    if not sorted_values:
        raise ValueError("quantile of no values")
    pos = (len(sorted_values) - 1) * q
    lo = math.floor(pos)
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (sorted_values[hi] - sorted_values[lo]) * (pos - lo)


def distribution(values: Iterable[float]) -> dict[str, float | None]:
    """median, quartiles, best and worst of some times."""
    vals = sorted(float(v) for v in values if v is not None)
    if not vals:
        return {"median": None, "p25": None, "p75": None, "min": None, "max": None}
    return {"median": quantile(vals, 0.5), "p25": quantile(vals, 0.25),
            "p75": quantile(vals, 0.75), "min": vals[0], "max": vals[-1]}


def failure_place(failure: Mapping[str, Any]) -> str:
    """Where a run failed, as one short string: the state (or section) it was in, then
    the simulator's description of the spot, e.g.
    ``figure_l/find_t: front wheel fell off figure_l (edge 5)``."""
    where = failure.get("where")
    place = ""
    for key in ("state", "section"):
        if failure.get(key):
            place = str(failure[key])
            break
    if isinstance(where, Mapping):  # {section, machine, state}
        place = place or "/".join(str(where[k]) for k in ("section", "machine", "state") if where.get(k))
        where = None
    detail = str(where) if where else ""
    if place and detail:
        return f"{place}: {detail}"
    return place or detail or "?"


def summarize(records: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """The summary object of ``trials --json``, of ``records`` in trial order.

    ``n`` counts the trials that ran; error records are counted apart (``errors``) and
    left out of the rates. A section a run never reached counts as not cleared.
    (``run_trials`` builds the same object as the records arrive:
    :class:`etrobo_dsl.trials.tally.Tally`.)
    """
    from etrobo_dsl.trials.tally import Tally

    tally = Tally()
    for position, record in enumerate(records):
        tally.add(record, position)
    return tally.summary()


def _pct(x: float | None) -> str:
    return "  -  " if x is None else f"{100 * x:5.1f}"


def _secs(x: float | None) -> str:
    return "-" if x is None else f"{x:.2f}"


def format_rate(r: Mapping[str, Any]) -> str:
    """``24/30  80.0 % [62.7, 90.5]``"""
    return (f"{r['successes']:>3}/{r['n']:<3} {_pct(r['rate'])} % "
            f"[{_pct(r['ci_low']).strip()}, {_pct(r['ci_high']).strip()}]")


def _trial_list(trials: Sequence[int], limit: int = 8) -> str:
    shown = ", ".join(str(t) for t in trials[:limit])
    return shown + (", …" if len(trials) > limit else "")


def format_summary(summary: Mapping[str, Any], title: str = "") -> str:
    """The human summary of ``etrobo-dsl trials``."""
    lines = [title] if title else []
    errored = summary["errors"]
    lines.append(f"trials: {summary['n'] + errored}"
                 + (f"  ({errored} errored, left out of the rates below)" if errored else ""))
    lines.append(f"  {'completed':<22} {format_rate(summary['completion'])}")
    if summary["sections"]:
        lines.append("difficult sections (cleared / n, 95 % Wilson interval):")
        width = max(22, *(len(s["name"]) for s in summary["sections"]))
        for s in summary["sections"]:
            lines.append(f"  {s['name']:<{width}} {format_rate(s)}")
    budgeted = [p for p in summary.get("plan_sections", ()) if p["budget_s"] is not None]
    if budgeted:
        lines.append("budgeted plan items (REQ02): reached, median checkpoint time, within budget:")
        width = max(22, *(len(p["name"]) for p in budgeted))
        for p in budgeted:
            times = p["checkpoint_s"] if p["checkpoint_s"]["median"] is not None else p["time_s"]
            lines.append(f"  {p['name']:<{width}} {p['reached']:>3}/{p['n']:<3} "
                         f"median {_secs(times['median'])} s  "
                         f"within {p['budget_s']:g} s: {p['within_budget']}/{p['n']}")
    for label, key in (("result time", "result_time_s"), ("run time", "run_time_s")):
        d = summary[key]
        lines.append(f"{label} s: median {_secs(d['median'])}  quartiles {_secs(d['p25'])}"
                     f"..{_secs(d['p75'])}  best {_secs(d['min'])}  worst {_secs(d['max'])}")
    if summary.get("reasons"):
        lines.append("runs that failed, by reason (count, trials; the first as an example):")
        for g in summary["reasons"]:
            lines += _group_lines(g)
    elif summary["failures"]:  # records written before runs had a reason
        lines.append("failures (cause at place: count, trials):")
        for f in summary["failures"]:
            lines.append(f"  {f['kind']} at {f['where']}: {f['count']}  (trials {_trial_list(f['trials'])})")
    if summary.get("section_reasons"):
        lines.append("difficult sections not cleared, by reason:")
        for g in summary["section_reasons"]:
            lines += _group_lines(g, f"{g['section']}: ")
    for e in summary["error_causes"]:
        lines.append(f"error {e['type']}: {e['message']}: {e['count']}  (trials {_trial_list(e['trials'])})")
    return "\n".join(lines)


def _group_lines(g: Mapping[str, Any], prefix: str = "") -> list[str]:
    ex = g["example"]
    return [f"  {prefix}{g['key']}: {g['count']}  (trials {_trial_list(g['trials'])})",
            f"    trial {ex['trial']}: {ex['reason']}"]
