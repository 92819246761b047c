"""Benchmark: what the Dask engine's own cluster costs, apart from the trials.

    python benchmarks/bench_dask_overhead.py [--idle-s 30] [--n 2000] [--workers 2]

1. An idle LocalCluster as the engine starts it (2 worker processes): CPU time of
   this process (client, scheduler, nannies) and its children over ``--idle-s``
   seconds, with Dask's default settings and with the engine's
   (``etrobo_dsl.trials.dask_batches.DASK_SETTINGS``), as a share of one core.
2. ``--n`` trials of a stand-in trial function (4 ms of CPU, a 2 KB record) through
   ``run_trials`` on the Dask engine: wall and client CPU time, the tasks sent, and
   the client's traced Python memory (``tracemalloc``, after a collection) and RSS
   at the first record and at every tenth of the records. Target: flat, as
   ``memory_flat.py`` defines it (the traced memory's fitted slope after the first 25 %
   below a tenth of what keeping every record would add). ``--leak`` keeps every
   record in the client, which that check must report as NOT met. ``--idle-s 0``
   skips part 1.

Needs the ``[cluster]`` extra. The trial function is defined here, so the worker
processes receive it by value.
"""

from __future__ import annotations

import argparse
import gc
import os
import sys
import time
import tracemalloc
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from memory_flat import dask_missing, leak_mb_per_1000, rss_mb, verdict  # noqa: E402


def standin_trial(trial: Any) -> dict[str, Any]:
    """4 ms of CPU and a record of about 2 KB (the shape of a simulator record)."""
    start = time.process_time()
    while time.process_time() - start < 0.004:
        pass
    return {"completed": True, "result_time_s": float(trial.index),
            "sections": [{"name": f"s{i}", "kind": "plan", "cleared": True, "t": i * 0.5, "why": "x" * 40}
                         for i in range(30)]}


def idle_share(defaults: bool, seconds: float, workers: int) -> float:
    import psutil

    from etrobo_dsl.trials import dask_batches
    from etrobo_dsl.trials.executor import DaskExecutor

    saved = dict(dask_batches.DASK_SETTINGS)
    if defaults:
        dask_batches.DASK_SETTINGS.clear()
    try:
        with DaskExecutor(workers=workers):
            time.sleep(3.0)  # start-up done
            procs = [psutil.Process(), *psutil.Process().children(recursive=True)]

            def cpu() -> float:
                return sum(sum(p.cpu_times()[:2]) for p in procs)

            c0, t0 = cpu(), time.perf_counter()
            time.sleep(seconds)
            return (cpu() - c0) / (time.perf_counter() - t0)
    finally:
        dask_batches.DASK_SETTINGS.update(saved)


def streamed(n: int, workers: int, leak: bool = False) -> bool:
    """Part 2; True when the client's memory stayed flat."""
    from etrobo_dsl.trials import dask_batches, make_trials, run_trials
    from etrobo_dsl.trials.executor import DaskExecutor

    trials = make_trials(ROOT / "strategies" / "r_course.etr", n)
    due = {1, *(max(1, k * n // 10) for k in range(1, 11))}
    traced: list[tuple[int, float]] = []
    rss: list[tuple[int, float]] = []
    tasks = [0]
    real = dask_batches.run_batch
    kept: list[dict[str, Any]] = []  # --leak: every record, kept in the client
    count = [0]

    def on_record(record: dict[str, Any]) -> None:
        count[0] += 1
        if leak or not kept:
            kept.append(record)
        if count[0] in due:
            gc.collect()
            traced.append((count[0], tracemalloc.get_traced_memory()[0] / 1e6))
            rss.append((count[0], rss_mb() or 0.0))

    with DaskExecutor(workers=workers) as engine:
        submit = engine._client.submit

        def counting(*args: Any, **kwargs: Any) -> Any:
            tasks[0] += args[0] is real
            return submit(*args, **kwargs)

        engine._client.submit = counting  # type: ignore[method-assign]
        tracemalloc.start()
        cpu0, wall0 = time.process_time(), time.perf_counter()
        run_trials(trials, fn=standin_trial, executor=engine, on_record=on_record)
        wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
        tracemalloc.stop()
    print(f"{n} stand-in trials on {workers} workers{' (--leak: every record kept)' if leak else ''}: "
          f"{wall:.1f} s wall, client process {cpu:.1f} s CPU, "
          f"{tasks[0]} tasks ({n / max(1, tasks[0]):.1f} trials a task)")
    print("  RSS MB at each tenth: " + ", ".join(f"{d}: {m:.1f}" for d, m in rss))
    return verdict("traced", [("stand-in run", traced)], leak_mb_per_1000(kept[0]))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--idle-s", type=float, default=30.0)
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--leak", action="store_true", help="keep every record in the client (must be NOT met)")
    args = ap.parse_args()
    if dask_missing():
        return 1
    print(f"{os.cpu_count()} cores; load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}", flush=True)
    for defaults in (True, False) if args.idle_s > 0 else ():
        share = idle_share(defaults, args.idle_s, args.workers)
        label = "Dask's default settings" if defaults else "the engine's settings"
        print(f"idle local cluster, {args.workers} workers, {label}: {100 * share:.1f} % of a core", flush=True)
    flat = streamed(args.n, args.workers, args.leak)
    return 0 if flat else 1


if __name__ == "__main__":
    raise SystemExit(main())
