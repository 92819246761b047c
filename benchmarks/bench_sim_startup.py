"""Where a ``sim`` run's wall time goes, with and without the on-disk course raster cache.

    python benchmarks/bench_sim_startup.py [--repeat 3] [--trials 8]

Each command runs in a new process (as a user runs it) against an empty private cache
folder, so "first" draws the course raster and stores it and "second" reads it back;
"no cache" runs with ``ETROBO_DSL_NO_CACHE=1`` (every process draws, the behaviour before
the cache). For ``sim`` the object's own split (``setup_s``/``course_s``/``run_wall_s``)
is printed too; for ``trials`` only the process wall time.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CLI = [sys.executable, "-m", "etrobo_dsl"]


def run(argv: list[str], env: dict[str, str]) -> tuple[float, str]:
    t0 = time.perf_counter()
    done = subprocess.run(CLI + argv, cwd=ROOT, env=env, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} failed:\n{done.stdout}{done.stderr}")
    return time.perf_counter() - t0, done.stdout


def sim_row(label: str, strategy: str, env: dict[str, str]) -> None:
    wall, out = run(["sim", strategy, "--json"], env)
    r = json.loads(out)
    print(f"  {label:<10} process {wall:5.2f} s | wall_time_s {r['wall_time_s']:.3f} = setup "
          f"{r['setup_s']:.3f} (course {r['course_s']:.3f}, raster {r['raster']}) + run "
          f"{r['run_wall_s']:.3f} ({r['sim_time_s'] / r['run_wall_s']:.0f}x real time)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--trials", type=int, default=8)
    ap.add_argument("--strategy", default="examples/01_line_trace.etr")
    args = ap.parse_args()
    base = dict(os.environ)
    base.pop("ETROBO_DSL_NO_CACHE", None)
    print(f"sim {args.strategy}")
    for i in range(args.repeat):
        with tempfile.TemporaryDirectory() as cache:
            env = {**base, "XDG_CACHE_HOME": cache}
            run(["lint", args.strategy], env)  # parser tables cached: not part of this measure
            sim_row("no cache", args.strategy, {**env, "ETROBO_DSL_NO_CACHE": "1"})
            sim_row("first", args.strategy, env)
            sim_row("second", args.strategy, env)
    trials = ["trials", args.strategy, "-n", str(args.trials), "--workers", "2"]
    print(" ".join(trials))
    times: dict[str, list[float]] = {"no cache": [], "first": [], "second": []}
    for i in range(args.repeat):
        with tempfile.TemporaryDirectory() as cache:
            env = {**base, "XDG_CACHE_HOME": cache}
            run(["lint", args.strategy], env)
            times["no cache"].append(run(trials, {**env, "ETROBO_DSL_NO_CACHE": "1"})[0])
            times["first"].append(run(trials, env)[0])
            times["second"].append(run(trials, env)[0])
    for label, ts in times.items():
        print(f"  {label:<10} median {statistics.median(ts):5.2f} s  ({', '.join(f'{t:.2f}' for t in ts)})")


if __name__ == "__main__":
    main()
