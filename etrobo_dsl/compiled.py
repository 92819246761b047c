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

#: the modules compiled, as paths from the repository root (the physics step, the
#: simulator's port, world queries, terrain, scoring and geometry; the front end and the
#: controllers; the line trace and the route planner; the plan and machine runners)
MODULES = (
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
