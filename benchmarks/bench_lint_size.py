"""Lint time and memory against file size, up to and past the input limit.

    python benchmarks/bench_lint_size.py [--sizes 0.25,0.5,1,2] [--shapes bench,wrong]

For each shape and size (MB) a strategy is generated, written and linted in a fresh
process (so peak RSS is that file's): ``bench`` is bench_lint.py's 2,000-state
generator scaled up (clean, many machines), ``wrong`` is one machine whose every state
names an unknown action and an unknown target (three findings a state, the case whose
"did you mean" search used to grow as findings x states). Sizes past
``MAX_INPUT_BYTES`` lift the limit in the child to show where the time would go.
Prints MB, wall and CPU seconds, peak RSS and the number of findings; linear time means
seconds / MB stays flat.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Callable

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))

CHILD = r"""
import json, resource, sys, time
import etrobo_dsl.lang as lang
lang.MAX_INPUT_BYTES = 10 ** 9  # measure past the limit too
from etrobo_dsl.lint import LintConfig, lint_file
t0, c0 = time.perf_counter(), time.process_time()
report = lint_file(sys.argv[1], config=LintConfig())
print(json.dumps({"wall": time.perf_counter() - t0, "cpu": time.process_time() - c0,
                  "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "findings": len(report.diagnostics)}))
"""


def wrong(states: int) -> str:
    """One machine; every state calls an unknown action and names an unknown target."""
    lines = ["strategy big", "robot nxtrike", "plan { run m() }", "machine m {", "  initial s0"]
    lines += [f"  state s{i} {{ do trun(angle=55 deg, speed=40 %) on done -> s{i + 1}x }}"
              for i in range(states)]
    lines += ["  final finish", "}"]
    return "\n".join(lines) + "\n"


def sized(make: Callable[[int], str], mb: float) -> str:
    """``make(n)`` with ``n`` chosen so the text is about ``mb`` MB."""
    per = len(make(1000)) / 1000
    return make(max(1, int(mb * 1e6 / per)))


def main() -> int:
    from bench_lint import generate_etr

    from etrobo_dsl.lang.limits import MAX_INPUT_BYTES

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="0.25,0.5,1,2")
    ap.add_argument("--shapes", default="bench,wrong")
    args = ap.parse_args()
    shapes = {"bench": generate_etr, "wrong": wrong}
    tmp = Path(tempfile.mkdtemp(prefix="bench_lint_size_"))
    print(f"limit MAX_INPUT_BYTES = {MAX_INPUT_BYTES:,} bytes")
    print(f"{'shape':<7}{'MB':>6}{'wall s':>9}{'cpu s':>8}{'cpu s/MB':>10}{'RSS MB':>8}"
          f"{'findings':>10}")
    for shape in args.shapes.split(","):
        for mb in (float(x) for x in args.sizes.split(",")):
            path = tmp / f"{shape}_{mb}.etr"
            path.write_text(sized(shapes[shape], mb), encoding="utf-8")
            size = path.stat().st_size / 1e6
            out = subprocess.run([sys.executable, "-c", CHILD, str(path)],
                                 capture_output=True, text=True, check=True).stdout
            r = json.loads(out)
            print(f"{shape:<7}{size:>6.2f}{r['wall']:>9.2f}{r['cpu']:>8.2f}"
                  f"{r['cpu'] / size:>10.2f}{r['rss_mb']:>8.0f}{r['findings']:>10}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
