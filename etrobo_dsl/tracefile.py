"""Run traces: one row per recorded tick, plus events, labels and metadata.

The simulator and device runs fill the same :class:`TraceRecorder` (on a robot x/y come
from odometry; the recorder does not care). Rows are appended into a flat
``array.array`` (no per-tick allocation besides the tuple); :meth:`TraceRecorder.save`
writes a ``.npz`` holding one array per column and a JSON string (``meta_json``) with
events, labels and metadata, so ``numpy.load`` (or pandas via ``load_trace(...).frame()``)
reads it in milliseconds.

Coordinates: the course frame (x right, y up, mm; heading counter-clockwise from +x in
degrees); steering + = right; powers in % (+ = forward). A recorder may add columns
beyond :data:`COLUMNS` (the simulator adds ``gyro_dps``); readers keep any they find.
"""

from __future__ import annotations

import json
import zipfile
import zlib
from array import array
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from etrobo_dsl.errors import UsageError
# re-exported: these lived here first and callers import them from this module
from etrobo_dsl.fileio import OutputError, atomic_output, check_output_path, input_problem  # noqa: F401

#: the columns every trace has, in row order
COLUMNS: tuple[str, ...] = ("t_s", "x_mm", "y_mm", "heading_deg", "light_raw", "sonar_cm",
                            "left_pct", "right_pct", "steer_deg", "speed_mm_s", "label")
FORMAT_VERSION = 1

if TYPE_CHECKING:  # numpy is imported where a trace is turned into arrays, saved or read:
    import numpy as np  # a run that records no trace (``sim`` without --trace) needs none


@dataclass(frozen=True)
class Event:
    t_s: float
    kind: str
    text: str
    source: str = ""  # e.g. the DSL location "r_course.etr:12:5" or "sim"


class TraceRecorder:
    """Columnar trace being recorded. ``label`` is an index into ``labels``."""

    def __init__(self, meta: dict[str, Any] | None = None) -> None:
        self._rows = array("d")
        self.events: list[Event] = []
        self.labels: list[str] = [""]
        self._label_index: dict[str, int] = {"": 0}
        self.label = 0
        self.meta: dict[str, Any] = dict(meta or {})
        #: columns beyond COLUMNS (e.g. ``gyro_dps``), one value per row, by :meth:`extra`
        self._extra: dict[str, array] = {}

    # -- recording ---------------------------------------------------------
    def row(self, t_s: float, x_mm: float, y_mm: float, heading_deg: float, light_raw: float,
            sonar_cm: float, left_pct: float, right_pct: float, steer_deg: float,
            speed_mm_s: float) -> None:
        """Append one tick (the current label is added)."""
        self._rows.extend((t_s, x_mm, y_mm, heading_deg, light_raw, sonar_cm, left_pct, right_pct,
                           steer_deg, speed_mm_s, self.label))

    def extra(self, name: str, value: float) -> None:
        """The value of an extra column for the row just appended (a column that misses
        rows is left out of the saved trace rather than misaligned)."""
        col = self._extra.get(name)
        if col is None:
            col = self._extra[name] = array("d")
        col.append(value)

    def set_label(self, text: str) -> None:
        """Label the following rows (e.g. ``"section first_straight"``; used for colouring)."""
        idx = self._label_index.get(text)
        if idx is None:
            idx = self._label_index[text] = len(self.labels)
            self.labels.append(text)
        self.label = idx

    def mark(self, t_s: float, kind: str, text: str, source: str = "") -> None:
        """Record an event (state change, detection, fall, gate…)."""
        self.events.append(Event(float(t_s), str(kind), str(text), str(source)))

    def __len__(self) -> int:
        return len(self._rows) // len(COLUMNS)

    # -- output ------------------------------------------------------------
    def columns(self) -> dict[str, np.ndarray]:
        import numpy as np

        data = np.frombuffer(self._rows, dtype=np.float64).reshape(-1, len(COLUMNS)) if len(self._rows) \
            else np.zeros((0, len(COLUMNS)))
        cols = {name: data[:, i].copy() for i, name in enumerate(COLUMNS)}
        for name, values in self._extra.items():
            if len(values) == len(data) and name not in cols:
                cols[name] = np.frombuffer(values, dtype=np.float64).copy()
        return cols

    def to_trace(self) -> "Trace":
        return Trace(self.columns(), list(self.events), list(self.labels), dict(self.meta))

    def save(self, path: str | Path) -> Path:
        """Write the trace to exactly ``path`` (an ``.npz`` archive whatever its name)."""
        return self.to_trace().save(path)


