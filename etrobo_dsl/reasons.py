"""Why a run ended as it did, in words: one ``reason`` line for the run, one for every
difficult section it did not clear, and the run's events (the runtime's and the
simulator's) as one time-ordered log.

The words say what happened, where on the course (x/y of the rear axle, course
distance), when, and in which plan item or state, e.g. "touched the train at 31.2 s in
shinkansen/cross, x 2410 y 1390 mm". ``reason_key`` is the same without the numbers, so
that ``trials`` can group runs that failed the same way. No numpy, no simulator: this
works on what :func:`etrobo_dsl.simulate.simulate` collected.
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass
from typing import Any, Iterable, Mapping, Sequence

__all__ = ["End", "SimEvent", "Timeline", "run_reason", "section_reasons"]

#: (t, kind, text, x, y): one thing that happened on the course (Simulator.events)
SimEvent = tuple[float, str, str, float, float]

#: the runtime event kinds that change what is active
_ACTIVE = ("item_start", "state_enter")


@dataclass(frozen=True)
class End:
    """Where and how the run ended."""

    t_s: float
    x_mm: float
    y_mm: float
    s_mm: float  # course distance of the line point nearest the rear axle
    odometry_mm: float  # the robot's own distance estimate
    goal: tuple[str, float] | None  # the goal gate's name and course distance
    time_limit_s: float
    start_s_mm: float = 0.0  # where the run started (--start)


class Timeline:
    """The runtime's events and the simulator's, merged in time order."""

    def __init__(self, runtime: Iterable[Mapping[str, Any]], sim: Sequence[SimEvent]) -> None:
        self.runtime = list(runtime)
        self._times = [float(e["t_s"]) for e in self.runtime if e["kind"] in _ACTIVE]
        self._labels = [str(e["name"]) for e in self.runtime if e["kind"] in _ACTIVE]
        self.sim = sorted(sim, key=lambda e: e[0])

    def active_at(self, t_s: float) -> str:
        """The plan item or machine/state that was active at ``t_s``."""
        i = bisect_right(self._times, t_s + 1e-9)
        return self._labels[i - 1] if i else ""

    def events(self) -> list[dict[str, Any]]:
        """Every event as ``sim --json --events`` lists it; at equal times the course's
        event (a gate, a fall) comes before the runtime's reaction to it."""
        merged = [(float(e["t_s"]), 1, i, dict(e)) for i, e in enumerate(self.runtime)]
        for i, (t, kind, text, x, y) in enumerate(self.sim):
            where = self.active_at(t)
            merged.append((t, 0, i, {"t_s": round(t, 6), "kind": kind, "name": text,
                                     "detail": _place(x, y, where), "where": "",
                                     "x_mm": round(x, 1), "y_mm": round(y, 1), "in": where}))
        merged.sort(key=lambda m: (m[0], m[1], m[2]))
        return [m[3] for m in merged]

    def first(self, kind: str, text: str = "", since: float = -1.0) -> SimEvent | None:
        """The first simulator event of ``kind`` (whose text starts with ``text``)."""
        return next((e for e in self.sim if e[1] == kind and e[2].startswith(text) and e[0] >= since),
                    None)

    def at(self, e: SimEvent) -> str:
        """``at 31.2 s in shinkansen/cross, x 2410 y 1390 mm``"""
        return f"at {e[0]:.1f} s {_place(e[3], e[4], self.active_at(e[0]))}"


def _place(x: float, y: float, where: str) -> str:
    inside = f"in {where}, " if where else ""
    return f"{inside}x {int(round(x))} y {int(round(y))} mm"


def _ended(end: End, tl: Timeline) -> str:
    return f"the run ended at {end.t_s:.1f} s {_place(end.x_mm, end.y_mm, tl.active_at(end.t_s))}"


