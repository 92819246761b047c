"""Summaries of many trials: success rates with intervals, result times, failure causes.

The seed judged its settings by successes out of 30 runs (docs/facts.md); with 30 runs a
rate of 24/30 is only known to about ±15 %, so every rate here carries its 95 % Wilson
score interval, which stays inside 0..1 and behaves at 0/n and n/n.
"""

from __future__ import annotations

import math
from collections import Counter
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


def _sections_in_order(records: Sequence[Mapping[str, Any]], kind: str) -> list[str]:
    names: list[str] = []
    for record in records:
        for sec in record.get("sections") or ():
            if sec.get("kind", "difficult") == kind and sec.get("name") not in names:
                names.append(sec["name"])
    return names


def _section(record: Mapping[str, Any], name: str, kind: str) -> Mapping[str, Any] | None:
    # a plan item and a difficult section often share a name (`run figure_l as figure_l`)
    for sec in record.get("sections") or ():
        if sec.get("name") == name and sec.get("kind", "difficult") == kind:
            return sec
    return None


def _budget_met(section: Mapping[str, Any], budget: float | None) -> bool:
    """The simulator's verdict (``budget_met``); else the checkpoint time (REQ02: time
    since the previous budgeted item) or the item's own time against the budget."""
    if budget is None:
        return False
    if section.get("budget_met") is not None:
        return bool(section["budget_met"])
    t = section.get("checkpoint_s", section.get("time_s"))
    return t is not None and float(t) <= float(budget)


def summarize(records: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """The summary object of ``trials --json``.

    ``n`` counts the trials that ran; error records are counted apart (``errors``) and
    left out of the rates. A section a run never reached counts as not cleared.
    """
    all_records = list(records)
    ok = [r for r in all_records if r.get("status", "ok") == "ok"]
    errors = [r for r in all_records if r.get("status") == "error"]
    n = len(ok)
    completed = sum(1 for r in ok if r.get("completed"))
    sections = []
    for name in _sections_in_order(ok, "difficult"):
        found = [_section(r, name, "difficult") for r in ok]
        wins = sum(1 for s in found if s is not None and s.get("cleared"))
        entry = {"name": name, **rate(wins, n)}
        entry["time_s"] = distribution(s.get("time_s") for s in found if s and s.get("cleared"))
        sections.append(entry)
    plan = []
    for name in _sections_in_order(ok, "plan"):
        found = [s for s in (_section(r, name, "plan") for r in ok) if s is not None]
        budget = next((s.get("budget_s") for s in found if s.get("budget_s") is not None), None)
        within = sum(1 for s in found if _budget_met(s, budget))
        plan.append({"name": name, "reached": sum(1 for s in found if s.get("cleared")),
                     "n": n, "budget_s": budget,
                     "within_budget": within if budget is not None else None,
                     "time_s": distribution(s.get("time_s") for s in found),
                     "checkpoint_s": distribution(s.get("checkpoint_s") for s in found)})
    failures: dict[tuple[str, str], list[int]] = {}
    for r in ok:
        f = r.get("failure")
        if f:
            failures.setdefault((str(f.get("kind", "?")), failure_place(f)), []).append(r["trial"])
    reasons = _grouped((r.get("reason_key"), r.get("reason"), r["trial"]) for r in ok
                       if r.get("reason_key") not in (None, "ok"))
    section_reasons = [
        {"section": name, **g} for name in _sections_in_order(ok, "difficult")
        for g in _grouped((s.get("why"), s.get("reason") or s.get("why"), r["trial"]) for r in ok
                          for s in [_section(r, name, "difficult")]
                          if s is not None and not s.get("cleared"))]
    causes = Counter((e["error"]["type"], e["error"]["message"]) for e in errors)
    return {
        "n": n,
        "completed": completed,
        "completion": rate(completed, n),
        "errors": len(errors),
        "sections": sections,
        "plan_sections": plan,
        "result_time_s": distribution(r.get("result_time_s") for r in ok),
        "run_time_s": distribution(r.get("run_time_s") for r in ok),
        "failures": [{"kind": k, "where": w, "count": len(t), "trials": sorted(t)}
                     for (k, w), t in sorted(failures.items(), key=lambda i: -len(i[1]))],
        "reasons": reasons,
        "section_reasons": section_reasons,
        "error_causes": [
            {"type": t, "message": m, "count": c,
             "trials": sorted(e["trial"] for e in errors
                              if (e["error"]["type"], e["error"]["message"]) == (t, m))}
            for (t, m), c in causes.most_common()
        ],
    }


def _grouped(items: Iterable[tuple[Any, Any, int]]) -> list[dict[str, Any]]:
    """``(key, reason, trial)`` grouped by key, most frequent first; each group keeps
    the reason of its first trial as an example."""
    groups: dict[str, list[tuple[int, str]]] = {}
    for key, reason, trial in items:
        groups.setdefault(str(key), []).append((int(trial), str(reason)))
    out = []
    for key, members in sorted(groups.items(), key=lambda g: (-len(g[1]), min(g[1])[0])):
        members.sort()
        out.append({"key": key, "count": len(members), "trials": [t for t, _ in members],
                    "example": {"trial": members[0][0], "reason": members[0][1]}})
    return out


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
