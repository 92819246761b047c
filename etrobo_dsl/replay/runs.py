"""One trace as page data: decimated samples for drawing, exact events and timelines.

Samples are float32 arrays in base64 (little-endian), one per column, every
``stride``-th row and always the last; events, label changes and the timelines are
computed from every row and every event, so decimation never moves an event.
"""

from __future__ import annotations

import base64
from typing import Any

import numpy as np

from etrobo_dsl.tracefile import COLUMNS, Trace

#: the sample columns the page needs first (pose); the rest are plotted as channels
POSE = ("t_s", "x_mm", "y_mm", "heading_deg")
#: event kinds that end a run as a failure (the simulator's and the runtime's)
FAILURE_KINDS = ("fall", "course_out", "time_limit", "watchdog", "stuck", "device_end")


def channel_names(trace: Trace) -> list[str]:
    """Every numeric column but the pose and the label: the standard channels in their
    order, then any column a newer recorder added (plotted generically)."""
    std = [c for c in COLUMNS if c not in POSE and c != "label"]
    extra = sorted(k for k, v in trace.columns.items()
                   if k not in COLUMNS and np.asarray(v).ndim == 1 and len(v) == len(trace)
                   and np.asarray(v).dtype.kind in "fiub")
    return std + extra


def encode(values: np.ndarray) -> str:
    """float32 little-endian bytes in base64 (what the page decodes into a Float32Array)."""
    return base64.b64encode(np.asarray(values, dtype="<f4").tobytes()).decode("ascii")


def sample_rows(n: int, stride: int) -> np.ndarray:
    """Every ``stride``-th row index and the last one."""
    if n == 0:
        return np.zeros(0, dtype=int)
    idx = np.arange(0, n, max(1, stride))
    return idx if idx[-1] == n - 1 else np.append(idx, n - 1)


def label_runs(trace: Trace) -> list[list[float]]:
    """``[t_start, label]`` wherever the label changes (from every row)."""
    lab = np.asarray(trace["label"]).astype(int)
    if not len(lab):
        return []
    starts = np.concatenate(([0], np.nonzero(np.diff(lab))[0] + 1))
    t = trace["t_s"]
    return [[round(float(t[i]), 6), int(lab[i])] for i in starts]


def _end_time(trace: Trace) -> float:
    t_end = float(trace["t_s"][-1]) if len(trace) else 0.0
    return max([t_end] + [e.t_s for e in trace.events])


def timelines(trace: Trace) -> dict[str, Any]:
    """The plan items and each machine's states as ``[t0, t1, name, source]`` intervals.

    A plan item runs from its ``section`` event to its ``item_end``; a state from its
    ``state`` event to its ``state_exit`` (or the machine's next state, or the end of
    the item running it, or the end of the run). A machine is the state's name less
    its last part (``area_2/drive/obstacle_run/follow`` → ``area_2/drive/obstacle_run``).
    """
    t_end = _end_time(trace)
    plan: list[list[Any]] = []
    machines: dict[str, list[list[Any]]] = {}
    open_item: dict[str, list[Any]] = {}
    open_state: dict[str, list[Any]] = {}  # machine -> its current interval

    def close_machines(t: float, prefix: str | None = None) -> None:
        for m in list(open_state):
            if prefix is None or m == prefix or m.startswith(prefix + "/"):
                open_state.pop(m)[1] = t

    for e in trace.events:
        if e.kind == "section":
            name = e.text.rsplit(" ", 1)[0] if " " in e.text else e.text
            plan.append([e.t_s, None, name, e.source])
            open_item[name] = plan[-1]
        elif e.kind == "item_end":
            item = open_item.pop(e.text, None)
            if item is not None:
                item[1] = e.t_s
            close_machines(e.t_s)  # the item's machines end with it
        elif e.kind == "state":
            full = e.text.split(" ", 1)[0]
            machine, _, state = full.rpartition("/")
            machine = machine or "(machine)"
            if machine in open_state:
                open_state.pop(machine)[1] = e.t_s
            iv = [e.t_s, None, state or full, e.source]
            machines.setdefault(machine, []).append(iv)
            open_state[machine] = iv
        elif e.kind == "state_exit":
            machine = e.text.split(" ", 1)[0].rpartition("/")[0] or "(machine)"
            if machine in open_state:
                open_state.pop(machine)[1] = e.t_s
        elif e.kind == "machine_done":
            close_machines(e.t_s, e.text.split(" ", 1)[0])
    for iv in plan:
        iv[1] = t_end if iv[1] is None else iv[1]
    close_machines(t_end)
    return {"plan": _rounded(plan), "machines": [[m, _rounded(ivs)] for m, ivs in machines.items()]}


def _rounded(ivs: list[list[Any]]) -> list[list[Any]]:
    return [[round(a, 6), round(b, 6), n, s] for a, b, n, s in ivs]


def status(trace: Trace) -> dict[str, Any]:
    """Did the run fail? From the result the simulator stored in the trace, else from
    its events. ``failed``: a fall, course-out, time limit, watchdog or an unfinished
    run; ``missed``: the difficult sections it did not clear."""
    result = trace.meta.get("result")
    if isinstance(result, dict):
        failure = result.get("failure")
        missed = [str(s.get("name")) for s in result.get("sections", ())
                  if isinstance(s, dict) and not s.get("cleared")]
        why = ""
        if isinstance(failure, dict):
            why = f"{failure.get('kind', 'failure')}: {failure.get('where', '')}".strip(": ")
        elif not result.get("completed"):
            why = "not completed"
        return {"failed": bool(failure) or not result.get("completed"), "why": why, "missed": missed,
                "result_time_s": result.get("result_time_s"), "run_time_s": result.get("run_time_s")}
    bad = next((e for e in trace.events if e.kind in FAILURE_KINDS), None)
    done = any(e.kind == "run_end" and "plan_complete" in e.text for e in trace.events)
    why = f"{bad.kind}: {bad.text}" if bad is not None else ("" if done else "no plan_complete event")
    return {"failed": bad is not None or not done, "why": why, "missed": [],
            "result_time_s": None, "run_time_s": None}


def run_data(trace: Trace, name: str, stride: int) -> dict[str, Any]:
    """The page's data for one trace (see the module docstring)."""
    rows = sample_rows(len(trace), stride)
    channels = channel_names(trace)
    meta = {k: v for k, v in trace.meta.items() if k != "result"}
    return {
        "name": name,
        "meta": meta,
        "status": status(trace),
        "period_s": float(trace.meta.get("period_s") or _period(trace)),
        "ticks": len(trace),
        "t_end": round(_end_time(trace), 6),
        "stride": int(stride),
        "pose": {c: encode(np.asarray(trace[c])[rows]) for c in POSE},
        "channels": [[c, encode(np.asarray(trace.columns[c])[rows])] for c in channels],
        "labels": list(trace.labels),
        "label_runs": label_runs(trace),
        "events": [[round(e.t_s, 6), e.kind, e.text, e.source] for e in trace.events],
        "timelines": timelines(trace),
    }


def _period(trace: Trace) -> float:
    t = trace["t_s"]
    return float(np.median(np.diff(t))) if len(t) > 1 else 0.004


def sample_bytes(traces: list[Trace], stride: int) -> int:
    """The base64 size of every run's samples at ``stride``."""
    total = 0
    for tr in traces:
        n = len(sample_rows(len(tr), stride))
        cols = len(POSE) + len(channel_names(tr))
        total += cols * (4 * ((4 * n + 2) // 3) + 8)
    return total
