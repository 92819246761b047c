"""The simulator's table of Gaussian noise: :data:`~etrobo_dsl.sim.physics.NOISE_N`
standard normal draws of numpy's default generator seeded per run, the same numbers
for the same seed on every machine with the same numpy.

Drawing them needs numpy, whose import is most of a ``sim`` process's set-up when
everything else comes from the caches. So the tables of the first :data:`KEPT_SEEDS`
seeds (``sim`` runs seed 0 unless told otherwise) are kept in the user's cache folder,
``$XDG_CACHE_HOME/etrobo-dsl/noise/``, as the float64 values themselves in a checked
file (:mod:`etrobo_dsl.cachefile`: key, size and SHA-256 of the values, compared on
every read); a run with such a seed then imports no numpy. Other seeds (trials draw
thousands) are drawn each time and not stored, so the folder holds at most
``KEPT_SEEDS`` files of 512 KB. The key covers the seed, the table's length, how it is
drawn (:data:`RECIPE`) and the installed numpy's version file, so a new numpy draws
(and stores) them again. ``ETROBO_DSL_NO_CACHE=1`` turns the folder off.
"""

from __future__ import annotations

import contextlib
import hashlib
import sys
from array import array
from pathlib import Path

from etrobo_dsl.cachefile import library_stamp, load_bytes, save_bytes
from etrobo_dsl.fileio import cache_dir

#: bump when the drawing below changes
RECIPE = 1
#: seeds 0 .. KEPT_SEEDS - 1 have their table kept on disk
KEPT_SEEDS = 8
_FORMAT = 1
#: tables kept in this process (trials run many seeds in one worker: a few are enough)
_MEMORY: dict[tuple[int, int], list[float]] = {}


def draw(seed: int, n: int) -> list[float]:
    """``n`` standard normal draws of numpy's default generator seeded from ``seed``."""
    import numpy as np

    return np.random.default_rng(seed * 7919 + 1).standard_normal(n).tolist()  # type: ignore[no-any-return]


def _key(seed: int, n: int) -> str:
    text = repr(("noise", RECIPE, seed, n, sys.byteorder, library_stamp("numpy")))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:32]


def table(seed: int, n: int) -> list[float]:
    """The noise table of ``seed`` (a list of ``n`` floats; callers only read it): from
    this process's memory, the cache folder (seeds below :data:`KEPT_SEEDS`), or drawn."""
    hit = _MEMORY.get((seed, n))
    if hit is not None:
        return hit
    folder = cache_dir("noise") if 0 <= seed < KEPT_SEEDS else None
    values = _read(folder, seed, n) if folder is not None else None
    if values is None:
        values = draw(seed, n)
        if folder is not None:
            _write(folder, seed, n, values)
    if len(_MEMORY) >= 4:
        _MEMORY.pop(next(iter(_MEMORY)))
    _MEMORY[(seed, n)] = values
    return values


def _path(folder: Path, seed: int, n: int) -> tuple[Path, str]:
    key = _key(seed, n)
    return folder / f"seed{seed}-{key}.bin", key


def _read(folder: Path, seed: int, n: int) -> list[float] | None:
    """The stored table, or ``None`` (absent, damaged, foreign, another length)."""
    path, key = _path(folder, seed, n)
    body = load_bytes(path, _FORMAT, key, 8 * n + 4096)
    if body is None or len(body) != 8 * n:
        return None
    stored = array("d")
    stored.frombytes(body)
    return stored.tolist()


def _write(folder: Path, seed: int, n: int, values: list[float]) -> None:
    """Store the table (quietly not in a folder that cannot be written), replacing this
    seed's tables of another numpy or length."""
    path, key = _path(folder, seed, n)
    with contextlib.suppress(OSError):
        for old in folder.glob(f"seed{seed}-*.bin"):
            if old != path:
                old.unlink()
    save_bytes(path, _FORMAT, key, array("d", values).tobytes())
