"""A whole ``etrobo-dsl sim`` process, as a user runs it: wall and CPU time, set-up and run.

    python benchmarks/bench_sim_startup.py [STRATEGY] [--repeat 5] [--json]

Each command runs in a new process. Python's bytecode is cached first (a private
``PYTHONPYCACHEPREFIX``, one untimed run), as a normal installation has it, and the
course raster, parser tables, lint result and parsed course and robot files come from
a private cache folder filled by that run; ``no cache`` runs with
``ETROBO_DSL_NO_CACHE=1`` for comparison. Prints, per mode, the
median process wall time, the process's CPU time (user + system, from ``wait4``) and the
run object's own split in wall time: ``setup_s`` (imports the run needs, lint, bind, the
course) and ``run_wall_s`` (the closed loop); then the set-up in CPU time, phase by phase
(imports, lint, bind, the simulator's construction), in a process of its own; then the
library floors: ``python -c "import pymunk"`` (and numpy, which a warm run no
longer imports, and rich) alone, over ``python -c pass``. Targets (issue 17), on the default
``strategies/r_course.etr``: the process ≤ 0.4 s wall on a quiet machine, set-up
≤ 150 ms. On a loaded machine wall time measures the neighbours too: compare the CPU
column, which they inflate much less.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CLI = [sys.executable, "-m", "etrobo_dsl"]
TARGET_PROCESS_S, TARGET_SETUP_S = 0.4, 0.150
#: the set-up of one ``sim`` run in CPU time, phase by phase, in a new process (what
#: ``etrobo_dsl.simulate.simulate`` does before its closed loop)
SETUP_CPU = """
import json, sys, time
import gc
if "_collector_paused" in open("etrobo_dsl/cli/cmd_sim.py").read():
    gc.disable()  # as the sim command does (a copy from before it had no pause)
c = time.process_time
t0 = c()
from etrobo_dsl.simulate import load_checked
from etrobo_dsl.robot import load_robot
t1 = c()
report = load_checked(sys.argv[1])
t2 = c()
from etrobo_dsl.runtime import bind
robot = load_robot(report.strategy.robot or "nxtrike")
program = bind(report.strategy, robot=robot, check=False)
t3 = c()
from etrobo_dsl.sim import Simulator
t4 = c()
sim = Simulator(course=report.strategy.course or "R", robot=robot)
t5 = c()
print(json.dumps({"interpreter": t0, "imports": t1 - t0, "lint": t2 - t1, "bind": t3 - t2,
                  "import sim": t4 - t3, "simulator (pymunk...)": t5 - t4,
                  "numpy loaded": "numpy" in sys.modules,
                  "raster": sim.raster.origin}))
"""


def run(argv: list[str], env: dict[str, str], module: bool = True) -> tuple[float, float, str]:
    """(wall s, CPU s, stdout) of one CLI process (or of ``python ARGV``)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run((CLI if module else [sys.executable]) + argv, cwd=ROOT, env=env, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} failed:\n{done.stdout}{done.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, done.stdout


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("strategy", nargs="?", default="strategies/r_course.etr")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as pyc:
        env = {k: v for k, v in os.environ.items()
               if k not in ("ETROBO_DSL_NO_CACHE", "PYTHONDONTWRITEBYTECODE")}
        env.update(XDG_CACHE_HOME=cache, PYTHONPYCACHEPREFIX=pyc)
        run(["sim", args.strategy, "--json"], env)  # compile bytecode, fill the caches
        print(f"etrobo-dsl sim {args.strategy}: median of {args.repeat} processes; "
              f"{os.cpu_count()} cores, load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        rows = {}
        for label, argv, extra in (("text", ["sim", args.strategy], {}),
                                   ("--json", ["sim", args.strategy, "--json"], {}),
                                   ("--json, no cache", ["sim", args.strategy, "--json"],
                                    {"ETROBO_DSL_NO_CACHE": "1"})):
            walls, cpus, setups, runs = [], [], [], []
            for _ in range(args.repeat):
                wall, cpu, out = run(argv, {**env, **extra})
                walls.append(wall)
                cpus.append(cpu)
                if "--json" in argv:
                    r = json.loads(out)
                    setups.append(r["setup_s"])
                    runs.append(r["run_wall_s"])
            rows[label] = (statistics.median(walls), statistics.median(cpus),
                           statistics.median(setups) if setups else None,
                           statistics.median(runs) if runs else None)
            wall, cpu, setup, loop = rows[label]
            split = (f"; set-up {setup * 1000:.0f} ms + run {loop * 1000:.0f} ms (wall, in the process)"
                     if setup is not None and loop is not None else "")
            print(f"  {label:<17} process {wall:5.2f} s wall, {cpu:5.2f} s CPU{split}")
        phases: dict[str, list[float]] = {}
        numpy_loaded = False
        for _ in range(args.repeat):
            _w, _c, out = run(["-c", SETUP_CPU, args.strategy], env, module=False)
            numpy_loaded |= bool(json.loads(out)["numpy loaded"])
            for k, v in json.loads(out).items():
                if isinstance(v, float):
                    phases.setdefault(k, []).append(v)
        floors = {}
        for label, code in (("pass", "pass"), ("pymunk", "import pymunk"),
                            ("numpy", "import numpy"),
                            ("rich", "import rich.console, rich.markup, rich.table")):
            floors[label] = statistics.median(run(["-c", code], env, module=False)[1]
                                              for _ in range(args.repeat))
        cpu_setup = {k: statistics.median(v) for k, v in phases.items()}
        total = sum(v for k, v in cpu_setup.items() if k != "interpreter")
        print(f"  set-up, CPU time  {total * 1000:5.0f} ms = " + " + ".join(
            f"{k} {v * 1000:.0f}" for k, v in cpu_setup.items() if k != "interpreter")
            + f" ms (after the interpreter's own start, {cpu_setup['interpreter'] * 1000:.0f} ms)")
        print(f"  numpy imported by the set-up: {'yes' if numpy_loaded else 'no'}")
        print(f"  library floors    python -c 'import pymunk' alone "
              f"{(floors['pymunk'] - floors['pass']) * 1000:.0f} ms CPU, numpy (no longer "
              f"needed warm) {(floors['numpy'] - floors['pass']) * 1000:.0f} ms, rich (the text "
              f"output's tables) {(floors['rich'] - floors['pass']) * 1000:.0f} ms, over the "
              f"interpreter's start ({floors['pass'] * 1000:.0f} ms)")
    wall, cpu, setup = rows["text"][0], rows["text"][1], total
    print(f"target process <= {TARGET_PROCESS_S:g} s wall (text output): "
          f"{'met' if wall <= TARGET_PROCESS_S else 'NOT met'} ({wall:.2f} s wall, {cpu:.2f} s CPU)")
    print(f"target set-up <= {TARGET_SETUP_S * 1000:.0f} ms (CPU time): "
          f"{'met' if setup <= TARGET_SETUP_S else 'NOT met'} ({setup * 1000:.0f} ms)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
