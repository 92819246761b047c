"""The replay page: data from traces, inlined with the page's script and style.

The page (``assets/replay.html``, ``replay.js``, ``replay.css``) is one file with no
external reference: no network, no CDN, viewable offline and shareable by mail.
The data is a JSON object in a ``<script type="application/json">`` element.
"""

from __future__ import annotations

import html
import json
import math
from importlib import resources
from pathlib import Path
from typing import Any, Sequence

from etrobo_dsl.errors import UsageError
from etrobo_dsl.fileio import atomic_output
from etrobo_dsl.replay.runs import run_data, sample_bytes
from etrobo_dsl.tracefile import Trace

#: the size a page aims at: one run in 2 MB, many runs in 10 MB (less a margin)
ONE_RUN_BYTES = 1_900_000
MANY_RUNS_BYTES = 9_500_000
#: the stride never makes samples sparser than this (seconds between drawn samples)
MAX_SAMPLE_GAP_S = 0.2
#: more traces than this on one page would not be readable (and would not fit)
MAX_TRACES = 100


def default_limit(n_runs: int) -> int:
    return min(MANY_RUNS_BYTES, ONE_RUN_BYTES * max(1, n_runs))


def _asset(name: str) -> str:
    return (resources.files("etrobo_dsl") / "replay" / "assets" / name).read_text(encoding="utf-8")


def _course_data(trace: Trace) -> tuple[Any, dict[str, Any] | None]:
    from etrobo_dsl.replay.geometry import course_geometry
    from etrobo_dsl.sim.plot import course_of

    course = course_of(trace)
    return course, (course_geometry(course) if course is not None else None)


def _layout_parts(course: Any, layout: Any) -> dict[str, Any] | None:
    """The obstacles and barcode of ``course`` laid out as ``layout`` (runs differ)."""
    from etrobo_dsl.errors import CourseError
    from etrobo_dsl.replay.geometry import course_geometry

    if not layout or course is None or not course.grids:
        return None
    try:
        geo = course_geometry(course.with_layout(layout))
    except CourseError:
        return None
    return {"obstacles": geo["obstacles"], "barcode": geo["barcode"]}


def _robot(trace: Trace) -> dict[str, float]:
    """The footprint drawn: rear overhang, front reach, width, wheelbase, tread (mm)."""
    from etrobo_dsl.errors import CourseError
    from etrobo_dsl.robot import load_robot

    geo: dict[str, Any] = {}
    sim: dict[str, Any] = {}
    try:
        profile = load_robot(str(trace.meta.get("robot") or "nxtrike"))
        geo, sim = profile.section("geometry"), profile.section("sim")
    except CourseError:
        pass  # an unknown robot (a trace from elsewhere): the simulator's defaults
    wheelbase = float(geo.get("wheelbase_mm", 170))
    return {"rear": float(sim.get("body_rear_mm", 60)), "front": float(sim.get("body_front_mm", 250)),
            "width": float(sim.get("body_width_mm", 180)), "wheelbase": wheelbase,
            "tread": float(geo.get("tread_mm", 150)),
            "sensor": wheelbase + float(geo.get("sensor_offset_mm", 60))}


def build_replay(runs: Sequence[tuple[str, Trace]], *, title: str = "", diff: dict[str, Any] | None = None,
                 limit_bytes: int | None = None) -> dict[str, Any]:
    """The page's data for ``runs`` (name, trace), decimated to fit ``limit_bytes``."""
    if not runs:
        raise UsageError("replay needs at least one trace")
    if len(runs) > MAX_TRACES:
        raise UsageError(f"{len(runs)} traces: one page shows at most {MAX_TRACES}",
                         hint="replay the failed trials and a few good ones (the trials summary lists them)")
    traces = [t for _n, t in runs]
    limit = default_limit(len(runs)) if limit_bytes is None else int(limit_bytes)
    course, geometry = _course_data(traces[0])
    data: dict[str, Any] = {
        "format": "etrobo-dsl-replay", "version": 1,
        "title": title or "replay: " + ", ".join(n for n, _t in runs[:4]) + (" …" if len(runs) > 4 else ""),
        "course": geometry, "robot": _robot(traces[0]), "diff": diff,
        # first without samples (one row each), to measure what the samples may take
        "runs": [run_data(t, n, max(1, len(t))) for n, t in runs],
    }
    layouts = {json.dumps(t.meta.get("layout")) for t in traces}
    if len(layouts) > 1:
        for run, t in zip(data["runs"], traces):
            run["layout_parts"] = _layout_parts(course, t.meta.get("layout"))
    fixed = len(_asset("replay.html")) + len(_asset("replay.js")) + len(_asset("replay.css"))
    without = json.dumps({**data, "runs": [{**r, "pose": {}, "channels": []} for r in data["runs"]]})
    budget = limit - fixed - len(without.encode("utf-8")) - 20_000
    stride = _stride(traces, budget)
    for run, t in zip(data["runs"], traces):
        run.update(run_data(t, run["name"], stride))
    return data


def _stride(traces: list[Trace], budget: int) -> int:
    """The smallest stride whose samples fit ``budget`` bytes."""
    full = sample_bytes(traces, 1)
    if full <= budget:
        return 1
    if budget <= 0:
        raise UsageError(f"the {len(traces)} traces' events and timelines alone exceed the page's size limit",
                         hint="replay fewer traces at once, or raise --max-size")
    stride = max(1, math.ceil(full / budget))
    while sample_bytes(traces, stride) > budget:
        stride += 1
    period = min(float(t.meta.get("period_s") or 0.004) for t in traces)
    if stride * period > MAX_SAMPLE_GAP_S:
        raise UsageError(f"{len(traces)} traces do not fit the page's size limit even with one sample "
                         f"every {MAX_SAMPLE_GAP_S:g} s",
                         hint="replay fewer traces at once, or raise --max-size")
    return stride


def _finite(value: Any) -> Any:
    """``value`` with NaN and infinities as ``None`` (JSON has no such numbers)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    return value


def render_html(data: dict[str, Any]) -> str:
    """The page with ``data``, script and style inlined."""
    # "</" cannot end the script element early; U+2028/9 are valid JSON but not JS
    payload = (json.dumps(_finite(data), separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
               .replace("\u2028", "\\u2028").replace("\u2029", "\\u2029"))
    page = _asset("replay.html")
    parts = {"@@TITLE@@": html.escape(str(data.get("title", "replay"))), "@@STYLE@@": _asset("replay.css"),
             "@@SCRIPT@@": _asset("replay.js").replace("</", "<\\/"), "@@DATA@@": payload}
    for key, value in parts.items():
        head, sep, tail = page.partition(key)
        page = head + value + tail if sep else page
    return page


def write_replay(data: dict[str, Any], out: str | Path) -> Path:
    """Write the page to ``out`` atomically; returns the path."""
    text = render_html(data)
    path = Path(out)
    with atomic_output(path, "replay") as tmp:
        Path(tmp).write_text(text, encoding="utf-8")
    return path