def section_reasons(sections: Sequence[Mapping[str, Any]], tl: Timeline, end: End) -> dict[str, str]:
    """For every difficult section not cleared: its ``why`` with when and where."""
    out: dict[str, str] = {}
    for sec in sections:
        if sec.get("cleared"):
            continue
        why = str(sec.get("why") or "not cleared")
        name = str(sec.get("name"))
        if why.startswith("touched the train"):
            e = tl.first("contact", "train")
            out[name] = f"{why} {tl.at(e)}" if e else why
        elif why.startswith("touched obstacle"):
            obstacle = why.split()[2]
            e = tl.first("contact", obstacle)
            out[name] = f"touched obstacle {obstacle} {tl.at(e)} (moved it)" if e else why
        elif why == "behind the start":
            out[name] = f"behind the start (the run started at course s {end.start_s_mm:.0f} mm)"
        elif why == "not reached":
            out[name] = f"not reached: {_ended(end, tl)} (course s {end.s_mm:.0f} mm)"
        else:
            entered = sec.get("t_enter_s")
            since = f"entered at {float(entered):.1f} s; " if entered is not None else ""
            stall = tl.first("stall", since=float(entered) if entered is not None else -1.0)
            stalled = f"; stalled {stall[2]}" if stall else ""
            out[name] = f"{why} ({since}{_ended(end, tl)}{stalled})"
    return out


def run_reason(run: Mapping[str, Any], tl: Timeline, end: End) -> tuple[str, str]:
    """``(reason, reason_key)`` of one run (``run`` is the ``sim --json`` object so far)."""
    failure = run.get("failure") or {}
    kind = failure.get("kind")
    active = tl.active_at(end.t_s)
    stalls = [e for e in tl.sim if e[1] == "stall"]
    if kind in ("fall", "course_out"):  # where: "front wheel fell off bridge (edge 2)"
        what = str(failure.get("where") or kind)
        return (f"{what} at {float(failure['t_s']):.1f} s "
                f"{_place(failure['x_mm'], failure['y_mm'], active)}"
                f" (course s {float(failure.get('s_mm', end.s_mm)):.0f} mm)", f"{what} in {active}")
    if kind == "run_error":  # a value that could not be computed (a division by zero)
        return (f"{failure.get('detail')} at {float(failure['t_s']):.1f} s in {active} ({failure.get('source')})",
                f"run error in {active}")
    if kind in ("time_limit", "stuck") or run.get("end_reason") == "watchdog":
        ongoing = [e for e in stalls if e[2].endswith(("the time limit", "the end of the run"))]
        if ongoing:
            e = ongoing[-1]
            what = e[2].split(" from ")[0]
            return (f"stalled {e[2]} {_place(e[3], e[4], tl.active_at(e[0]))}",
                    f"stalled {what} in {tl.active_at(e[0])}")
        return (f"time limit {end.time_limit_s:g} s reached {_place(end.x_mm, end.y_mm, active)} "
                f"(course s {end.s_mm:.0f} mm)", f"time limit in {active}")
    if not run.get("completed") and end.goal is not None:
        gate, at = end.goal
        gap = at - end.s_mm
        named = "the goal gate" + ("" if gate == "goal" else f" {gate}")
        short = f"{gap:.0f} mm before {named}" if gap > 0 else f"without crossing {named}"
        if at <= end.start_s_mm:
            short = f"having started past {named} (course s {end.start_s_mm:.0f} mm)"
        return (f"plan ended at {end.t_s:.1f} s at odometry {end.odometry_mm:.0f} mm "
                f"(course s {end.s_mm:.0f} mm), {short}", f"plan ended before {named}")
    done = (f"completed in {float(run['run_time_s']):.2f} s" if run.get("completed")
            else f"plan ended at {end.t_s:.1f} s (the course has no goal gate)")
    train = tl.first("contact", "train")
    if train is not None:
        return f"{done}; touched the train {tl.at(train)}", "touched the train"
    missed = [s for s in run.get("sections", ()) if s.get("kind") == "difficult" and not s.get("cleared")]
    if missed:
        names = ", ".join(str(s["name"]) for s in missed)
        return f"{done}; not cleared: {names}", f"not cleared: {names}"
    return done, "ok"
