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
version file (:func:`etrobo_dsl.cachefile.library_stamp`: read, not imported) — so a changed course or renderer never reads an old image. Files are written
to a temporary name and renamed into place (trial workers may race to write the same
one). Nothing read back is trusted (:func:`load`): the file's size, its members, each
image's shape and type (from its header, before decompressing, so a member claiming
10^12 elements or a zip bomb costs nothing) and the SHA-256 of the pixels recorded
beside them are checked; anything else is drawn again and rewritten.

Reading needs no numpy (a warm ``sim`` run imports none): the images come back as the
``bytes`` of their pixels, row by row, each ``.npy`` header parsed here and accepted
only when it is exactly the one a C-ordered ``uint8`` image of the expected shape has.
Drawing and saving (a cold cache) use numpy.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import re
import threading
import zipfile
import zlib
from pathlib import Path
from typing import TYPE_CHECKING, Any

from etrobo_dsl.cachefile import library_stamp, load_bytes, save_bytes
from etrobo_dsl.fileio import cache_dir as _user_cache_dir
from etrobo_dsl.fileio import read_cache_bytes

if TYPE_CHECKING:
    import numpy as np

#: bump when the drawing changes in a way the hashed source text would not show
RENDERER_VERSION = 1
#: bump when the file's layout changes (2: the blurred image stored uncompressed)
LAYOUT = 2

#: the modules whose code decides the pixels (their text is part of the key)
_CODE = ("raster.py", "geometry.py")
_code_digest: str | None = None


