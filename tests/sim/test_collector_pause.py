"""``sim`` pauses the cyclic garbage collector while it simulates (cli/cmd_sim.py):
that is safe only while a run leaves little in reference cycles, not some per tick."""

from __future__ import annotations

import gc
from pathlib import Path

from etrobo_dsl.simulate import simulate

ROOT = Path(__file__).resolve().parents[2]


def test_a_run_leaves_few_objects_in_cycles() -> None:
    strategy = ROOT / "examples" / "01_line_trace.etr"
    simulate(strategy)  # imports and caches first: only the run's own garbage is counted
    gc.collect()
    gc.disable()
    try:
        run = simulate(strategy)
        found = gc.collect()
    finally:
        gc.enable()
    assert run["ticks"] > 3000
    assert found < run["ticks"] // 4, (found, run["ticks"])  # far from one cycle a tick
