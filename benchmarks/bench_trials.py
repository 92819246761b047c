"""Benchmark: trials of the seed strategies on 1 and 2 workers, and engine overheads.

    python benchmarks/bench_trials.py [--n 30] [--no-dask] [--strategies R.etr L.etr]

Runs ``n`` randomized trials of each seed strategy (R and L) as a bare loop (no
engine), on the local engine in-process, with a 1-process pool and with 2 workers,
and on a Dask LocalCluster with 1 and 2 workers; prints wall and CPU times, the
1 → 2 worker scaling efficiency (target ≥ 85 %), each engine's per-trial overhead
against the bare loop, the dispatch cost of a trial that does nothing, and whether
every configuration gave the same records, the set-up part of a trial in a warm
worker (``setup_s`` of its record: lint, bind, course), and the CPU time of a trial in a
warm process by phase (set-up and scoring, the closed loop, ``plan_route``).  Every
configuration starts without planned routes (``plan_route`` plans each layout once per
process).  Targets (issue 17): all 60 trials (n = 30) in at most 5 s with 2 workers, and ≥ 85 % scaling from 1 to 2 workers.  The Dask rows
need the ``[cluster]`` extra (``pip install -e '.[cluster]'``); without it the benchmark
says so and runs the local engine only.

Overhead is "extra worker-seconds per trial": (workers × wall − bare loop) / trials,
and the same in CPU seconds (this process and every reaped worker).  It includes
starting the workers, so it shrinks as n grows.  On a shared machine the wall times
include everyone else's work; the CPU times much less so.  The strategy files are
copied first, so that edits during the run cannot change the records.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import resource
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Callable

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from etrobo_dsl.trials import (DaskExecutor, Executor, LocalExecutor, Trial, make_trials,  # noqa: E402
                               run_trials, simulate_trial)
from etrobo_dsl.trials.spec import comparable, execute  # noqa: E402


def noop_trial(trial: Trial) -> dict[str, Any]:
    """A trial that does nothing: what remains is the engine's own cost."""
    return {"completed": True, "sections": [], "result_time_s": 0.0}


def cpu_s() -> float:
    """CPU seconds of this process and of every finished descendant (pool workers,
    Dask nannies and their workers), user + system."""
    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def reap_children(timeout_s: float = 20.0) -> None:
    """Wait until the workers have exited, so their CPU time is counted."""
    deadline = time.monotonic() + timeout_s
    while multiprocessing.active_children() and time.monotonic() < deadline:
        time.sleep(0.05)


CPU: dict[str, float] = {}


def dask_installed() -> bool:
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


def timed(label: str, fn: Callable[[], list[dict[str, Any]]]) -> tuple[float, list[dict[str, Any]]]:
    cpu0 = cpu_s()
    start = time.perf_counter()
    records = fn()
    wall = time.perf_counter() - start
    reap_children()
    CPU[label] = cpu_s() - cpu0
    print(f"  {label:<34} {wall:7.2f} s wall {CPU[label]:7.2f} s CPU", flush=True)
    return wall, records


def forget_routes() -> None:
    """Empty this process's planned routes (``plan_route`` plans each layout once per
    process): every configuration starts without them, as a new run's workers do."""
    from etrobo_dsl.mechanisms.running import route

    route._PLANNED.clear()


def on(engine_factory: Callable[[], Executor], trials: list[Trial],
       fn: Callable[[Trial], Any] = simulate_trial) -> Callable[[], list[dict[str, Any]]]:
    def go() -> list[dict[str, Any]]:
        forget_routes()
        with engine_factory() as engine:
            return run_trials(trials, fn=fn, executor=engine, keep_records=True).records
    return go


class _TimedRun:
    """A bound program whose ``run`` (the closed loop) is timed; the rest delegates."""

    def __init__(self, program: Any, acc: dict[str, float]) -> None:
        self._program, self._acc = program, acc

    def run(self, *args: Any, **kwargs: Any) -> Any:
        start = time.process_time()
        try:
            return self._program.run(*args, **kwargs)
        finally:
            self._acc["run"] += time.process_time() - start

    def __getattr__(self, name: str) -> Any:
        return getattr(self._program, name)


