"""Where two runs part: ``etrobo-dsl diff A B``.

Two traces (or two strategies run with the same seed) are compared three ways:

* **in time**: the first moment the two robots stand more than ``threshold_mm``
  apart (B's pose interpolated at A's tick times);
* **in space**: the first point of A's path farther than ``threshold_mm`` from
  anywhere on B's path (a slower run on the same path does not part here);
* **by events**: the first event whose kind or text differs, in order (numbers in the
  text aside: a calibration reading 590 instead of 592 is the same event), and the first
  matching event that happens at another time.

Each point names the time, the course distance (nearest point of the course line) and
the plan item and state each run was in; plan items and states are listed with their
durations side by side.
"""

from __future__ import annotations

import bisect
import re
from typing import Any

import numpy as np

from etrobo_dsl.replay.runs import status, timelines
from etrobo_dsl.tracefile import Trace

#: resample paths every this many mm to compare them in space
PATH_STEP_MM = 10.0


class _Run:
    """What the comparison needs of one trace: pose, label at a time, course distance."""

    def __init__(self, name: str, trace: Trace, line: tuple[np.ndarray, np.ndarray] | None) -> None:
        self.name, self.trace, self.line = name, trace, line
        self.t = np.asarray(trace["t_s"], dtype=float)
        self.x = np.asarray(trace["x_mm"], dtype=float)
        self.y = np.asarray(trace["y_mm"], dtype=float)
        lab = np.asarray(trace["label"]).astype(int)
        starts = np.concatenate(([0], np.nonzero(np.diff(lab))[0] + 1)) if len(lab) else np.zeros(0, int)
        self._starts_t = [float(self.t[i]) for i in starts]
        self._labels = [trace.labels[lab[i]] if 0 <= lab[i] < len(trace.labels) else "" for i in starts]
        self.timelines = timelines(trace)

    def label_at(self, t: float) -> str:
        i = bisect.bisect_right(self._starts_t, t) - 1
        return self._labels[i] if i >= 0 else ""

    def item_at(self, t: float) -> str:
        for t0, t1, name, _src in self.timelines["plan"]:
            if t0 <= t < t1 or (t0 == t1 == t):
                return str(name)
        return ""

    def s_at(self, x: float, y: float) -> float | None:
        if self.line is None or not len(self.line[1]):
            return None
        pts, ss = self.line
        return float(ss[int(((pts[:, 0] - x) ** 2 + (pts[:, 1] - y) ** 2).argmin())])

    def point(self, i: int) -> dict[str, Any]:
        t = float(self.t[i])
        s = self.s_at(self.x[i], self.y[i])
        return {"t_s": round(t, 4), "x_mm": round(float(self.x[i]), 1), "y_mm": round(float(self.y[i]), 1),
                "s_mm": None if s is None else round(s, 0), "item": self.item_at(t), "state": self.label_at(t)}


def _resample(run: _Run) -> tuple[np.ndarray, np.ndarray]:
    """Row indices of ``run`` about every PATH_STEP_MM of path, and their points."""
    if not len(run.x):
        return np.zeros(0, int), np.zeros((0, 2))
    d = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(run.x), np.diff(run.y)))))
    marks = np.arange(0.0, d[-1] + PATH_STEP_MM, PATH_STEP_MM)
    idx = np.unique(np.minimum(np.searchsorted(d, marks), len(d) - 1))
    return idx, np.column_stack((run.x[idx], run.y[idx]))


def _first_apart_in_time(a: _Run, b: _Run, threshold: float) -> dict[str, Any] | None:
    if not len(a.t) or not len(b.t):
        return None
    live = a.t <= b.t[-1]
    bx, by = np.interp(a.t, b.t, b.x), np.interp(a.t, b.t, b.y)
    far = np.nonzero((np.hypot(a.x - bx, a.y - by) > threshold) & live)[0]
    if not len(far):
        return None
    i = int(far[0])
    j = min(int(np.searchsorted(b.t, a.t[i])), len(b.t) - 1)
    return {"distance_mm": round(float(np.hypot(a.x[i] - bx[i], a.y[i] - by[i])), 1),
            "a": a.point(i), "b": b.point(j)}


