"""Benchmark: the area-II route planner, which the L closed loop runs once per run.

    python benchmarks/bench_route.py [--repeat 5]

Times ``plan_route`` for the L seed strategy's run (the layout it reads on the L
course, from the barcode board, the trike's body; the same call ``plan_route(...)``
makes in ``strategies/l_course.etr``), best of ``--repeat``, and once over all 256
layouts from the same board. Prints CPU ms per plan (``time.process_time``: the
machine is shared) and what one plan costs spread over the L run's 11,710 ticks, the
share of the closed loop's per-tick figure it is part of (``bench_closed_loop.py``).
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time

from etrobo_dsl.compiled import describe
from etrobo_dsl.mechanisms.running.route import Board, plan_route

#: what the L seed strategy's plan_route action passes on the L course (seed 0)
L_CALL = ((1, 3, 0, 2), "right", 250.0, 520.0, Board(300.0, 150.0, 170.0, 150.0), 65.0)
L_TICKS = 11710


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    print(f"bench_route: {describe()}")
    best = float("inf")
    for _ in range(max(1, args.repeat)):
        t0 = time.process_time()
        plan_route(*L_CALL)
        best = min(best, time.process_time() - t0)
    print(f"  the L seed's plan: {1e3 * best:.2f} ms CPU (best of {args.repeat}), "
          f"{1e6 * best / L_TICKS:.2f} us per tick of the L run ({L_TICKS} ticks)")
    t0 = time.process_time()
    corrected = 0
    for layout in itertools.product(range(4), repeat=4):
        corrected += plan_route(layout, *L_CALL[1:]).corrected
    total = time.process_time() - t0
    print(f"  all 256 layouts from the board: {total:.2f} s CPU, {1e3 * total / 256:.2f} ms per plan "
          f"({corrected} corrected)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
