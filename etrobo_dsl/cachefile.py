"""One checked JSON file in the user's cache folder: what the parser tables and the
lint result cache are kept in.

A file is a header line and a body::

    {"format": 2, "key": "9f2c...", "size": 81234, "sha256": "..."}
    {...the body, JSON...}

:func:`load` returns the body only when the file is a regular file of at most
``limit`` bytes, its header is exactly the one this format, this key and this body
would have (so a truncated, edited or foreign file, or one of another format
version, is refused), and the body parses as JSON; the caller then checks the body's
own shape. A cache is never trusted: on ``None`` the caller computes the value again
and :func:`save` rewrites the file. :func:`save` writes through
:func:`etrobo_dsl.fileio.atomic_output` (never half a file, even when processes race)
(never through a symlink, a FIFO or a hard link found at its name: that is
removed first) and fails quietly in a folder that cannot be written.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
from typing import Any

from etrobo_dsl.errors import UsageError
from etrobo_dsl.fileio import atomic_output, read_cache_bytes

_package_digest: str | None = None


def package_digest() -> str:
    """Path, size and modification time of every file of the installed package (code,
    compiled modules, grammar, shipped data), hashed: part of the key of a cached value
    the package's code computed. Computed once per process (about 260 files)."""
    global _package_digest
    if _package_digest is None:
        root = os.path.dirname(os.path.abspath(__file__))
        h = hashlib.sha256()
        folders = [root]
        while folders:
            folder = folders.pop()
            with os.scandir(folder) as it:
                entries = sorted(it, key=lambda e: e.name)
            for e in entries:
                if e.is_dir(follow_symlinks=False):
                    if e.name != "__pycache__":
                        folders.append(e.path)
                    continue
                st = e.stat()
                h.update(f"{os.path.relpath(e.path, root)}\0{st.st_size}\0{st.st_mtime_ns}\n".encode())
        _package_digest = h.hexdigest()
    return _package_digest


#: the header line is read only this far
_HEADER_BYTES = 1024


def _header(fmt: int, key: str, body: bytes) -> dict[str, Any]:
    return {"format": fmt, "key": key, "size": len(body), "sha256": hashlib.sha256(body).hexdigest()}


def load(path: str | os.PathLike[str], fmt: int, key: str, limit: int) -> Any | None:
    """The body of the cache file at ``path`` written with ``fmt`` and ``key``, or
    ``None`` (absent, not a regular file, too large, damaged or foreign)."""
    raw = read_cache_bytes(path, limit)
    if raw is None:
        return None
    head, _, body = raw.partition(b"\n")
    try:
        if json.loads(head[:_HEADER_BYTES]) != _header(fmt, key, body):
            return None
        return json.loads(body)
    except (ValueError, RecursionError):  # not JSON (UnicodeDecodeError is a ValueError)
        return None


def _clear(path: str | os.PathLike[str]) -> None:
    """Remove whatever is at ``path`` unless it is a plain file: a cache entry is
    replaced, never written through (a symlink's target, a FIFO, another hard link's
    name would be written otherwise)."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return
    if not stat.S_ISREG(st.st_mode) or st.st_nlink > 1:
        os.unlink(path)  # a folder there raises: then nothing is written


def save(path: str | os.PathLike[str], fmt: int, key: str, data: Any) -> bool:
    """Write ``data`` under ``key`` to ``path`` (atomically); ``False`` if not written."""
    body = json.dumps(data, separators=(",", ":")).encode("utf-8")
    header = json.dumps(_header(fmt, key, body)).encode("utf-8")
    try:
        _clear(path)
        with atomic_output(os.fspath(path), "cache file") as tmp:
            with open(tmp, "wb") as fh:
                fh.write(header + b"\n" + body)
    except (UsageError, OSError):  # a read-only cache folder: the value is simply not kept
        return False
    return True