def _first_apart_in_space(a: _Run, b: _Run, threshold: float) -> dict[str, Any] | None:
    ia, pa = _resample(a)
    ib, pb = _resample(b)
    if not len(pa) or not len(pb):
        return None
    for lo in range(0, len(pa), 512):  # bounded memory: 512 x len(B) distances at a time
        chunk = pa[lo:lo + 512]
        d2 = ((chunk[:, None, :] - pb[None, :, :]) ** 2).sum(axis=2)
        nearest = d2.argmin(axis=1)
        dist = np.sqrt(d2[np.arange(len(chunk)), nearest])
        far = np.nonzero(dist > threshold)[0]
        if len(far):
            k = int(far[0])
            return {"distance_mm": round(float(dist[k]), 1), "a": a.point(int(ia[lo + k])),
                    "b": b.point(int(ib[nearest[k]]))}
    return None


def _event(e: Any) -> dict[str, Any]:
    return {"t_s": round(e.t_s, 4), "kind": e.kind, "text": e.text, "source": e.source}


_NUMBER = re.compile(r"[-+]?\d+(\.\d+)?")


def _shape(e: Any) -> tuple[str, str]:
    """An event without its numbers: a calibration that read 590 instead of 592, or a
    budget met in 9.9 s instead of 9.8 s, is the same event at another value."""
    return e.kind, _NUMBER.sub("#", e.text)


def _events(a: Trace, b: Trace, tick_s: float) -> dict[str, Any]:
    ea, eb = a.events, b.events
    first = None
    shifted = None
    for i in range(max(len(ea), len(eb))):
        x = ea[i] if i < len(ea) else None
        y = eb[i] if i < len(eb) else None
        if x is None or y is None or _shape(x) != _shape(y):
            first = {"index": i, "a": _event(x) if x else None, "b": _event(y) if y else None}
            break
        if shifted is None and abs(x.t_s - y.t_s) > tick_s / 2:
            shifted = {"index": i, "a": _event(x), "b": _event(y), "shift_s": round(y.t_s - x.t_s, 4)}
    return {"first_different": first, "first_shifted": shifted, "a_count": len(ea), "b_count": len(eb)}


def _durations(a: _Run, b: _Run) -> dict[str, list[dict[str, Any]]]:
    def sums(run: _Run) -> tuple[dict[str, float], dict[str, float]]:
        items: dict[str, float] = {}
        states: dict[str, float] = {}
        for t0, t1, name, _s in run.timelines["plan"]:
            items[name] = items.get(name, 0.0) + (t1 - t0)
        for machine, ivs in run.timelines["machines"]:
            for t0, t1, name, _s in ivs:
                key = f"{machine}/{name}"
                states[key] = states.get(key, 0.0) + (t1 - t0)
        return items, states

    (ia, sa), (ib, sb) = sums(a), sums(b)

    def side(x: dict[str, float], y: dict[str, float]) -> list[dict[str, Any]]:
        names = list(x) + [n for n in y if n not in x]
        return [{"name": n, "a_s": None if n not in x else round(x[n], 3),
                 "b_s": None if n not in y else round(y[n], 3),
                 "delta_s": round(y[n] - x[n], 3) if n in x and n in y else None} for n in names]

    return {"items": side(ia, ib), "states": side(sa, sb)}


def diff_traces(a: Trace, b: Trace, *, names: tuple[str, str] = ("A", "B"), course: Any = None,
                threshold_mm: float = 30.0) -> dict[str, Any]:
    """Compare run ``a`` with run ``b`` (see the module docstring). ``course`` (a
    simulator course) gives course distances; without it they are ``None``."""
    line = course.line.samples(PATH_STEP_MM) if course is not None else None
    ra, rb = _Run(names[0], a, line), _Run(names[1], b, line)
    tick = float(a.meta.get("period_s") or 0.004)
    sa, sb = status(a), status(b)
    return {
        "a": {"name": names[0], "end_s": round(float(ra.t[-1]), 4) if len(ra.t) else None, **sa},
        "b": {"name": names[1], "end_s": round(float(rb.t[-1]), 4) if len(rb.t) else None, **sb},
        "threshold_mm": threshold_mm,
        "apart_in_time": _first_apart_in_time(ra, rb, threshold_mm),
        "apart_in_space": _first_apart_in_space(ra, rb, threshold_mm),
        "events": _events(a, b, tick),
        "durations": _durations(ra, rb),
    }


