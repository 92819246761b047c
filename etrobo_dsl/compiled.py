"""The optional compiled build of the closed loop's hot modules (mypyc).

The project is pure Python and runs as such everywhere (``pip install .`` needs no
compiler). On a machine with a C compiler the modules below can be compiled with mypyc,
the compiler that ships with mypy: the same source, type-checked, turned into C
extensions that Python loads in place of the ``.py`` files. The closed loop then runs
about twice as fast (``benchmarks/README.md``, "The compiled build"), and every record
is the same bit for bit (``tests/sim/test_compiled_build.py``)::

    python tools/build_compiled.py            # in a checkout: compile in place
    python tools/build_compiled.py --clean    # back to pure Python
    ETROBO_DSL_COMPILE=1 pip install --no-build-isolation .   # a compiled install (needs mypy)

A compiled module's classes are native: their methods cannot be replaced at run time
(``benchmarks/loop_parts.py`` times the pure build only), they take no undeclared
attribute and no weak reference, an interpreted class cannot derive from them, and
values must have their annotated types (each module is clean under mypy's strict mode,
``pyproject.toml``).
This file imports nothing from the package: ``setup.py`` reads ``MODULES`` from it.
"""

from __future__ import annotations

from typing import Any

#: the modules compiled, as paths from the repository root (the Tick and Odometry every
#: mechanism reads and writes, the Reading every device returns; the physics step, the
#: simulator's port, world queries, terrain, scoring and geometry; the front end and the
#: controllers; the plan and machine runners and the strategy's compiled conditions; every
#: detector and every running action but the user's: none is a base class outside this list)
MODULES = (
    "etrobo_dsl/mechanisms/tick.py",
    "etrobo_dsl/devices/reading.py",
    "etrobo_dsl/sim/physics.py",
    "etrobo_dsl/sim/simulator.py",
    "etrobo_dsl/sim/world.py",
    "etrobo_dsl/sim/terrain.py",
    "etrobo_dsl/sim/scoring.py",
    "etrobo_dsl/sim/geometry.py",
    "etrobo_dsl/mechanisms/sensing.py",
    "etrobo_dsl/mechanisms/control/odometry.py",
    "etrobo_dsl/mechanisms/control/battery.py",
    "etrobo_dsl/mechanisms/control/pid.py",
    "etrobo_dsl/mechanisms/control/advanced_pid.py",
    "etrobo_dsl/mechanisms/control/steering.py",
    "etrobo_dsl/mechanisms/running/line_trace.py",
    "etrobo_dsl/mechanisms/running/route.py",
    "etrobo_dsl/runtime/course.py",
    "etrobo_dsl/runtime/engine.py",
    "etrobo_dsl/mechanisms/detection/distance.py",
    "etrobo_dsl/mechanisms/detection/over_travel.py",
    "etrobo_dsl/mechanisms/detection/line.py",
    "etrobo_dsl/mechanisms/detection/wheel_stall.py",
    "etrobo_dsl/mechanisms/detection/sonar.py",
    "etrobo_dsl/mechanisms/detection/t_junction.py",
    "etrobo_dsl/mechanisms/detection/grey_marker.py",
    "etrobo_dsl/mechanisms/running/follow_route.py",
    "etrobo_dsl/runtime/evaluate.py",
    "etrobo_dsl/mechanisms/running/common.py",
    "etrobo_dsl/mechanisms/running/circle_turn.py",
    "etrobo_dsl/mechanisms/running/climb_step.py",
    "etrobo_dsl/mechanisms/running/drive.py",
    "etrobo_dsl/mechanisms/running/escape.py",
    "etrobo_dsl/mechanisms/running/read_barcode.py",
    "etrobo_dsl/mechanisms/running/reanchor.py",
    "etrobo_dsl/mechanisms/running/search_line.py",
    "etrobo_dsl/mechanisms/running/stop.py",
    "etrobo_dsl/mechanisms/running/straight.py",
    "etrobo_dsl/mechanisms/running/turn.py",
    "etrobo_dsl/mechanisms/running/wait.py",
    "etrobo_dsl/mechanisms/detection/barcode.py",
    "etrobo_dsl/mechanisms/args.py",
)
#: the shared library mypyc builds beside them (one per group of modules)
GROUP = "etrobo_dsl._compiled"


def module_name(path: str) -> str:
    """``etrobo_dsl/sim/physics.py`` -> ``etrobo_dsl.sim.physics``."""
    return path[:-3].replace("/", ".")


def compiled_modules() -> list[str]:
    """The modules of :data:`MODULES` this interpreter loads compiled (imports each)."""
    import importlib
    import importlib.machinery

    suffixes = tuple(importlib.machinery.EXTENSION_SUFFIXES)
    out = []
    for path in MODULES:
        name = module_name(path)
        origin = getattr(importlib.import_module(name), "__file__", None) or ""
        if origin.endswith(suffixes):
            out.append(name)
    return out


def describe() -> str:
    """One line for a benchmark's header: which build this is."""
    n = len(compiled_modules())
    if n == 0:
        return "build: pure Python"
    return f"build: compiled (mypyc), {n} of {len(MODULES)} hot modules"


def extensions(**options: Any) -> list[Any]:
    """The mypyc extensions of :data:`MODULES` (needs mypy): what ``setup.py`` and
    ``tools/build_compiled.py`` build, each running this file by path (``runpy``), so the
    list and the compiler's settings live here only. ``options`` go to ``mypycify``."""
    from mypyc.build import mypycify

    return list(mypycify(list(MODULES), group_name=GROUP, opt_level="3", **options))
