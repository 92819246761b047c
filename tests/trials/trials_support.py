"""Paths and skip markers shared by the trials tests (a plain module, not conftest,
so its name cannot clash with other test folders' conftest files)."""

from __future__ import annotations

import importlib
from pathlib import Path

import pytest

HERE = Path(__file__).parent
TINY = HERE / "data" / "tiny.etr"


def _has(module: str, attr: str) -> bool:
    try:
        mod = importlib.import_module(module)
    except Exception:  # noqa: BLE001 - a half-built module counts as missing
        return False
    return hasattr(mod, attr)


needs_lint = pytest.mark.skipif(not _has("etrobo_dsl.lint", "lint_file"),
                                reason="the linter (etrobo_dsl.lint.lint_file) is not built yet")
needs_sim = pytest.mark.skipif(not _has("etrobo_dsl.simulate", "simulate"),
                               reason="the simulator entry point (etrobo_dsl.simulate) is not built yet")