def cache_dir() -> Path | None:
    """``$XDG_CACHE_HOME/etrobo-dsl/rasters`` (created), or ``None``: caching off or
    the folder cannot be read (a read-only one is read; saving into it fails quietly)."""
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
    ``repr`` is exact) plus the renderer version, the file layout, code and numpy version."""
    text = repr((RENDERER_VERSION, LAYOUT, _code(), library_stamp("numpy"), parts))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:32]


#: the members of a cache file: the two images and what the file says about itself
_MEMBERS = ("blurred.npy", "check.json", "img.npy")
#: room for an ``.npy`` header (numpy pads it to 64 or 128 bytes; 4 KB is generous)
_HEADER = 4096
#: a cache file larger than this is not read (R's is about 5 MB, the blurred image as it is)
MAX_FILE_BYTES = 64 << 20


def _check(name: str, shape: tuple[int, ...], z: zipfile.ZipFile) -> bytes:
    """The self-description a cache file carries: its key, the renderer, the shape, and
    each image member's size and CRC-32 (which zipfile checks against the pixels as it
    decompresses them), so pixels that are not the ones saved here are refused."""
    members = {i.filename: [i.file_size, i.CRC] for i in z.infolist() if i.filename.endswith(".npy")}
    return json.dumps({"renderer": RENDERER_VERSION, "key": name, "shape": list(shape),
                       "members": members}, sort_keys=True).encode("utf-8")


#: the one ``.npy`` header an image member may have: C-ordered ``uint8``, two dimensions
#: (numpy writes the keys in this order and pads with spaces to a multiple of 64 bytes)
_NPY_DICT = re.compile(rb"\{'descr': '\|u1', 'fortran_order': False, 'shape': \((\d{1,9}), (\d{1,9})\), \} *\n")


def _member(z: zipfile.ZipFile, member: str, shape: tuple[int, int]) -> bytes:
    """The pixels of one ``uint8`` image member, read only when its header says
    ``shape``; never more bytes are decompressed than that shape holds (a zip bomb
    stops there), and all of them are, so zipfile checks their CRC-32."""
    size = shape[0] * shape[1]
    info = z.getinfo(member)
    if not size <= info.file_size <= size + _HEADER:  # the archive's claim, before reading
        raise ValueError(f"{member}: {info.file_size} bytes, expected about {size}")
    with z.open(info) as fh:
        magic = fh.read(8)
        if magic not in (b"\x93NUMPY\x01\x00", b"\x93NUMPY\x02\x00"):
            raise ValueError(f"{member}: not an .npy image of format 1.0 or 2.0")
        length = int.from_bytes(fh.read(2 if magic[6] == 1 else 4), "little")
        header = fh.read(min(length, _HEADER))
        found = _NPY_DICT.fullmatch(header) if length <= _HEADER else None
        if found is None or (int(found[1]), int(found[2])) != shape:
            raise ValueError(f"{member}: not a C-ordered uint8 image of shape {shape}")
        data = fh.read(size)
        if len(data) != size or fh.read(1):  # exactly the pixels; EOF checks the CRC
            raise ValueError(f"{member}: not {size} bytes of pixels")
    return data


def load(name: str, shape: tuple[int, int], *, img: bool = True
         ) -> tuple[bytes | None, bytes] | None:
    """The cached (unblurred, blurred) images' pixels under key ``name`` (``bytes``, row
    by row: ``shape[0]`` rows of ``shape[1]``), or ``None`` (then they
    are drawn again) when there is none or it fails any check: a regular file of at most
    :data:`MAX_FILE_BYTES`, exactly the expected members, each ``uint8`` of ``shape``
    (read from its header before any pixel is decompressed, and never more bytes than
    that shape holds), and a record naming this key, renderer and shape with the CRC-32
    of the very pixels read. A cache is never trusted. With ``img=False`` the unblurred
    image is not decompressed (``None`` in its place): a course without barcodes never
    repaints it."""
    folder = cache_dir()
    if folder is None:
        return None
    raw = read_cache_bytes(folder / f"{name}.npz", MAX_FILE_BYTES)
    if raw is None:
        return None  # absent, not a regular file, unreadable or too large
    try:
        with zipfile.ZipFile(io.BytesIO(raw)) as z:
            if sorted(z.namelist()) != list(_MEMBERS) or z.getinfo("check.json").file_size > _HEADER:
                return None
            if z.read("check.json") != _check(name, shape, z):
                return None  # another key, renderer or shape, or not these pixels
            return (_member(z, "img.npy", shape) if img else None), _member(z, "blurred.npy", shape)
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, zlib.error,
            NotImplementedError, RuntimeError):
        return None  # damaged or foreign: draw it again


def _npy(image: np.ndarray) -> bytes:
    """``image`` as the bytes of an ``.npy`` file (``uint8``, C order)."""
    import numpy as np

    buf = io.BytesIO()
    np.lib.format.write_array(buf, np.ascontiguousarray(image, np.uint8), allow_pickle=False)
    return buf.getvalue()


def save(name: str, img: np.ndarray, blurred: np.ndarray) -> bool:
    """Store the images under key ``name`` (atomically); ``False`` if not stored."""
    folder = cache_dir()
    if folder is None:
        return False
    path = folder / f"{name}.npz"
    # a name of this writer's own: trial workers (processes or threads) may race here
    tmp = folder / f"{name}.{os.getpid()}-{threading.get_ident()}.tmp"
    try:
        with zipfile.ZipFile(tmp, "w") as z:
            # the blurred image, which every run reads, is stored as it is: inflating its
            # ~5 MB (R) cost more than reading them; the unblurred one, read only to
            # paint barcodes, packs to ~10 KB (mostly white)
            z.writestr("img.npy", _npy(img), compress_type=zipfile.ZIP_DEFLATED)
            z.writestr("blurred.npy", _npy(blurred), compress_type=zipfile.ZIP_STORED)
            z.writestr("check.json", _check(name, img.shape, z))  # the pixels' CRCs, known now
        os.replace(tmp, path)
    except OSError:  # a read-only cache folder: the image is simply not kept
        try:
            tmp.unlink()
        except OSError:
            pass
        return False
    return True


#: barcode patch files kept (one per layout seen; the oldest go first)
MAX_PATCH_FILES = 16
_PATCH_FORMAT = 1


def load_patches(name: str, shape: tuple[int, int]) -> list[tuple[int, int, int, int, bytes]] | None:
    """The barcode patches stored under key ``name`` for an image of ``shape``, or
    ``None``: a checked file (:mod:`etrobo_dsl.cachefile`: key, size, SHA-256) whose
    list of rectangles lies inside the image and accounts for every byte of pixels."""
    folder = cache_dir()
    if folder is None:
        return None
    body = load_bytes(folder / f"{name}.patch", _PATCH_FORMAT, name, MAX_FILE_BYTES)
    if body is None:
        return None
    head, _, pixels = body.partition(b"\n")
    try:
        rects = json.loads(head)
    except ValueError:
        return None
    if not isinstance(rects, list):
        return None
    out, at = [], 0
    for r in rects:
        if not (isinstance(r, list) and len(r) == 4 and all(type(v) is int and v >= 0 for v in r)):
            return None
        y0, x0, rows, cols = r
        if y0 + rows > shape[0] or x0 + cols > shape[1]:
            return None
        out.append((y0, x0, rows, cols, pixels[at:at + rows * cols]))
        at += rows * cols
    return out if at == len(pixels) else None


def save_patches(name: str, patches: list[tuple[int, int, int, int, bytes]]) -> bool:
    """Store the patches under ``name``; keep at most :data:`MAX_PATCH_FILES` such files
    (trials draw many layouts). ``False`` if not stored."""
    folder = cache_dir()
    if folder is None:
        return False
    head = json.dumps([list(p[:4]) for p in patches]).encode("utf-8")
    done = save_bytes(folder / f"{name}.patch", _PATCH_FORMAT, name,
                      head + b"\n" + b"".join(p[4] for p in patches))
    try:
        old = sorted(folder.glob("*.patch"), key=lambda f: f.stat().st_mtime_ns)
        for f in old[:-MAX_PATCH_FILES]:
            f.unlink()
    except OSError:  # raced with another writer's pruning, or a read-only folder
        pass
    return done
