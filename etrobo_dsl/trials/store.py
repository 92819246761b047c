"""Results files: one JSON record per line, appended as each trial finishes.

Every line is flushed when written, so Ctrl-C or a killed process loses at most the
trial that was running; the file is fsync'd when the run ends.  Reading tolerates a
damaged line (typically the half-written last line of a killed run): it is reported
with its line number and the other records are kept.
"""

from __future__ import annotations

import contextlib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, Callable, Iterable, Iterator, Mapping

from etrobo_dsl.errors import UsageError

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: results files are not locked
    fcntl = None  # type: ignore[assignment]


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


_JSON_KINDS = {bool: "true/false", int: "an integer", float: "a number", str: "a string",
               list: "a list", dict: "an object"}


def _kind(value: Any) -> str:
    return "null" if value is None else _JSON_KINDS.get(type(value), type(value).__name__)


def _is_number(value: Any) -> bool:
    return value is None or (isinstance(value, (int, float)) and not isinstance(value, bool))


#: field -> (check, what it must be): the fields the summaries and sweeps read
_RECORD_FIELDS: dict[str, tuple[Callable[[Any], bool], str]] = {
    "trial": (lambda v: isinstance(v, int) and not isinstance(v, bool), "a whole number"),
    "status": (lambda v: v in ("ok", "error"), "'ok' or 'error'"),
    "overrides": (lambda v: isinstance(v, dict) and all(isinstance(x, str) for x in v.values()),
                  "an object of strings"),
    "completed": (lambda v: v is None or isinstance(v, bool), "true or false"),
    "failure": (lambda v: v is None or isinstance(v, dict), "an object"),
    "error": (lambda v: isinstance(v, dict) and isinstance(v.get("type"), str)
              and isinstance(v.get("message"), str), "an object with a type and a message"),
    "sections": (lambda v: isinstance(v, list), "a list"),
    **{name: (_is_number, "a number") for name in ("result_time_s", "run_time_s", "bonus_s")},
}
_SECTION_FIELDS: dict[str, tuple[Callable[[Any], bool], str]] = {
    "name": (lambda v: isinstance(v, str), "a string"),
    "kind": (lambda v: isinstance(v, str), "a string"),
    **{name: (lambda v: v is None or isinstance(v, bool), "true or false")
       for name in ("cleared", "budget_met")},
    **{name: (_is_number, "a number") for name in ("time_s", "checkpoint_s", "budget_s")},
}


def _field_problem(obj: Mapping[str, Any], fields: Mapping[str, tuple[Callable[[Any], bool], str]],
                   where: str) -> str | None:
    for name, (ok, what) in fields.items():
        if name in obj and not ok(obj[name]):
            return f"{where}'{name}' is {_kind(obj[name])}, expected {what}"
    return None


def record_problem(record: Any) -> str | None:
    """Why a line's JSON value is not a trial record the summaries can read (a field of
    the wrong type, say ``"trial": "x"``), or None: a results file edited by hand, or
    written by something else, is reported line by line, not an internal error."""
    if not isinstance(record, dict) or not isinstance(record.get("key"), str):
        return "not a trial record (no 'key')"
    problem = _field_problem(record, _RECORD_FIELDS, "")
    if problem is None and record.get("status") == "error" and "error" not in record:
        problem = "an error record without its 'error'"
    for index, section in enumerate(record.get("sections") or ()):
        if problem is not None:
            break
        problem = (f"sections[{index}] is {_kind(section)}, expected an object"
                   if not isinstance(section, dict)
                   else _field_problem(section, _SECTION_FIELDS, f"sections[{index}]: "))
    return None if problem is None else f"not a trial record: {problem}"


def iter_results(path: str | Path) -> Iterator[tuple[int, dict[str, Any] | BadLine]]:
    """Each line of a results file, read one at a time: ``(line number, record)``, or
    ``(line number, BadLine)`` for a line that is not a record; nothing for a missing
    file."""
    p = Path(path)
    if not p.exists():
        return
    try:
        fh = open(p, encoding="utf-8", errors="replace", newline=None)
    except OSError as exc:
        raise UsageError(f"cannot read results file {p}: {exc.strerror}") from None
    with fh:
        number = 0
        while True:
            try:
                line = fh.readline()
            except OSError as exc:
                raise UsageError(f"cannot read results file {p}: {exc.strerror}") from None
            if not line:
                return
            number += 1
            line = line.rstrip("\n")
            if not line.strip():
                continue
            try:
                record = json.loads(line)
            except json.JSONDecodeError as exc:
                yield number, BadLine(str(p), number, _json_reason(exc))
                continue
            problem = record_problem(record)
            yield number, (record if problem is None else BadLine(str(p), number, problem))


def load_results(path: str | Path) -> LoadedResults:
    """Read a results file; a missing file is an empty result."""
    loaded = LoadedResults()
    for _number, item in iter_results(path):
        if isinstance(item, BadLine):
            loaded.bad_lines.append(item)
        else:
            loaded.records[item["key"]] = item
    return loaded