def cpu_split(trials: list[Trial]) -> dict[str, float]:
    """CPU seconds per trial of a warm process (this one), by phase: the whole trial,
    building the simulator, binding the program, the closed loop (``program.run``)
    and ``plan_route`` inside it (the pure build only: a compiled module calls it
    directly); the rest is set-up and scoring around them."""
    import etrobo_dsl.runtime as runtime
    import etrobo_dsl.sim as sim
    from etrobo_dsl.mechanisms.running import route

    acc = {"trial": 0.0, "simulator": 0.0, "bind": 0.0, "run": 0.0, "plan_route": 0.0}
    real = {"Simulator": sim.Simulator, "bind": runtime.bind, "plan_route": route.plan_route}

    def timed(label: str, fn: Callable[..., Any], wrap: Callable[[Any], Any] = lambda x: x) -> Callable[..., Any]:
        def call(*args: Any, **kwargs: Any) -> Any:
            start = time.process_time()
            try:
                return wrap(fn(*args, **kwargs))
            finally:
                acc[label] += time.process_time() - start
        return call

    sim.Simulator = timed("simulator", real["Simulator"])  # type: ignore[misc]
    runtime.bind = timed("bind", real["bind"], lambda p: _TimedRun(p, acc))  # type: ignore[assignment]
    route.plan_route = timed("plan_route", real["plan_route"])  # type: ignore[assignment]
    try:
        for trial in trials:
            start = time.process_time()
            execute(simulate_trial, trial)
            acc["trial"] += time.process_time() - start
    finally:
        sim.Simulator, runtime.bind, route.plan_route = real["Simulator"], real["bind"], real["plan_route"]  # type: ignore[misc,assignment]
    return {k: v / len(trials) for k, v in acc.items()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=30, help="trials per strategy (default 30)")
    ap.add_argument("--strategies", nargs="+",
                    default=[str(ROOT / "strategies" / "r_course.etr"), str(ROOT / "strategies" / "l_course.etr")])
    ap.add_argument("--no-dask", action="store_true", help="skip the Dask engine")
    args = ap.parse_args()
    if not args.no_dask and not dask_installed():
        print("Dask is not installed (the [cluster] extra: pip install -e '.[cluster]'): "
              "the Dask rows are skipped, the local engine is measured")
        args.no_dask = True

    # snapshot the strategy files: the records of every configuration must come from
    # the same text even if someone edits the files while the benchmark runs
    snap = Path(tempfile.mkdtemp(prefix="bench-trials-"))
    paths = []
    for s in args.strategies:
        copy = snap / Path(s).name
        shutil.copyfile(s, copy)
        paths.append(copy)
    trials = [t for p in paths for t in make_trials(p, args.n, randomize=["all"])]
    n = len(trials)
    print(f"{n} randomized trials: {args.n} each of " + ", ".join(Path(s).name for s in args.strategies))
    # warm up this process (imports, parser tables, each course's raster) so that every
    # configuration starts alike
    for first in range(0, n, args.n):
        execute(simulate_trial, trials[first])

    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())} "
          f"(the machine is shared: wall times include other users' work)")
    forget_routes()
    bare, ref = timed("bare loop (no engine)", lambda: [execute(simulate_trial, t) for t in trials])
    bare_cpu = CPU["bare loop (no engine)"]
    w1, rec1 = timed("local, 1 worker (in-process)", on(lambda: LocalExecutor(1), trials))
    p1, _ = timed("local pool, 1 worker process", on(lambda: LocalExecutor(1, pool=True), trials))
    w2, rec2 = timed("local pool, 2 workers", on(lambda: LocalExecutor(2), trials))
    results = {"bare": bare, "local1": w1, "pool1": p1, "local2": w2}
    same = [comparable(r) for r in rec1] == [comparable(r) for r in rec2]
    if not args.no_dask:
        d1, _ = timed("dask LocalCluster, 1 worker", on(lambda: DaskExecutor(workers=1), trials))
        d2, recd = timed("dask LocalCluster, 2 workers", on(lambda: DaskExecutor(workers=2), trials))
        results.update(dask1=d1, dask2=d2)
        same = same and [comparable(r) for r in rec1] == [comparable(r) for r in recd]
    errors = sum(1 for r in rec1 if r.get("status") == "error")

    print(f"\nper trial (bare loop): {bare / n * 1000:.0f} ms wall, {bare_cpu / n * 1000:.0f} ms CPU; "
          f"errored trials: {errors}")
    setups = sorted(r["setup_s"] for r in ref if isinstance(r.get("setup_s"), float))
    if setups:  # simulate()'s own split: lint, bind, course before the closed loop
        print(f"set-up per trial in a warm worker (simulate's setup_s, bare loop): median "
              f"{statistics.median(setups) * 1000:.1f} ms wall, least {setups[0] * 1000:.1f} ms")
    print("CPU per trial in a warm process, by phase (each strategy's trials again, in this process):")
    for first in range(0, n, args.n):
        forget_routes()
        split = cpu_split(trials[first:first + args.n])
        setup = split["trial"] - split["run"]
        print(f"  {trials[first].strategy.split('/')[-1]:<16} {split['trial'] * 1000:6.1f} ms = set-up and "
              f"scoring {setup * 1000:5.1f} (simulator {split['simulator'] * 1000:.1f}, bind "
              f"{split['bind'] * 1000:.1f}) + closed loop {split['run'] * 1000:6.1f}"
              + (f" (plan_route in it {split['plan_route'] * 1000:.1f})" if split["plan_route"] else "")
              + "; "
              f"set-up {100 * setup / split['trial']:.0f} %")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    eff = w1 / (2 * w2)
    print(f"scaling 1 -> 2 workers (local): speed-up {w1 / w2:.2f}x, efficiency {100 * eff:.0f} % "
          f"(target >= 85 %)")
    print(f"all {n} trials with 2 workers: {w2:.2f} s wall")
    print(f"target {n} trials on 2 workers <= {5.0 * n / 60:.1f} s (5 s for 60): "
          f"{'met' if w2 <= 5.0 * n / 60 else 'NOT met'}; scaling >= 85 %: "
          f"{'met' if eff >= 0.85 else 'NOT met'}")
    cpu1, cpu2 = CPU["local, 1 worker (in-process)"], CPU["local pool, 2 workers"]
    # on a loaded machine the wall times measure the other users too; CPU time does not
    # (much): the extra work of running in parallel, and the wall time on 2 free cores
    print(f"  CPU time 1 worker / 2 workers: {cpu1 / cpu2:.2f} (1.00 = parallelism costs no extra "
          f"work); on 2 free cores the 2-worker run would take ~{cpu2 / 2:.1f} s")
    print("per-trial overhead against the bare loop, wall ((workers x wall - bare) / trials) and CPU:")
    labels = {"local1": "local, 1 worker (in-process)", "pool1": "local pool, 1 worker process",
              "local2": "local pool, 2 workers", "dask1": "dask LocalCluster, 1 worker",
              "dask2": "dask LocalCluster, 2 workers"}
    for key, label, workers in (("local1", "local in-process", 1), ("pool1", "local pool, 1 proc", 1),
                                ("local2", "local pool, 2 procs", 2), ("dask1", "dask, 1 worker", 1),
                                ("dask2", "dask, 2 workers", 2)):
        if key in results:
            over = (workers * results[key] - bare) / n
            over_cpu = (CPU[labels[key]] - bare_cpu) / n
            print(f"  {label:<22} {over * 1000:8.1f} ms wall  {over_cpu * 1000:8.1f} ms CPU")
    print("dispatch cost of a trial that does nothing (200 trials):")
    noop = make_trials(args.strategies[0], 200)
    for label, factory in (("local pool, 2 procs", lambda: LocalExecutor(2)),
                           *(() if args.no_dask else (("dask, 2 workers", lambda: DaskExecutor(workers=2)),))):
        start = time.perf_counter()
        on(factory, noop, noop_trial)()
        print(f"  {label:<22} {(time.perf_counter() - start) / 200 * 1000:8.2f} ms per trial (startup included)")
    print(f"records identical across engines and worker counts: {same}")
    if not same:
        ref_by = {r["key"]: comparable(r) for r in rec1}
        odd = [r["trial"] for r in rec2 if comparable(r) != ref_by.get(r["key"])]
        print(f"  local 2-worker records that differ from 1 worker: trials {odd}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
