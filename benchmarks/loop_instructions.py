"""Instructions per tick of the whole closed loop, counted by callgrind (repeatable under load).

    python benchmarks/loop_instructions.py [--root DIR] [R] [L]

For each course (default R and L, the seed strategy on its course, seed 0): runs
``valgrind --tool=callgrind`` on one process that loads, binds and builds the simulator,
and on one that does the same and then runs the closed loop; the difference divided by
the ticks is the loop's cost in instructions per tick, the run's set-up left out.
``PYTHONHASHSEED=0`` keeps the two processes alike. ``--root`` measures another copy of
the project (its ``etrobo_dsl`` first on the path: a ``git archive`` of ``main``, or a
copy built with ``tools/build_compiled.py --root``). Each course takes a few minutes:
callgrind runs the code some 50× slower. Needs valgrind.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STRATEGY = {"R": "r_course.etr", "L": "l_course.etr"}

#: the measured process: set-up, then (with "run") the closed loop; prints the ticks
CHILD = """
import sys
root, course, run = sys.argv[1], sys.argv[2], sys.argv[3] == "run"
sys.path.insert(0, root)
import etrobo_dsl
assert etrobo_dsl.__file__.startswith(root), etrobo_dsl.__file__
from etrobo_dsl.lang import load_file
from etrobo_dsl.robot import load_robot
from etrobo_dsl.runtime import bind
from etrobo_dsl.sim import Simulator
s = load_file(root + "/strategies/" + sys.argv[4]).strategy
robot = load_robot(s.robot or "nxtrike")
sim = Simulator(course=s.course or course, robot=robot, seed=0)
prog = bind(s, robot=robot, check=False)
if run:
    print("ticks", prog.run(sim, time_limit_s=float(sim.course.time_limit_s)).ticks)
"""


def count(root: Path, course: str, run: bool) -> tuple[int, int]:
    """(instructions, ticks) of one child process under callgrind."""
    env = {**os.environ, "PYTHONHASHSEED": "0"}
    env.pop("PYTHONPATH", None)
    out = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                          sys.executable, "-c", CHILD, str(root), course, "run" if run else "setup",
                          STRATEGY[course]], capture_output=True, text=True, env=env, cwd="/",
                         timeout=3600)
    if out.returncode != 0:
        raise SystemExit(f"loop_instructions: the child failed:\n{out.stderr[-2000:]}")
    instr = re.search(r"Collected\s*:\s*(\d+)", out.stderr)
    ticks = re.search(r"^ticks (\d+)$", out.stdout, re.M)
    if instr is None:
        raise SystemExit("loop_instructions: callgrind printed no instruction count")
    return int(instr.group(1)), int(ticks.group(1)) if ticks else 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("courses", nargs="*", default=["R", "L"], help="R and/or L")
    ap.add_argument("--root", type=Path, default=ROOT, help="the project copy to measure")
    args = ap.parse_args(argv)
    unknown = [c for c in args.courses if c not in STRATEGY]
    if unknown:
        ap.error(f"unknown course {unknown[0]!r}: R or L")
    if shutil.which("valgrind") is None:
        print("loop_instructions: needs valgrind (apt-get install valgrind)", file=sys.stderr)
        return 2
    root = args.root.resolve()
    sys.path.insert(0, str(root))
    try:
        from etrobo_dsl.compiled import describe
        build = describe()
    except ImportError:  # a copy from before the compiled build
        build = "build: pure Python"
    print(f"loop_instructions: {root}; {build}")
    for course in args.courses:
        base, _ = count(root, course, run=False)
        total, ticks = count(root, course, run=True)
        print(f"  {STRATEGY[course]} on {course}: {ticks} ticks, "
              f"{(total - base) // max(1, ticks):,} instructions per tick")
    return 0


if __name__ == "__main__":
    sys.exit(main())
