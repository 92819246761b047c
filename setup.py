"""Build hook for the optional compiled build; ``pip install .`` alone stays pure Python.

    ETROBO_DSL_COMPILE=1 pip install --no-build-isolation .   # needs mypy and a C compiler

compiles the closed loop's hot modules with mypyc (the list: ``etrobo_dsl/compiled.py``;
in a checkout ``python tools/build_compiled.py`` does the same in place). All metadata
is in ``pyproject.toml``.
"""

from __future__ import annotations

import os
import runpy
import sys
from pathlib import Path

from setuptools import setup


def _ext_modules() -> list:
    if os.environ.get("ETROBO_DSL_COMPILE", "") != "1":
        return []
    listing = runpy.run_path(str(Path(__file__).resolve().parent / "etrobo_dsl" / "compiled.py"))
    try:
        return listing["extensions"]()
    except ImportError:
        sys.exit("ETROBO_DSL_COMPILE=1 compiles with mypyc: pip install mypy, then "
                 "ETROBO_DSL_COMPILE=1 pip install --no-build-isolation .")


setup(ext_modules=_ext_modules())
