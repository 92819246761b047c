"""Reading input files and writing output files safely.

Inputs: :func:`input_problem` says why a path is not a regular file one can read (a
FIFO, a device, a directory, a symlink loop...), and :func:`read_input_bytes` reads one
with a size cap, opened so that a FIFO swapped in after the check cannot hang the
command. Every command names a bad input the same way.

Outputs: every command that writes a file (``sim --trace``, ``plot -o``, ``schema -o``,
``trace -o``, ``convert -o``, ``fmt --write``) goes through :func:`atomic_output`:

- a regular file is replaced in one step (``os.replace``), keeping its mode and owner,
  so a failure or Ctrl-C leaves the old file (or none), never half of a new one;
- a symlink is followed: its target is rewritten, the link stays a link;
- a file with several hard links keeps its inode (every name sees the new content):
  the new content is first written completely to a temporary file, then copied over
  the old content in place. That last copy is not atomic;
- a device, a FIFO or ``/dev/stdout`` is written in place, never replaced by a file;
  ``-`` means standard output;
- the temporary file is anonymous while it is written (Linux ``O_TMPFILE``), so even
  ``kill -9`` leaves nothing behind; where that is not available it has a hidden name,
  removed on an error, Ctrl-C, SIGTERM or SIGHUP.

An unwritable path is a usage error (exit 2) naming the path, not a traceback.

This module depends on :mod:`etrobo_dsl.errors` only (no numpy): the light commands
(``trace``, ``schema``, ``fmt``, ``lint``) import it without pulling in the simulator's stack.
"""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
import signal
import stat
import sys
import tempfile
import threading
from pathlib import Path
from typing import Any, Iterator

from etrobo_dsl.errors import UsageError

__all__ = ["OutputError", "atomic_output", "cache_dir", "check_input", "check_output_path",
           "input_problem", "is_stream", "read_cache_bytes", "read_input_bytes", "refuse_same_file", "same_file",
           "write_text_atomic"]

_EXAMPLE_NAME = {"plot": "run.png", "trace": "run.npz", "schema": "schema.json", "matrix": "matrix.md",
                 "replay": "run.html"}

#: how every command describes a symlink loop
SYMLINK_LOOP = "symlink loop (too many levels of symbolic links)"

_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
          (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISSOCK, "a socket"))


class OutputError(UsageError, OSError):
    """An output file cannot be written: a usage error (exit 2, with a hint) that is also
    an :class:`OSError`, so code that already catches ``OSError`` around a save (a robot
    run reports the failure and still prints its result) keeps working."""


# -- inputs -----------------------------------------------------------------------

def _kind(mode: int) -> str | None:
    """``"a FIFO (named pipe)"`` etc. for a non-regular file mode, ``None`` for a file."""
    for test, name in _KINDS:
        if test(mode):
            return name
    return None if stat.S_ISREG(mode) else "not a regular file"


def _stat_problem(exc: OSError) -> str:
    if exc.errno == errno.ELOOP:
        return SYMLINK_LOOP
    if exc.errno in (errno.ENOENT, errno.ENOTDIR):
        return "no such file"
    return f"cannot read: {exc.strerror or exc}"


def input_problem(path: str | os.PathLike[str], missing: str = "no such file") -> str | None:
    """Why ``path`` cannot be read as a regular file, or ``None`` when it can be:
    ``missing`` (``"no such file"``), ``"it is a directory"``, ``"it is a FIFO (named
    pipe), not a regular file"``, ``"it is a character device, not a regular file"``,
    :data:`SYMLINK_LOOP`..."""
    try:
        mode = os.stat(path).st_mode
    except OSError as exc:
        problem = _stat_problem(exc)
        return missing if problem == "no such file" else problem
    kind = _kind(mode)
    if kind is None:
        return None
    return "it is a directory" if kind == "a directory" else f"it is {kind}, not a regular file"


