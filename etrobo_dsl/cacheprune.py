"""Keep a cache folder bounded: after a write, remove its least recently used entries.

An entry's last use is the later of its access and modification times: the
modification time is its write, and the access time moves on a read (with the usual
``relatime`` mount option at least once a day, and on the first read after a write).
Entries are removed oldest first until at most ``max_entries`` remain and they take at
most ``max_bytes``; the entry just written is never removed. Several processes may
prune one folder at once: an entry that is gone by the time it is looked at or
removed is simply skipped, and a folder that cannot be listed or written is left as
it is (a cache never makes a command fail).
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path


def prune(folder: Path, keep: Path, pattern: str, max_entries: int, max_bytes: int) -> int:
    """Remove the least recently used files matching ``pattern`` in ``folder`` beyond
    ``max_entries`` or ``max_bytes`` (never ``keep``); the number removed."""
    entries: list[tuple[float, int, Path]] = []
    try:
        names = list(folder.glob(pattern))
    except OSError:
        return 0
    for path in names:
        try:
            st = path.lstat()
        except OSError:  # removed by another process since the listing
            continue
        entries.append((max(st.st_atime, st.st_mtime), st.st_size, path))
    total = sum(size for _, size, _ in entries)
    count = len(entries)
    removed = 0
    for _, size, path in sorted(entries, key=lambda e: (e[0], e[2].name)):
        if count <= max_entries and total <= max_bytes:
            break
        if path == keep:
            continue
        with contextlib.suppress(OSError):  # gone already (another process pruned it), or read-only
            os.unlink(path)
            removed += 1
        count -= 1
        total -= size
    return removed
