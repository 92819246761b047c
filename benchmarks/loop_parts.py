"""Where a tick of the closed loop goes: CPU time per tick of each part, whole course.

    python benchmarks/loop_parts.py [STRATEGY ...]   # default: the R and L seed strategies

Wraps the parts of the loop in counting timers and runs each strategy once on its
course (seed 0). Prints, per part, the calls per tick and the µs per tick (CPU time,
inclusive: ``physics step`` includes boards, train, sonar…; ``sync`` includes the
step). The timers themselves cost ~0.1-0.2 µs per call, so the sum is a little above the
unwrapped loop of ``bench_closed_loop.py``; use this for the shares, that for the totals.
The pure-Python build only: the compiled build's classes cannot be wrapped (exit 2).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any, Callable

ROOT = Path(__file__).resolve().parents[1]
CLOCK = time.process_time


def _parts() -> list[tuple[str, Any, str]]:
    """(label, owner, attribute) of every timed part, outermost first."""
    from etrobo_dsl.mechanisms.sensing import FrontEnd
    from etrobo_dsl.runtime.course import PlanRunner
    from etrobo_dsl.sim import physics, simulator, world
    from etrobo_dsl.sim.scoring import Scorer
    from etrobo_dsl.tracefile import TraceRecorder

    return [
        ("sim read()", simulator.Simulator, "read"),
        ("sim write()", simulator.Simulator, "write"),
        ("sim sync()", simulator.Simulator, "sync"),
        ("  physics step", simulator, "step"),
        ("    boards (terrain)", physics, "_boards"),
        ("    train_near", world.World, "train_near"),
        ("    place_train", world.World, "place_train"),
        ("    contacts (pymunk)", world.World, "contacts"),
        ("    sonar rays (pymunk)", world.World, "sonar_mm"),
        ("    gates (scorer.moved)", Scorer, "moved"),
        ("    parking check", simulator.Simulator, "_parking_check"),
        ("  trace row", TraceRecorder, "row"),
        ("front end update", FrontEnd, "update"),
        ("front end output", FrontEnd, "output"),
        ("plan step (engine+mechanisms)", PlanRunner, "step"),
    ]


def measure(strategy: str) -> list[tuple[str, int, float]]:
    """[(part, calls, CPU s)] of one timed run of ``strategy``."""
    from etrobo_dsl.simulate import simulate

    stats: dict[str, list[float]] = {}
    saved: list[tuple[Any, str, Any]] = []

    def timed(label: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        acc = stats.setdefault(label, [0, 0.0])

        def wrapper(*args: Any, **kwargs: Any) -> Any:
            t0 = CLOCK()
            try:
                return fn(*args, **kwargs)
            finally:
                acc[0] += 1
                acc[1] += CLOCK() - t0
        return wrapper

    for label, owner, attr in _parts():
        fn = owner.__dict__[attr]
        saved.append((owner, attr, fn))
        setattr(owner, attr, timed(label, fn))
    try:
        simulate(strategy)
    finally:
        for owner, attr, fn in saved:
            setattr(owner, attr, fn)
    return [(k, int(v[0]), v[1]) for k, v in stats.items()]


def main(argv: list[str] | None = None) -> int:
    from etrobo_dsl.compiled import compiled_modules

    if compiled_modules():  # a native class's methods cannot be wrapped in timers
        print("loop_parts: times the pure-Python build only (its timers replace methods); this "
              "one is compiled: python tools/build_compiled.py --clean", file=sys.stderr)
        return 2
    args = (argv if argv is not None else sys.argv[1:]) or [
        str(ROOT / "strategies" / "r_course.etr"), str(ROOT / "strategies" / "l_course.etr")]
    for strategy in args:
        rows = measure(strategy)
        n = max(1, dict((k, c) for k, c, _ in rows)["sim sync()"])
        print(f"{Path(strategy).name}: {n} ticks (CPU time per tick; the machine may be loaded)")
        for label, calls, cpu in rows:
            print(f"  {label:32s} {calls / n:6.3f} calls/tick  {1e6 * cpu / n:7.2f} us/tick")
    return 0


if __name__ == "__main__":
    sys.exit(main())
