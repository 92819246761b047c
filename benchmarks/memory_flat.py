"""The "client memory flat" check that ``bench_scaleout.py`` and ``bench_dask_overhead.py`` share
(with their RSS reading and their check that the Dask engine is installed).

A run's memory samples are ``(records so far, MB)``. Start-up (imports, the cluster, the
first tasks, the allocator's first arenas) is not growth, so the samples of the first
``WARMUP`` of the run's records are left out; the growth is the least-squares slope
of the rest, in MB per 1,000 records. The bound is what a leak would add: keeping one
record per trial costs ``leak_mb_per_1000(record)`` (a record as the client holds it,
measured with ``tracemalloc``); the run is flat when it grows by less than
``1 / LEAK_SHARE`` of that, i.e. it keeps less than a tenth of a record per trial.
"""

from __future__ import annotations

import json
import statistics
import tracemalloc
from pathlib import Path
from typing import Any, Sequence

WARMUP = 0.25  # the first quarter of a run's records is its warm-up
LEAK_SHARE = 10  # the bound: a tenth of what keeping every record would add


def dask_missing() -> bool:
    """True (and says so) when the ``[cluster]`` extra is not installed."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        print("the Dask engine is not installed: pip install -e '.[cluster]' (nothing measured)")
        return True
    return False


def rss_mb(pid: int | str = "self") -> float | None:
    """Resident memory of process ``pid`` in MB (None once it is gone)."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def leak_mb_per_1000(record: dict[str, Any], copies: int = 200) -> float:
    """MB that keeping 1,000 records like ``record`` takes (each a separate object, as
    records decoded one by one are)."""
    text = json.dumps(record)
    started = not tracemalloc.is_tracing()
    if started:
        tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        kept = [json.loads(text) for _ in range(copies)]
        grown = tracemalloc.get_traced_memory()[0] - before
    finally:
        if started:
            tracemalloc.stop()
    del kept
    return grown / copies * 1000 / 1e6


def slope_after_warmup(samples: Sequence[tuple[int, float]], warmup: float = WARMUP) -> float:
    """MB per 1,000 records: the fitted slope of the samples after the warm-up (0 when
    fewer than two distinct record counts are left)."""
    if not samples:
        return 0.0
    last = max(done for done, _ in samples)
    steady = [(done, mb) for done, mb in samples if done >= warmup * last]
    if len({done for done, _ in steady}) < 2:
        return 0.0
    fit = statistics.linear_regression([float(d) for d, _ in steady], [mb for _, mb in steady])
    return fit.slope * 1000.0


def at_tenths(samples: Sequence[tuple[int, float]]) -> list[tuple[int, float]]:
    """The first sample at or past each tenth of the run's records (for printing)."""
    if not samples:
        return []
    last = max(done for done, _ in samples)
    out: list[tuple[int, float]] = []
    for tenth in range(1, 11):
        hit = next(((d, m) for d, m in samples if d >= tenth * last / 10), None)
        if hit is not None and hit not in out:
            out.append(hit)
    return out


def verdict(label: str, runs: Sequence[tuple[str, Sequence[tuple[int, float]]]], leak: float) -> bool:
    """Print each run's samples and slope, the leak's cost and the bound; True when flat."""
    bound = leak / LEAK_SHARE
    worst = 0.0
    for name, samples in runs:
        slope = slope_after_warmup(samples)
        worst = max(worst, slope)
        shown = ", ".join(f"{d}: {m:.2f}" for d, m in at_tenths(samples))
        print(f"  {label} {name}: samples (records: MB) {shown}")
        print(f"  {label} {name}: fitted slope after the first {WARMUP * 100:.0f} % of its records: "
              f"{slope:+.2f} MB per 1,000 trials")
    flat = worst < bound
    print(f"client memory flat ({label}): {worst:+.2f} MB per 1,000 trials after the warm-up, "
          f"bound {bound:.2f} (keeping one record per trial would add {leak:.1f} MB per 1,000; "
          f"the bound is 1/{LEAK_SHARE} of it): {'met' if flat else 'NOT met'}")
    return flat