def check_input(path: str | os.PathLike[str], hint: str | None = None) -> Path:
    """``path`` when it is a regular file; else :class:`UsageError` ``"PATH: <problem>"``."""
    problem = input_problem(path)
    if problem is not None:
        raise UsageError(f"{os.fspath(path)}: {problem}", hint=hint)
    return Path(path)


def read_input_bytes(path: str | os.PathLike[str], limit: int) -> bytes:
    """At most ``limit + 1`` bytes of the regular file ``path`` (so the caller can tell
    "too large"). Opened non-blocking and checked after opening: a FIFO or device put
    there after a check neither hangs nor floods memory. :class:`UsageError` otherwise."""
    p = os.fspath(path)
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except OSError as exc:
        raise UsageError(f"{p}: {input_problem(p) or _stat_problem(exc)}") from None
    with os.fdopen(fd, "rb") as fh:
        kind = _kind(os.fstat(fd).st_mode)
        if kind is not None:
            raise UsageError(f"{p}: {input_problem(p) or 'it is ' + kind}")
        chunks: list[bytes] = []
        total = 0
        try:  # in chunks: read(limit + 1) would allocate the whole limit up front
            while total <= limit:
                chunk = fh.read(min(1 << 20, limit + 1 - total))
                if not chunk:
                    break
                chunks.append(chunk)
                total += len(chunk)
            return b"".join(chunks)
        except OSError as exc:
            raise UsageError(f"{p}: cannot read: {exc.strerror or exc}") from None


def same_file(a: str | os.PathLike[str], b: str | os.PathLike[str]) -> bool:
    """``a`` and ``b`` are the same file (by identity: ``../d/v.etr`` is ``v.etr``)."""
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):
        return False


def refuse_same_file(output: str | os.PathLike[str] | None, *inputs: str | os.PathLike[str]) -> None:
    """:class:`UsageError` when ``output`` is one of the ``inputs`` (however it is
    spelled): writing it would destroy what is being read."""
    if output is None or os.fspath(output) == "-":
        return
    for given in inputs:
        if same_file(output, given):
            raise UsageError(f"{os.fspath(output)}: refusing to overwrite the input file {os.fspath(given)}",
                             hint="choose another output path")


# -- outputs ----------------------------------------------------------------------

#: names of this process's own open files (``/dev/stdout`` even when redirected to a file)
_OWN_FDS = ("/dev/stdout", "/dev/stderr", "/dev/fd/", "/proc/self/fd/")


def is_stream(path: str | os.PathLike[str]) -> bool:
    """``-``, ``/dev/stdout`` and its kin, or an existing target that is not a regular
    file (a device, a FIFO): written in place, never replaced."""
    name = os.fspath(path)
    if name == "-" or name.startswith(_OWN_FDS) and os.path.exists(name):
        return True
    try:
        return not stat.S_ISREG(os.stat(path).st_mode) and not os.path.isdir(path)
    except OSError:
        return False


def check_output_path(path: str | Path, what: str) -> Path:
    """Refuse, before any work, an output path whose folder is missing or that is a folder.

    ``sim --trace``/``--plot`` and ``run --trace`` call it before simulating or
    connecting, so a typo in the path costs no run. Whatever this cannot see (a
    read-only file system) fails in :func:`atomic_output` with the same kind of message.
    """
    p = Path(path)
    if is_stream(p):
        return p
    try:
        os.stat(p)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise OutputError(f"{p}: cannot write the {what}: {SYMLINK_LOOP}",
                              hint="remove the link or choose another path") from None
    real = Path(os.path.realpath(p)) if p.is_symlink() else p
    if real.is_dir():
        example = p / _EXAMPLE_NAME.get(what, "out" + (p.suffix or ".txt"))
        raise OutputError(f"{p}: cannot write the {what}: it is a directory",
                          hint=f"give a file name for the {what}, e.g. {example}")
    parent = real.parent
    if not parent.is_dir():
        why = "is a file, not a folder" if parent.exists() else "does not exist"
        raise OutputError(f"{p}: cannot write the {what}: the folder {parent} {why}",
                          hint="create the folder first, or choose another path")
    return p


