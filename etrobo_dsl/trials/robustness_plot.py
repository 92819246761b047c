"""``robustness --plot``: each item's window around its current value.

One row per item. The x axis is the move from the current value in multiples of the
item's knife-edge threshold (10 mm, 3 deg, 10 % of the value), so items of every unit
share it; the band between -1 and +1 is the knife-edge zone. A bar is the window; an
edge that fails ends in a bar, an edge that is a range end or the search limit in an
arrow; a knife-edge item is red, an explained narrow one orange, and one that fails
where it stands is a red cross at 0. matplotlib runs headless (Agg) and is imported only when a plot is asked for.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Sequence

from etrobo_dsl.fileio import atomic_output
from etrobo_dsl.textsafe import escape_controls
from etrobo_dsl.trials.robustness import format_value

#: the formats matplotlib writes that a user would ask for
FORMATS = (".png", ".svg", ".pdf")


def short_name(item: str) -> str:
    """A literal's ``LINE:COL`` (its file is the report's), anything else as it is."""
    parts = item.rsplit(":", 2)
    if len(parts) == 3 and parts[1].isdigit() and parts[2].isdigit():
        return f"{parts[1]}:{parts[2]}"
    return item


def plot_windows(path: str | Path, rows: Sequence[Mapping[str, Any]], title: str = "") -> Path:
    """Draw the report's ``rows`` (:func:`~etrobo_dsl.trials.robustness.window_json`)
    to ``path``; the format is its suffix."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fmt = Path(path).suffix.lower()
    fig, ax = plt.subplots(figsize=(9, 0.28 * len(rows) + 1.4))
    ax.axvspan(-1, 1, color="0.9", zorder=0)
    labels = []
    for y, r in enumerate(rows):
        t = r["threshold"] or 1.0
        colour = "tab:red" if r["knife_edge"] else "tab:orange" if r.get("narrow") else "tab:blue"
        labels.append(f"{escape_controls(short_name(str(r['item'])))} = {format_value(r['value'], r['unit'])}")
        if not r["passes_now"] or r["low"] is None or r["high"] is None:
            ax.plot([0], [y], marker="x", color="tab:red", markersize=9, mew=2)
            continue
        lo, hi = (r["low"] - r["value"]) / t, (r["high"] - r["value"]) / t
        ax.plot([lo, hi], [y, y], color=colour, linewidth=5, solid_capstyle="butt")
        ax.plot([0], [y], marker="|", color="black", markersize=12, mew=2)
        for x, open_end, side in ((lo, r["low_is_range_end"], "<"), (hi, r["high_is_range_end"], ">")):
            ax.plot([x], [y], marker=side if open_end else "|", color=colour, markersize=8, mew=2)
    ax.set_yticks(range(len(rows)), labels, fontsize="small")
    ax.invert_yaxis()
    ax.set_ylim(len(rows) - 0.5, -0.5)
    ax.set_xlabel("move from the current value, in knife-edge thresholds\n"
                  "bar: the window;  |: fails beyond;  < >: range end or search limit;  "
                  "grey: the knife-edge zone;  red: knife-edge;  orange: narrow, explained",
                  fontsize="small")
    ax.axvline(0, color="black", linewidth=0.8)
    ax.grid(True, axis="x", alpha=0.3)
    flagged = sum(1 for r in rows if r["knife_edge"])
    ax.set_title((escape_controls(title) + "\n" if title else "")
                 + f"{len(rows)} items, {flagged} knife-edge (red)", fontsize="medium")
    fig.tight_layout()
    try:
        with atomic_output(path, "plot") as tmp:
            fig.savefig(tmp, format=fmt.lstrip("."), dpi=110)
    finally:
        plt.close(fig)
    return Path(path)