def check_results_path(path: str | Path) -> Path:
    """Refuse a results path that can never be a file: a directory, or a path below a
    plain file; and one another run is writing.  Missing folders are fine (the store
    creates them).  The CLI calls this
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
    check_not_in_use(p)
    return p


class ResultsWriteError(UsageError):
    """The results file stopped taking records in the middle of a run (a full disk, a
    quota, an I/O error): the run ends; the records before are kept, whole."""


class ResultsInUse(UsageError):
    """Another run (another process) is writing the results file."""


def _in_use(path: Path) -> ResultsInUse:
    return ResultsInUse(f"results file {path} is in use by another run",
                        hint="wait for that run to end (then --resume it to add trials), "
                             "or choose another --out")


def _lock(fd: int) -> bool:
    """An exclusive lock on the open file, held until it is closed (the kernel drops it
    when the process dies, however it dies); False if another open file holds one.
    Where there is no ``flock`` (Windows) or the file system has no locks, runs are
    not kept apart."""
    if fcntl is None:  # pragma: no cover - not POSIX
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    except OSError:  # pragma: no cover - ENOLCK, EINVAL: a file system without locks
        pass
    return True


def check_not_in_use(path: str | Path) -> None:
    """Refuse, before any trial, a results file another run is writing (the store
    takes the lock for good when it opens the file; this is the early look)."""
    p = Path(path)
    try:
        fd = os.open(p, os.O_RDONLY | os.O_NONBLOCK)
    except OSError:
        return  # missing (nobody writes it) or unreadable (the store says so)
    try:
        if not _lock(fd):
            raise _in_use(p)
    finally:
        os.close(fd)  # and the probe's lock with it


def _open_for_append(path: Path) -> IO[bytes]:
    """The results file, opened to append unbuffered bytes (each record is one write)."""
    return open(path, "ab", buffering=0)


class ResultStore:
    """Appends records to a JSONL file, which it holds locked while open.

    Without ``resume`` an existing non-empty file is refused rather than mixed with
    (or overwritten by) the new run; a file another run holds open is refused
    (:class:`ResultsInUse`), so two runs never mix or repeat each other's trials.
    A record that cannot be written (disk full) is taken back whole and the store
    raises :class:`ResultsWriteError`: the file then ends with the last whole record,
    and ``--resume`` continues it."""

    def __init__(self, path: str | Path, *, resume: bool = False) -> None:
        self.path = check_results_path(path)
        if self.path.exists() and self.path.stat().st_size > 0 and not resume:
            raise UsageError(
                f"results file {self.path} already exists",
                hint="add --resume to continue it, or choose another --out",
            )
        #: records this store wrote
        self.written = 0
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file: IO[bytes] | None = _open_for_append(self.path)
        except OSError as exc:
            raise UsageError(f"cannot write results file {self.path}: {exc.strerror}") from None
        if not _lock(self._file.fileno()):
            self._file.close()
            self._file = None
            raise _in_use(self.path)
        self._good = self._size()
        try:
            self._end_line()
        except BaseException:
            self.close()
            raise

    def _size(self) -> int:
        assert self._file is not None
        return os.fstat(self._file.fileno()).st_size

    def _end_line(self) -> None:
        """A killed run may leave a half line: start the next record on its own line."""
        with open(self.path, "rb") as raw:
            size = raw.seek(0, os.SEEK_END)
            if size == 0:
                return
            raw.seek(size - 1)
            last = raw.read(1)
        if last != b"\n":
            self._write(b"\n")

    def _write(self, data: bytes) -> None:
        """Write all of ``data`` at the end of the file, or none of it: on a failure
        (or Ctrl-C between two partial writes) the file is cut back to where it was."""
        f = self._file
        if f is None:
            raise ValueError("store is closed")
        view = memoryview(data)
        try:
            while view:
                view = view[f.write(view) or 0:]
        except BaseException as exc:
            with contextlib.suppress(OSError):  # a device (/dev/full) cannot be cut
                os.ftruncate(f.fileno(), self._good)
            if not isinstance(exc, OSError):
                raise
            kept = f"{self.written} records of this run were written" if self.written else \
                "no record of this run was written"
            raise ResultsWriteError(
                f"cannot write results file {self.path}: {exc.strerror or exc}; "
                f"the run stopped ({kept}; the file ends with its last whole record)",
                hint="free some space (or choose another --out), then run the same command "
                     "with --resume to finish") from None
        self._good += len(data)

    def append(self, record: Mapping[str, Any]) -> None:
        """Write one record as one line (one write: it is in the OS when this returns)."""
        self._write((json.dumps(record, separators=(",", ":"), allow_nan=True) + "\n").encode("utf-8"))
        self.written += 1

    def extend(self, records: Iterable[Mapping[str, Any]]) -> None:
        for record in records:
            self.append(record)

    def close(self) -> None:
        """fsync and close (which drops the lock): the records survive a power cut
        after the run ends."""
        if self._file is None:
            return
        try:
            os.fsync(self._file.fileno())
        except OSError:  # pragma: no cover - fsync unsupported (pipes, devices, some filesystems)
            pass
        self._file.close()
        self._file = None

    def __enter__(self) -> "ResultStore":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