def _mode_for(target: Path) -> int:
    """The mode the new file gets: the old file's (``fmt --write`` keeps an executable
    or read-only-for-others file as it was), else what ``open()`` would give."""
    try:
        return os.stat(target).st_mode & 0o7777
    except OSError:
        umask = os.umask(0)  # read the umask: there is no call that only reads it
        os.umask(umask)
        return 0o666 & ~umask


class _Temp:
    """A temporary file in ``folder``: anonymous (``O_TMPFILE``) where the system can,
    else a hidden name beside the target. ``name`` is what the writer opens."""

    def __init__(self, folder: Path, target: Path, mode: int) -> None:
        self.folder = folder
        self.linked: str | None = None  # the anonymous file's name while it is renamed
        self.fd: int | None = None
        flag = getattr(os, "O_TMPFILE", 0)
        if flag and os.path.isdir("/proc/self/fd"):
            with contextlib.suppress(OSError):
                self.fd = os.open(folder, flag | os.O_RDWR, mode)
        if self.fd is not None:
            self.name = f"/proc/self/fd/{self.fd}"
        else:
            fd, self.name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=f".tmp{target.suffix}",
                                             dir=folder)
            self.fd = fd
        with contextlib.suppress(OSError):
            os.fchmod(self.fd, mode)  # mkstemp makes the file 0600

    @property
    def anonymous(self) -> bool:
        return self.name.startswith("/proc/self/fd/")

    def keep_owner(self, st: os.stat_result | None) -> None:
        if st is not None and self.fd is not None:
            with contextlib.suppress(OSError):  # only root (or the owner, for the group) may
                os.fchown(self.fd, st.st_uid, st.st_gid)

    def rename_onto(self, real: Path) -> None:
        """Put the finished file at ``real`` in one step."""
        if self.anonymous:
            # give the anonymous file a name, then rename it over the target
            fd, named = tempfile.mkstemp(prefix=f".{real.name}.", suffix=".tmp", dir=self.folder)
            os.close(fd)
            os.unlink(named)
            # a directory fd makes os.link call linkat(AT_SYMLINK_FOLLOW): plain link()
            # would link the /proc symlink itself
            dir_fd = os.open(self.folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
            try:
                os.link(self.name, os.path.basename(named), dst_dir_fd=dir_fd, follow_symlinks=True)
            finally:
                os.close(dir_fd)
            self.linked = named
            os.replace(named, real)
        else:
            os.replace(self.name, real)
        self.linked = None

    def copy_into(self, dest: str) -> None:
        """Copy the finished content into ``dest`` in place (its inode stays)."""
        with open(self.name, "rb") as src:
            if dest == "-":
                sys.stdout.flush()
                out = getattr(sys.stdout, "buffer", None)
                if out is None:
                    sys.stdout.write(src.read().decode("utf-8", "replace"))
                else:
                    shutil.copyfileobj(src, out)
                    out.flush()
                return
            fd = os.open(dest, os.O_WRONLY | getattr(os, "O_NOCTTY", 0))
            with os.fdopen(fd, "wb") as out_fh:
                shutil.copyfileobj(src, out_fh)
                out_fh.flush()
                if stat.S_ISREG(os.fstat(fd).st_mode):
                    out_fh.truncate()
                    os.fsync(fd)

    def close(self) -> None:
        if self.fd is not None:
            with contextlib.suppress(OSError):
                os.close(self.fd)
            self.fd = None
        for leftover in (self.linked, None if self.anonymous else self.name):
            if leftover:
                with contextlib.suppress(OSError):
                    os.unlink(leftover)


@contextlib.contextmanager
def _signals_end_cleanly() -> Iterator[None]:
    """While a named temporary file exists, SIGTERM and SIGHUP raise :class:`SystemExit`
    (so the ``finally`` that removes it runs) instead of killing the process outright."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old: dict[int, Any] = {}

    def stop(signum: int, _frame: Any) -> None:
        raise SystemExit(128 + signum)

    for sig in (getattr(signal, "SIGTERM", None), getattr(signal, "SIGHUP", None)):
        if sig is not None and signal.getsignal(sig) == signal.SIG_DFL:
            old[sig] = signal.signal(sig, stop)
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)


def _fail(p: Path, what: str, exc: OSError) -> OutputError:
    why = SYMLINK_LOOP if exc.errno == errno.ELOOP else exc.strerror or exc
    return OutputError(f"{p}: cannot write the {what}: {why}",
                       hint="choose a path in a folder you can write to")


@contextlib.contextmanager
def atomic_output(path: str | Path, what: str) -> Iterator[str]:
    """Yield a temporary file name to write; on success it becomes ``path`` (see the
    module docstring for symlinks, hard links, devices and ``-``).

    A failure or Ctrl-C while writing removes the temporary file, so ``path`` is
    either the old file (or absent) or the complete new one, never half-written.
    The name yielded may lack ``path``'s suffix: writers pass the format explicitly.
    An :class:`OSError` becomes an :class:`OutputError` naming the path (exit 2).
    """
    p = check_output_path(path, what)
    in_place = is_stream(p)
    real = p if in_place else Path(os.path.realpath(p))
    try:
        st: os.stat_result | None = os.stat(real)
    except OSError:
        st = None
    hard_linked = st is not None and not in_place and st.st_nlink > 1
    folder = Path(tempfile.gettempdir()) if in_place else real.parent
    try:
        tmp = _Temp(folder, real, _mode_for(real) if not in_place else 0o600)
    except OSError as exc:
        raise _fail(p, what, exc) from None
    try:
        with _signals_end_cleanly():
            if not in_place:
                tmp.keep_owner(st)
            yield tmp.name
            if in_place or hard_linked:
                tmp.copy_into(os.fspath(p) if in_place else os.fspath(real))
            else:
                tmp.rename_onto(real)
    except (OutputError, BrokenPipeError):  # a closed pipe (`| head`) ends quietly, as for print
        raise
    except OSError as exc:
        raise _fail(p, what, exc) from None
    finally:
        tmp.close()


def write_text_atomic(path: str | Path, text: str, what: str = "output") -> Path:
    """Write ``text`` (UTF-8, ``\\n`` line ends) to ``path`` through :func:`atomic_output`."""
    p = Path(path)
    with atomic_output(p, what) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
    return p


def cache_dir(*sub: str) -> Path | None:
    """The user's etrobo-dsl cache folder, ``$XDG_CACHE_HOME/etrobo-dsl[/sub...]``
    (``~/.cache/etrobo-dsl`` by default, and when ``XDG_CACHE_HOME`` is not an absolute
    path, as the XDG Base Directory specification says), created private to the user;
    ``None`` when ``ETROBO_DSL_NO_CACHE`` is set or the folder cannot be read.

    A folder that can be read but not written (a read-only home, a shared image) is
    still returned: its files are used, and saving into it fails quietly.
    Whatever is read back from it is validated by the reader (it is a cache: a damaged
    or foreign file is rebuilt, never trusted).

    The language layer keeps its parser tables here and the simulator its course
    images (``cache_dir("rasters")``): one convention, in a module both layers may import.
    """
    if os.environ.get("ETROBO_DSL_NO_CACHE"):
        return None
    base = os.environ.get("XDG_CACHE_HOME", "")
    if not os.path.isabs(base):
        base = os.path.join(os.path.expanduser("~"), ".cache")
    folder = Path(base, "etrobo-dsl", *sub)
    with contextlib.suppress(OSError):
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
    return folder if folder.is_dir() and os.access(folder, os.R_OK | os.X_OK) else None


def read_cache_bytes(path: str | os.PathLike[str], limit: int) -> bytes | None:
    """The bytes of a cache file, or ``None`` when it is absent, not a regular file
    (a FIFO there cannot hang the command), unreadable or larger than ``limit``."""
    try:
        data = read_input_bytes(path, limit)
    except UsageError:
        return None
    return data if len(data) <= limit else None
