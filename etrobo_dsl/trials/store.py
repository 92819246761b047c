"""Results files: one JSON record per line, appended as each trial finishes.

Every line is flushed when written, so Ctrl-C or a killed process loses at most the
trial that was running; the file is fsync'd when the run ends.  Reading tolerates a
damaged line (typically the half-written last line of a killed run): it is reported
with its line number and the other records are kept.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, Iterable, Mapping

from etrobo_dsl.errors import UsageError


@dataclass(frozen=True)
class BadLine:
    """A line of a results file that is not a record."""

    path: str
    line: int
    reason: str

    def __str__(self) -> str:
        return f"{self.path}:{self.line}: corrupt record skipped ({self.reason})"


@dataclass
class LoadedResults:
    """The records of a results file by trial key (the last record of a key wins)."""

    records: dict[str, dict[str, Any]] = field(default_factory=dict)
    bad_lines: list[BadLine] = field(default_factory=list)

    def done(self) -> set[str]:
        """Keys of the trials that ran; error records are tried again on resume."""
        return {k for k, r in self.records.items() if r.get("status") == "ok"}


def _json_reason(exc: json.JSONDecodeError) -> str:
    """``not JSON: Expecting value at column 1``.  Some of json's messages already end
    in "at" ("Unterminated string starting at"): the column then follows directly."""
    msg = exc.msg.rstrip()
    joiner = " " if msg.endswith(" at") else " at "
    return f"not JSON: {msg}{joiner}column {exc.colno}"


def load_results(path: str | Path) -> LoadedResults:
    """Read a results file; a missing file is an empty result."""
    loaded = LoadedResults()
    p = Path(path)
    if not p.exists():
        return loaded
    try:
        text = p.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise UsageError(f"cannot read results file {p}: {exc.strerror}") from None
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError as exc:
            loaded.bad_lines.append(BadLine(str(p), number, _json_reason(exc)))
            continue
        if not isinstance(record, dict) or not isinstance(record.get("key"), str):
            loaded.bad_lines.append(BadLine(str(p), number, "not a trial record (no 'key')"))
            continue
        loaded.records[record["key"]] = record
    return loaded


def check_results_path(path: str | Path) -> Path:
    """Refuse a results path that can never be a file: a directory, or a path below a
    plain file.  Missing folders are fine (the store creates them).  The CLI calls this
    before any trial, so a typo in ``--out`` costs no run."""
    p = Path(path)
    hint = f"give a file name, e.g. {p / 'results.jsonl'}" if p.is_dir() else \
        "choose a path whose folders are folders (missing ones are created)"
    if p.is_dir():
        # not "already exists; add --resume": resuming cannot turn a folder into a file
        raise UsageError(f"cannot write results file {p}: it is a directory", hint=hint)
    for parent in p.parents:
        if parent.exists():
            if not parent.is_dir():
                raise UsageError(f"cannot write results file {p}: {parent} is a file, not a folder",
                                 hint=hint)
            break
    return p


class ResultStore:
    """Appends records to a JSONL file.

    Without ``resume`` an existing non-empty file is refused rather than mixed with
    (or overwritten by) the new run."""

    def __init__(self, path: str | Path, *, resume: bool = False) -> None:
        self.path = check_results_path(path)
        if self.path.exists() and self.path.stat().st_size > 0 and not resume:
            raise UsageError(
                f"results file {self.path} already exists",
                hint="add --resume to continue it, or choose another --out",
            )
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file: IO[str] | None = open(self.path, "a+", encoding="utf-8")
        except OSError as exc:
            raise UsageError(f"cannot write results file {self.path}: {exc.strerror}") from None
        self._end_line()

    def _end_line(self) -> None:
        """A killed run may leave a half line: start the next record on its own line."""
        f = self._file
        if f is None:
            return
        with open(self.path, "rb") as raw:
            size = raw.seek(0, os.SEEK_END)
            if size == 0:
                return
            raw.seek(size - 1)
            last = raw.read(1)
        if last != b"\n":
            f.write("\n")
            f.flush()

    def append(self, record: Mapping[str, Any]) -> None:
        """Write one record as one line and flush it to the OS."""
        if self._file is None:
            raise ValueError("store is closed")
        self._file.write(json.dumps(record, separators=(",", ":"), allow_nan=True) + "\n")
        self._file.flush()

    def extend(self, records: Iterable[Mapping[str, Any]]) -> None:
        for record in records:
            self.append(record)

    def close(self) -> None:
        """Flush and fsync: the records survive a power cut after the run ends."""
        if self._file is None:
            return
        self._file.flush()
        try:
            os.fsync(self._file.fileno())
        except OSError:  # pragma: no cover - fsync unsupported (pipes, some filesystems)
            pass
        self._file.close()
        self._file = None

    def __enter__(self) -> "ResultStore":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
