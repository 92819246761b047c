"""The drawn course images, kept on disk between runs.

Drawing a course's lines and markers and blurring them by the sensor spot is the
costly part of starting a simulator (about 0.1 s for ``oval``, 0.35 s for ``R`` on the
development machine), and it is pure: the same course geometry and spot always give
the same pixels. So the two images :mod:`etrobo_dsl.sim.raster` builds (unblurred and
blurred) are saved in the user's cache folder, ``$XDG_CACHE_HOME/etrobo-dsl/rasters/``
(``~/.cache/etrobo-dsl/rasters/``), the same folder convention the language layer uses
for its parser tables; ``ETROBO_DSL_NO_CACHE=1`` turns caching off.

Safety: the file name is a hash of everything the pixels depend on — the drawn
geometry (mat, line, marks, grey markers), the pixel size, the blur kernel, the
renderer's :data:`RENDERER_VERSION`, the source text of the drawing code and numpy's
version — so a changed course or renderer never reads an old image. Files are written
to a temporary name and renamed into place (trial workers may race to write the same
one), read with ``allow_pickle=False``, and anything unreadable or of the wrong shape
is ignored and drawn again.
"""

from __future__ import annotations

import hashlib
import os
import threading
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np

from etrobo_dsl.fileio import cache_dir as _user_cache_dir

#: bump when the drawing changes in a way the hashed source text would not show
RENDERER_VERSION = 1

#: the modules whose code decides the pixels (their text is part of the key)
_CODE = ("raster.py", "geometry.py")
_code_digest: str | None = None


def cache_dir() -> Path | None:
    """``$XDG_CACHE_HOME/etrobo-dsl/rasters`` (created), or ``None``: caching off or
    the folder cannot be written."""
    return _user_cache_dir("rasters")


def _code() -> str:
    """Digest of the drawing code's source (read once per process)."""
    global _code_digest
    if _code_digest is None:
        h = hashlib.sha256()
        here = Path(__file__).resolve().parent
        for name in _CODE:
            try:
                h.update((here / name).read_bytes())
            except OSError:  # no source beside the module (a frozen install): version only
                h.update(name.encode())
        _code_digest = h.hexdigest()
    return _code_digest


def key(parts: Any) -> str:
    """The cache key of an image: ``parts`` (plain numbers, strings and tuples, whose
    ``repr`` is exact) plus the renderer version, code and numpy version."""
    text = repr((RENDERER_VERSION, _code(), np.__version__, parts))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:32]


def load(name: str, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray] | None:
    """The cached (unblurred, blurred) images under key ``name``, or ``None`` when
    there is none, it cannot be read, or it is not two ``uint8`` images of ``shape``."""
    folder = cache_dir()
    if folder is None:
        return None
    path = folder / f"{name}.npz"
    try:
        with np.load(path, allow_pickle=False) as z:
            img, blurred = z["img"], z["blurred"]
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, zlib.error):
        return None  # absent or damaged: draw it again
    for a in (img, blurred):
        if a.dtype != np.uint8 or a.shape != shape:
            return None
    return img, blurred


def save(name: str, img: np.ndarray, blurred: np.ndarray) -> bool:
    """Store the images under key ``name`` (atomically); ``False`` if not stored."""
    folder = cache_dir()
    if folder is None:
        return False
    path = folder / f"{name}.npz"
    # a name of this writer's own: trial workers (processes or threads) may race here
    tmp = folder / f"{name}.{os.getpid()}-{threading.get_ident()}.tmp"
    try:
        with open(tmp, "wb") as fh:
            # compressed: a course image is ~10 MB raw but ~40 KB packed (mostly white)
            np.savez_compressed(fh, img=img, blurred=blurred)
        os.replace(tmp, path)
    except OSError:
        try:
            tmp.unlink()
        except OSError:
            pass
        return False
    return True
