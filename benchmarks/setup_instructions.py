"""Instructions of the ``sim`` set-up, phase by phase, counted by callgrind (repeatable under load).

    python benchmarks/setup_instructions.py [STRATEGY] [--root DIR]

``bench_sim_startup.py`` times the set-up in CPU time, which a loaded machine
inflates by tens of percent; this counts instructions instead. One process under
``valgrind --tool=callgrind`` per stop: the interpreter alone (``pass``), the library
floor (``import pymunk`` and nothing else; numpy's import beside it, which a warm run
no longer needs), then the set-up of
``etrobo_dsl.simulate.simulate`` stopped after each phase: imports, the checked
strategy (lint, or the lint result cache), the robot profile and binding, the
simulator's import and construction. A phase's count is the difference between
two stops. The caches (bytecode, parser tables, course raster, lint result) are warm:
a private folder filled by one untimed run first. ``--root`` measures another copy of
the project (a ``git archive`` of ``main``). Needs valgrind; a few minutes.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: the measured process: the set-up up to stop N (0: nothing of the project)
CHILD = """
import sys
root, strategy, stop = sys.argv[1], sys.argv[2], int(sys.argv[3])
if "_collector_paused" in open(root + "/etrobo_dsl/cli/cmd_sim.py").read():
    import gc; gc.disable()  # as that copy's sim command does
sys.path.insert(0, root)
if stop >= 1:
    from etrobo_dsl.simulate import load_checked
    from etrobo_dsl.robot import load_robot
if stop >= 2:
    report = load_checked(strategy)
if stop >= 3:
    from etrobo_dsl.runtime import bind
    robot = load_robot(report.strategy.robot or "nxtrike")
    program = bind(report.strategy, robot=robot, check=False)
if stop >= 4:
    from etrobo_dsl.sim import Simulator
if stop >= 5:
    sim = Simulator(course=report.strategy.course or "R", robot=robot)
"""
PHASES = ("imports", "lint", "bind", "import sim", "simulator (pymunk...)")


def count(argv: list[str], env: dict[str, str]) -> int:
    out = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                          sys.executable, *argv], capture_output=True, text=True, env=env,
                         cwd=ROOT, timeout=3600)
    if out.returncode != 0:
        raise SystemExit(f"setup_instructions: the child failed:\n{out.stderr[-2000:]}")
    found = re.search(r"Collected\s*:\s*(\d+)", out.stderr)
    if found is None:
        raise SystemExit("setup_instructions: callgrind printed no instruction count")
    return int(found.group(1))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("strategy", nargs="?", default="strategies/r_course.etr")
    ap.add_argument("--root", type=Path, default=ROOT, help="the project copy to measure")
    args = ap.parse_args(argv)
    if shutil.which("valgrind") is None:
        print("setup_instructions: needs valgrind (apt-get install valgrind)", file=sys.stderr)
        return 2
    root = str(args.root.resolve())
    strategy = str((args.root / args.strategy).resolve())
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as pyc:
        env = {k: v for k, v in os.environ.items()
               if k not in ("ETROBO_DSL_NO_CACHE", "PYTHONDONTWRITEBYTECODE", "PYTHONPATH")}
        env.update(XDG_CACHE_HOME=cache, PYTHONPYCACHEPREFIX=pyc, PYTHONHASHSEED="0")
        subprocess.run([sys.executable, "-c", CHILD, root, strategy, "5"], env=env, cwd=ROOT,
                       check=True, timeout=600)  # bytecode and caches
        base = count(["-c", "pass"], env)
        floor = count(["-c", "import pymunk"], env)
        numpy_floor = count(["-c", "import numpy"], env)
        stops = [count(["-c", CHILD, root, strategy, str(n)], env) for n in range(6)]
    print(f"setup_instructions: {root}, {args.strategy} (millions of instructions)")
    print(f"  interpreter start {base / 1e6:8.1f}")
    print(f"  floor: import pymunk alone {(floor - base) / 1e6:8.1f}")
    print(f"  (import numpy alone {(numpy_floor - base) / 1e6:8.1f}: a warm run needs none)")
    for name, a, b in zip(PHASES, stops, stops[1:]):
        print(f"  {name:<32}{(b - a) / 1e6:8.1f}")
    print(f"  set-up in all {(stops[-1] - stops[0]) / 1e6:8.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
