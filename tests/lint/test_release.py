"""A lint run is freed by reference counting alone.

The language server lints a big file after every change; garbage in reference cycles
would wait for the cyclic collector, whose pass over tens of thousands of objects is a
pause of its own after each lint (LintContext.release breaks the cycles).
"""

from __future__ import annotations

import gc
from pathlib import Path

from etrobo_dsl.lang import load_file
from etrobo_dsl.lint import check_strategy, lint_file

SEED = Path(__file__).resolve().parents[2] / "strategies" / "r_course.etr"


def test_a_lint_leaves_nothing_for_the_cyclic_collector() -> None:
    lint_file(str(SEED))  # the catalog, robots and courses are loaded once, then kept
    strategy = load_file(SEED).strategy
    assert strategy is not None
    gc.collect()
    enabled = gc.isenabled()
    gc.disable()
    try:
        lint_file(str(SEED))
        check_strategy(strategy, source=SEED.read_text(encoding="utf-8"), path=str(SEED))
        assert gc.collect() == 0
    finally:
        if enabled:
            gc.enable()