@dataclass
class Trace:
    """A loaded trace: ``columns[name]`` are numpy arrays of equal length."""

    columns: dict[str, np.ndarray]
    events: list[Event] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    meta: dict[str, Any] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def __len__(self) -> int:
        return len(self.columns["t_s"]) if "t_s" in self.columns else 0

    def label_names(self) -> list[str]:
        """The label of every row as text."""
        return [self.labels[int(i)] if 0 <= int(i) < len(self.labels) else "" for i in self.columns["label"]]

    def frame(self) -> Any:
        """The columns as a pandas DataFrame (pandas imported only here)."""
        import pandas as pd  # optional dependency

        return pd.DataFrame(self.columns)

    def save(self, path: str | Path) -> Path:
        """Write to exactly ``path``: ``sim --trace r.trace`` makes ``r.trace``, which is
        what ``plot r.trace`` then reads (no ``.npz`` is appended)."""
        import numpy as np

        p = Path(path)
        meta = {"format": "etrobo-dsl-trace", "version": FORMAT_VERSION, "meta": self.meta,
                "labels": self.labels,
                "events": [[e.t_s, e.kind, e.text, e.source] for e in self.events]}
        with atomic_output(p, "trace") as tmp:
            # a file object, not a name: numpy appends ".npz" to a name that lacks it
            with open(tmp, "wb") as fh:
                np.savez_compressed(fh, meta_json=np.array(json.dumps(meta)),
                                    **{k: np.asarray(v, dtype=np.float64) for k, v in self.columns.items()})
        return p


def load_trace(path: str | Path) -> Trace:
    """Read a trace written by :meth:`TraceRecorder.save`."""
    import numpy as np

    p = Path(path)
    if p.is_dir():
        raise UsageError(f"{p}: is a directory, not a trace file",
                         hint="trace files are written by 'etrobo-dsl sim --trace FILE'")
    problem = input_problem(p)
    if problem not in (None, "no such file"):  # a FIFO would hang np.load
        raise UsageError(f"{p}: cannot read the trace: {problem}",
                         hint="trace files are written by 'etrobo-dsl sim --trace FILE'")
    if problem is not None:
        old = p.with_name(p.name + ".npz")
        # earlier versions appended ".npz" to the name given to --trace
        hint = f"there is {str(old)!r}: pass that name" if p.suffix != ".npz" and old.is_file() \
            else "trace files are written by 'etrobo-dsl sim --trace FILE'"
        raise UsageError(f"trace file {str(p)!r} not found", hint=hint)
    try:
        with np.load(p, allow_pickle=False) as npz:
            meta = json.loads(str(npz["meta_json"]))
            cols = {k: npz[k] for k in npz.files if k != "meta_json"}
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, zlib.error) as exc:
        why = "no meta_json entry" if isinstance(exc, KeyError) else "not a readable .npz archive"
        raise UsageError(f"{p}: not an etrobo-dsl trace file ({why})",
                         hint="trace files are written by 'etrobo-dsl sim --trace FILE'") from None
    if not isinstance(meta, dict) or meta.get("format") != "etrobo-dsl-trace":
        raise UsageError(f"{p}: not an etrobo-dsl trace file (its meta_json is not a trace's)",
                         hint="trace files are written by 'etrobo-dsl sim --trace FILE'")
    missing = [c for c in COLUMNS if c not in cols]
    if missing:
        raise UsageError(f"{p}: trace lacks columns {', '.join(missing)}")
    _check_columns(p, cols)
    try:
        events = [Event(float(e[0]), str(e[1]), str(e[2]), str(e[3])) for e in meta.get("events", [])]
        return Trace(cols, events, list(meta.get("labels", [""])), dict(meta.get("meta", {})))
    except (TypeError, ValueError, IndexError):
        raise UsageError(f"{p}: damaged trace file (its events or labels cannot be read)",
                         hint="write it again with 'etrobo-dsl sim --trace FILE'") from None


def _check_columns(p: Path, cols: dict[str, np.ndarray]) -> None:
    """Every column (the extra ones too) one-dimensional, numeric and as long as ``t_s``; labels finite
    whole numbers. A hand-made or damaged trace is refused here with the column's name,
    not deep inside the plotting code (a ragged column, a 2-D one, one of strings)."""
    import numpy as np

    rows = None
    for name in (*COLUMNS, *(c for c in cols if c not in COLUMNS)):  # extra columns too
        a = cols[name]
        why = None
        if a.ndim != 1:
            why = f"is {a.ndim}-dimensional {a.shape}, not one value per row"
        elif a.dtype.kind not in "biuf":
            why = f"holds {a.dtype} values, not numbers"
        elif rows is not None and len(a) != rows:
            why = f"has {len(a)} rows, but t_s has {rows}"
        elif name == "label" and len(a) and not (np.isfinite(a).all() and (a == np.round(a)).all()):
            why = "holds values that are not whole numbers (label indexes)"
        if why is not None:
            raise UsageError(f"{p}: damaged trace file: column {name} {why}",
                             hint="write it again with 'etrobo-dsl sim --trace FILE'")
        rows = len(a) if rows is None else rows