def differs(d: dict[str, Any]) -> bool:
    """Do the runs part anywhere (in time, in space or by their events)?"""
    return bool(d["apart_in_time"] or d["apart_in_space"] or d["events"]["first_different"])


def terminal_safe(text: str) -> str:
    """``text`` with control characters (from trace texts) shown as escapes."""
    return "".join(c if c.isprintable() or c == "\n" else f"\\x{ord(c):02x}" if ord(c) < 256
                   else f"\\u{ord(c):04x}" for c in text)


def _short(text: str, n: int = 100) -> str:
    return text if len(text) <= n else text[:n - 1] + "…"


def _where(p: dict[str, Any]) -> str:
    s = "" if p.get("s_mm") is None else f", course distance {p['s_mm']:.0f} mm"
    item, state = p.get("item") or "", p.get("state") or ""
    what = f"{item} / {state}" if item and state and state != item else (item or state)
    return f"t = {p['t_s']:.3f} s at ({p['x_mm']:.0f}, {p['y_mm']:.0f}) mm{s}" + (f", in {what}" if what else "")


def _fmt(v: float | None) -> str:
    return "—" if v is None else f"{v:.3f}"


def format_diff(d: dict[str, Any]) -> str:
    """The comparison as text (terminal-safe: the caller escapes user text)."""
    a, b = d["a"], d["b"]
    out = [f"A: {a['name']}  ({'FAILED ' + a['why'] if a['failed'] else 'ok'}, ends {_fmt(a['end_s'])} s)",
           f"B: {b['name']}  ({'FAILED ' + b['why'] if b['failed'] else 'ok'}, ends {_fmt(b['end_s'])} s)", ""]
    for key, text in (("apart_in_time", "apart in time"), ("apart_in_space", "paths part")):
        p = d[key]
        if p is None:
            out.append(f"{text}: never more than {d['threshold_mm']:g} mm apart")
        else:
            out.append(f"{text} ({p['distance_mm']:.0f} mm): A {_where(p['a'])}")
            out.append(f"{' ' * len(text)}   B {_where(p['b'])}")
    ev = d["events"]
    first = ev["first_different"]
    if first is None:
        out.append(f"events: the same {ev['a_count']} events in the same order")
    else:
        for side in ("a", "b"):
            e = first[side]
            desc = "(no more events)" if e is None else \
                f"{e['t_s']:.3f} s {e['kind']} {_short(e['text'])}" + (f"  ({e['source']})" if e["source"] else "")
            out.append(f"first different event (#{first['index']}) {side.upper()}: {desc}")
    if ev["first_shifted"] is not None:
        s = ev["first_shifted"]
        out.append(f"first event at another time (#{s['index']}): {s['a']['kind']} {_short(s['a']['text'])} "
                   f"at {s['a']['t_s']:.3f} s / {s['b']['t_s']:.3f} s ({s['shift_s']:+.3f} s)")
    for key, head in (("items", "plan item"), ("states", "state")):
        rows = d["durations"][key]
        if not rows:
            continue
        width = max(len(head), *(len(r["name"]) for r in rows))
        out += ["", f"{head:<{width}}  {'A s':>8}  {'B s':>8}  {'B-A s':>8}"]
        out += [f"{r['name']:<{width}}  {_fmt(r['a_s']):>8}  {_fmt(r['b_s']):>8}  "
                f"{'—' if r['delta_s'] is None else format(r['delta_s'], '+.3f'):>8}" for r in rows]
    return "\n".join(out)
