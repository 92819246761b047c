"""``sweep --plot``: success rate against the swept parameter, with 95 % intervals.

One panel per shown section; the x axis is the first ``--grid`` parameter, one line per
combination of the other grid parameters.  matplotlib runs headless (Agg).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Sequence

from etrobo_dsl.errors import UsageError
from etrobo_dsl.trials.sweep import Grid, row_rate


def plot_sweep(path: str | Path, grids: Sequence[Grid], rows: Sequence[Mapping[str, Any]],
               names: Sequence[str], title: str = "") -> Path:
    """Draw the sweep to ``path`` (format from its suffix: .png, .svg, .pdf)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    first, others = grids[0], grids[1:]
    numeric = first.numbers is not None
    xs_of = {v: (first.numbers[i] if numeric else i) for i, v in enumerate(first.values)}  # type: ignore[index]
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 2.6 * len(names) + 0.8),
                             squeeze=False, sharex=True)
    groups: dict[tuple[tuple[str, str], ...], list[Mapping[str, Any]]] = {}
    for row in rows:
        rest = tuple((g.name, row["setting"][g.name]) for g in others)
        groups.setdefault(rest, []).append(row)
    for ax, name in zip(axes[:, 0], names):
        for rest, members in groups.items():
            xs, ys, lo, hi = [], [], [], []
            for row in members:
                r = row_rate(row, name)
                if not r["n"]:
                    continue
                xs.append(xs_of[row["setting"][first.name]])
                ys.append(r["rate"])
                lo.append(r["rate"] - r["ci_low"])
                hi.append(r["ci_high"] - r["rate"])
            label = " ".join(f"{k}={v}" for k, v in rest) or None
            ax.errorbar(xs, ys, yerr=[lo, hi], marker="o", capsize=4, label=label)
        ax.set_ylim(-0.05, 1.05)
        ax.set_ylabel(f"{name}\nsuccess rate")
        ax.grid(True, alpha=0.3)
        if others:
            ax.legend(fontsize="small")
    bottom = axes[-1, 0]
    unit = f" [{first.unit}]" if numeric and first.unit else ""
    bottom.set_xlabel(first.name + unit)
    if not numeric:
        bottom.set_xticks(range(len(first.values)), list(first.values))
    n = max((row["summary"]["n"] for row in rows), default=0)
    fig.suptitle((title + "  " if title else "") + f"(n = {n} per setting, 95 % Wilson intervals)",
                 fontsize="medium")
    fig.tight_layout()
    out = Path(path)
    try:
        fig.savefig(out, dpi=110)
    except (OSError, ValueError) as exc:
        raise UsageError(f"cannot write plot {out}: {exc}") from None
    finally:
        plt.close(fig)
    return out
