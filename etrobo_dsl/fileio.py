"""Writing output files safely: checked before the work, replaced in one step after it.

Every command that writes a file (``sim --trace``, ``plot -o``, ``schema -o``,
``trace -o``, ``convert -o``, ``fmt --write``) goes through :func:`atomic_output`, so
a failure or Ctrl-C leaves the old file (or none), never half of a new one, and an
unwritable path is a usage error (exit 2) naming the path, not a traceback.

This module depends on :mod:`etrobo_dsl.errors` only (no numpy): the light commands
(``trace``, ``schema``, ``fmt``) import it without pulling in the simulator's stack.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path
from typing import Iterator

from etrobo_dsl.errors import UsageError

__all__ = ["OutputError", "atomic_output", "cache_dir", "check_output_path", "write_text_atomic"]

_EXAMPLE_NAME = {"plot": "run.png", "trace": "run.npz", "schema": "schema.json", "matrix": "matrix.md",
                 "replay": "run.html"}


class OutputError(UsageError, OSError):
    """An output file cannot be written: a usage error (exit 2, with a hint) that is also
    an :class:`OSError`, so code that already catches ``OSError`` around a save (a robot
    run reports the failure and still prints its result) keeps working."""


def check_output_path(path: str | Path, what: str) -> Path:
    """Refuse, before any work, an output path whose folder is missing or that is a folder.

    ``sim --trace``/``--plot`` and ``run --trace`` call it before simulating or
    connecting, so a typo in the path costs no run. Whatever this cannot see (a
    read-only file system) fails in :func:`atomic_output` with the same kind of message.
    """
    p = Path(path)
    if p.is_dir():
        example = p / _EXAMPLE_NAME.get(what, "out" + (p.suffix or ".txt"))
        raise OutputError(f"{p}: cannot write the {what}: it is a directory",
                          hint=f"give a file name for the {what}, e.g. {example}")
    parent = p.parent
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


@contextlib.contextmanager
def atomic_output(path: str | Path, what: str) -> Iterator[str]:
    """Yield a temporary file name beside ``path``; on success it replaces ``path``.

    A failure or Ctrl-C while writing removes the temporary file, so ``path`` is
    either the old file (or absent) or the complete new one, never half-written.
    The temporary name keeps ``path``'s suffix (matplotlib picks the format from it).
    An :class:`OSError` becomes an :class:`OutputError` naming the path (exit 2).
    """
    p = check_output_path(path, what)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=f".tmp{p.suffix}", dir=p.parent)
    except OSError as exc:
        raise OutputError(f"{p}: cannot write the {what}: {exc.strerror or exc}",
                          hint="choose a path in a folder you can write to") from None
    os.close(fd)
    try:
        os.chmod(tmp, _mode_for(p))  # mkstemp makes the file 0600
        yield tmp
        os.replace(tmp, p)
    except OutputError:
        raise
    except OSError as exc:
        raise OutputError(f"{p}: cannot write the {what}: {exc.strerror or exc}",
                          hint="choose a path in a folder you can write to") from None
    finally:
        with contextlib.suppress(OSError):
            os.unlink(tmp)


def write_text_atomic(path: str | Path, text: str, what: str = "output") -> Path:
    """Write ``text`` (UTF-8, ``\\n`` line ends) to ``path`` through :func:`atomic_output`."""
    p = Path(path)
    with atomic_output(p, what) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
    return p


def cache_dir(*sub: str) -> Path | None:
    """The user's etrobo-dsl cache folder, ``$XDG_CACHE_HOME/etrobo-dsl[/sub...]``
    (``~/.cache/etrobo-dsl`` by default), created private to the user; ``None`` when
    ``ETROBO_DSL_NO_CACHE`` is set or the folder cannot be written (then nothing is cached).

    The language layer keeps its parser tables here and the simulator its course
    images (``cache_dir("rasters")``): one convention, in a module both layers may import.
    """
    if os.environ.get("ETROBO_DSL_NO_CACHE"):
        return None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    folder = Path(base, "etrobo-dsl", *sub)
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
    except OSError:
        return None
    return folder if os.access(folder, os.W_OK) else None
