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


def load_bytes(path: str | os.PathLike[str], fmt: int, key: str, limit: int) -> bytes | None:
    """The body of the cache file at ``path`` written with ``fmt`` and ``key``, as bytes,
    or ``None`` (absent, not a regular file, too large, damaged or foreign)."""
    raw = read_cache_bytes(path, limit)
    if raw is None:
        return None
    head, _, body = raw.partition(b"\n")
    try:
        if json.loads(head[:_HEADER_BYTES]) != _header(fmt, key, body):
            return None
    except (ValueError, RecursionError):  # not JSON (UnicodeDecodeError is a ValueError)
        return None
    return body


def load(path: str | os.PathLike[str], fmt: int, key: str, limit: int) -> Any | None:
    """:func:`load_bytes`, the body parsed as JSON (``None`` when it is not JSON)."""
    body = load_bytes(path, fmt, key, limit)
    if body is None:
        return None
    try:
        return json.loads(body)
    except (ValueError, RecursionError):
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


def save_bytes(path: str | os.PathLike[str], fmt: int, key: str, body: bytes) -> bool:
    """Write ``body`` under ``key`` to ``path`` (atomically); ``False`` if not written."""
    header = json.dumps(_header(fmt, key, body)).encode("utf-8")
    try:
        _clear(path)
        with atomic_output(os.fspath(path), "cache file") as tmp:
            with open(tmp, "wb") as fh:
                fh.write(header + b"\n" + body)
    except (UsageError, OSError):  # a read-only cache folder: the value is simply not kept
        return False
    return True


def save(path: str | os.PathLike[str], fmt: int, key: str, data: Any) -> bool:
    """Write ``data`` (JSON) under ``key`` to ``path`` (atomically); ``False`` if not written."""
    return save_bytes(path, fmt, key, json.dumps(data, separators=(",", ":")).encode("utf-8"))


def library_stamp(name: str) -> str:
    """A digest standing for the installed version of the library ``name`` (its
    ``version.py``, or its ``__init__`` file's path and size when it has none), found
    without importing it: part of the key of a value that library computed (numpy's
    random normals, its blur), so a warm run needs no import of it. Once per process."""
    stamp = _stamps.get(name)
    if stamp is None:
        stamp = _stamps[name] = _library_stamp(name)
    return stamp


_stamps: dict[str, str] = {}


def _library_stamp(name: str) -> str:
    import importlib.util

    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        spec = None
    if spec is None or spec.origin is None:
        return f"{name}: absent"
    folder = os.path.dirname(spec.origin)
    try:
        with open(os.path.join(folder, "version.py"), "rb") as fh:
            text = fh.read(1 << 16)
    except OSError:
        try:
            st = os.stat(spec.origin)
        except OSError:
            return f"{name}: unreadable"
        text = f"{spec.origin}\0{st.st_size}\0{st.st_mtime_ns}".encode()
    return hashlib.sha256(text).hexdigest()[:32]
