"""The picture of a run: the course with the path coloured by label, events, time series."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from etrobo_dsl.errors import UsageError
from etrobo_dsl.fileio import atomic_output, check_output_path, is_stream

if TYPE_CHECKING:  # checking an image path (``sim --plot``, before the run) needs neither
    from etrobo_dsl.sim.course import Course
    from etrobo_dsl.tracefile import Trace

EVENT_COLOURS = {"fall": "#c0392b", "course_out": "#c0392b", "time_limit": "#c0392b",
                 "contact": "#e74c3c", "gate": "#e67e22", "wheel": "#8e44ad"}


#: image formats a picture is written in, chosen by the output's suffix
IMAGE_FORMATS = ("png", "svg", "pdf", "jpg", "jpeg", "webp", "tif", "tiff", "eps", "ps")


def check_image_path(out: str | Path, dpi: int = 110) -> str:
    """The image format of ``out`` (from its suffix); :class:`UsageError` before any
    drawing when the suffix, the folder or ``dpi`` cannot work."""
    path = check_output_path(out, "plot")
    fmt = path.suffix[1:].lower()
    if not fmt and is_stream(path):  # `-o -`, /dev/stdout, a FIFO: no suffix to go by
        fmt = IMAGE_FORMATS[0]
    if fmt not in IMAGE_FORMATS:
        raise UsageError(f"{path}: cannot draw a {fmt or 'suffix-less'} file",
                         hint=f"end the file name in .png (or {', '.join('.' + f for f in IMAGE_FORMATS[1:])})")
    if dpi <= 0:
        raise UsageError(f"--dpi must be a positive number of dots per inch, got {dpi}",
                         hint="the default is 110; 200 gives a sharper picture")
    return fmt


def plot_run(trace: Trace, course: Course | None, out: str | Path, *, title: str = "",
             dpi: int = 110) -> Path:
    """Draw ``trace`` (on ``course`` when given) into the image file ``out`` (headless).

    The image is written through a temporary file, so a failure leaves no half-written
    picture; a bad suffix, folder or ``dpi`` is a :class:`UsageError` (exit 2).
    """
    fmt = check_image_path(out, dpi)
    import matplotlib
    import numpy as np

    from etrobo_dsl.sim.draw import draw_course

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(13, 10))
    grid = fig.add_gridspec(4, 1, height_ratios=[3.2, 1, 1, 1], hspace=0.45)
    ax = fig.add_subplot(grid[0])
    if course is not None:
        draw_course(ax, course)
    else:
        ax.set_aspect("equal")
    x, y, t = trace["x_mm"], trace["y_mm"], trace["t_s"]
    lab = trace["label"].astype(int) if len(trace) else np.zeros(0, dtype=int)
    used = sorted(set(lab.tolist()))
    cmap = plt.get_cmap("tab10" if len(used) <= 10 else "tab20")
    for k, li in enumerate(used):
        sel = lab == li
        # draw each label's stretch as its own runs so gaps are not bridged
        idx = np.nonzero(sel)[0]
        runs = np.split(idx, np.nonzero(np.diff(idx) > 1)[0] + 1) if len(idx) else []
        name = trace.labels[li] if 0 <= li < len(trace.labels) else str(li)
        for j, run in enumerate(runs):
            lo, hi = run[0], min(run[-1] + 2, len(x))
            ax.plot(x[lo:hi], y[lo:hi], color=cmap(k % cmap.N), lw=1.6, zorder=7,
                    label=(name or "(no label)") if j == 0 else None)
    if used:
        # beside the map, in columns when there are many labels (states of every machine)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=6, framealpha=0.8,
                  ncol=1 + len(used) // 22, borderaxespad=0.0)
    loud = {"fall", "course_out", "contact", "time_limit", "gate", "watchdog"}
    few = len(trace.events) <= 25
    for ev in trace.events:
        if len(t) == 0:
            break
        i = min(int(np.searchsorted(t, ev.t_s)), len(t) - 1)
        colour = EVENT_COLOURS.get(ev.kind, "#34495e")
        big = ev.kind in ("fall", "course_out", "contact")
        ax.plot([x[i]], [y[i]], marker="x" if big else ".", color=colour, ms=8 if big else 3, zorder=8)
        if ev.kind in loud or (few and ev.kind != "wheel"):
            ax.annotate(ev.text[:32], (x[i], y[i]), fontsize=5, color=colour, zorder=8,
                        xytext=(3, 3), textcoords="offset points")
    ax.set_title(title or f"run on {course.name if course else trace.meta.get('course', '?')}")
    panels = ((("light_raw", "light raw"),), (("left_pct", "left %"), ("right_pct", "right %"),
                                               ("steer_deg", "steer deg")),
              (("speed_mm_s", "speed mm/s"), ("sonar_cm", "sonar cm")))
    for row, cols in enumerate(panels, start=1):
        pax = fig.add_subplot(grid[row])
        for name, text in cols:
            pax.plot(t, trace[name], lw=0.8, label=text)
        for ev in trace.events:
            if ev.kind in ("fall", "course_out", "contact", "state", "section"):
                pax.axvline(ev.t_s, color=EVENT_COLOURS.get(ev.kind, "#bbbbbb"), lw=0.5, alpha=0.6)
        pax.legend(loc="upper right", fontsize=7)
        pax.grid(alpha=0.3)
        if len(t) > 1 and t[-1] > t[0]:
            pax.set_xlim(t[0], t[-1])
    pax.set_xlabel("t [s]")
    path = Path(out)
    try:
        with atomic_output(path, "plot") as tmp:
            fig.savefig(tmp, dpi=dpi, bbox_inches="tight", format=fmt)
    finally:
        plt.close(fig)
    return path


def course_of(trace: Trace) -> Any:
    """The course a trace was recorded on, when it can still be loaded."""
    from etrobo_dsl.errors import CourseError
    from etrobo_dsl.sim.course import load_course

    for key in ("course_source", "course"):
        name = trace.meta.get(key)
        if name:
            try:
                c = load_course(name if str(name).endswith((".yaml", ".yml")) and Path(name).exists()
                                else str(trace.meta.get("course")))
            except CourseError:
                continue
            layout = trace.meta.get("layout")
            return c.with_layout(layout) if layout and c.grids else c
    return None
