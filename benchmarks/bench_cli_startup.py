"""Wall time of short CLI commands as a user runs them (a new process each time).

    python benchmarks/bench_cli_startup.py [--repeat 7]

Prints the median wall time of the bare interpreter, ``etrobo-dsl --version`` and
``etrobo-dsl lint`` on a small file, so the share of etrobo-dsl's own imports is
visible; and the heavy modules (numpy, pymunk, matplotlib, ...) ``lint`` imports
(the linter promises none).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SMALL = "examples/01_line_trace.etr"
HEAVY = ("numpy", "pymunk", "matplotlib", "pandas", "dask", "rich")


def wall(argv: list[str], repeat: int) -> float:
    """Median wall seconds of running ``argv`` ``repeat`` times."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(argv, cwd=ROOT, capture_output=True, check=False)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def heavy_imports_of_lint() -> list[str]:
    code = ("import sys; from etrobo_dsl.cli.main import main; main(['lint', %r]); "
            "print(','.join(sorted({m.split('.')[0] for m in sys.modules} & set(%r))))" % (SMALL, HEAVY))
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=False)
    last = proc.stdout.strip().splitlines()[-1] if proc.stdout.strip() else ""
    return [m for m in last.split(",") if m and m in HEAVY]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    py = sys.executable
    rows = [("python -c pass", [py, "-c", "pass"]),
            ("python -S -c pass", [py, "-S", "-c", "pass"]),
            ("etrobo-dsl --version", [py, "-m", "etrobo_dsl", "--version"]),
            (f"etrobo-dsl lint {SMALL}", [py, "-m", "etrobo_dsl", "lint", SMALL])]
    for label, argv in rows:
        print(f"{label:<45} {wall(argv, args.repeat) * 1000:7.0f} ms (median of {args.repeat})")
    print("heavy modules imported by lint:", ", ".join(heavy_imports_of_lint()) or "none")


if __name__ == "__main__":
    main()
