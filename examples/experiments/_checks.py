"""Trial functions for experiments whose success is not one of the course's sections.

The course scores difficult sections (Figure L, Shinkansen, parking); the seed also
measured element technologies that no section scores: whether the barcode was read
right, whether line return found the line.  These functions run the simulator as the
default trial does and add that judgement as a ``kind: "difficult"`` section, so the
summary, the sweep table and the plot count it like any other.
"""

from __future__ import annotations

import re
from typing import Any

from etrobo_dsl.simulate import simulate
from etrobo_dsl.trials.spec import Trial, local_strategy_path

_TUPLE = re.compile(r"\(([-\d,\s]*)\)")


def _run(trial: Trial) -> dict[str, Any]:
    return simulate(local_strategy_path(trial), course=trial.course, seed=trial.seed,
                    overrides=tuple(trial.override_strings()), randomize=trial.randomize, events=True)


def _produced(result: dict[str, Any], name: str) -> tuple[int, ...] | None:
    """The last value an action produced under ``name`` (``read_barcode -> (1, 3, 0, 2)``)."""
    found = None
    for event in result.get("events") or ():
        if event.get("kind") == "produce" and event.get("name") == name:
            m = _TUPLE.search(str(event.get("detail", "")))
            if m:
                found = tuple(int(v) for v in m.group(1).split(",") if v.strip())
    return found


def _true_layout(trial: Trial, course_name: str) -> tuple[int, ...]:
    """The layout the course's first barcode encodes in this trial (the obstacle layout
    may be randomized, and the barcode is re-encoded with it)."""
    from etrobo_dsl.sim import Simulator

    sim = Simulator(course=course_name, seed=trial.seed, randomize=trial.randomize)
    try:
        course = sim.course
        barcode = course.barcodes[0]
        grid = next((g for g in course.grids if g.name == barcode.encodes), None)
        return tuple(grid.layout if grid else barcode.layout)
    finally:
        sim.close()


def _judged(result: dict[str, Any], name: str, ok: bool, why: str) -> dict[str, Any]:
    sections = [s for s in result.get("sections", ()) if not (s.get("kind") == "difficult"
                                                                and s.get("name") == name)]
    sections.append({"name": name, "kind": "difficult", "cleared": ok, "bonus_s": 0.0,
                     "time_s": None, "budget_s": None, "why": why})
    out = dict(result, sections=sections)
    out["events"] = len(result.get("events") or ())  # keep the records small
    return out


def barcode_trial(trial: Trial) -> dict[str, Any]:
    """Success = the layout ``read_barcode() -> layout`` produced is the true one."""
    result = _run(trial)
    truth = _true_layout(trial, str(result["course"]))
    read = _produced(result, "layout")
    ok = read == truth
    why = "read correctly" if ok else (f"read {list(read)}, true {list(truth)}" if read is not None
                                       else "no barcode read")
    return _judged(result, "barcode", ok, why)


def line_return_trial(trial: Trial) -> dict[str, Any]:
    """Success = the ``line_return`` plan item ended (the line was found) and the trace
    after it ran its distance without leaving the course."""
    result = _run(trial)
    plan = {s["name"]: s for s in result.get("sections", ()) if s.get("kind") == "plan"}
    found = bool(plan.get("line_return", {}).get("cleared"))
    followed = bool(plan.get("follow", {}).get("cleared")) and not result.get("failure")
    why = "found and followed" if found and followed else (
        "line found, then lost" if found else "line not found")
    return _judged(result, "line_return", found and followed, why)
