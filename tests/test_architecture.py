"""The layers are one-way (DESIGN.md): checked from the import statements of every module."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "etrobo_dsl"

#: package prefix -> prefixes it must never import
FORBIDDEN: dict[str, tuple[str, ...]] = {
    "etrobo_dsl.mechanisms": ("etrobo_dsl.lang", "etrobo_dsl.lint", "etrobo_dsl.runtime",
                              "etrobo_dsl.sim", "etrobo_dsl.cli", "etrobo_dsl.trials", "pymunk"),
    "etrobo_dsl.devices": ("etrobo_dsl.lang", "etrobo_dsl.lint", "etrobo_dsl.runtime",
                           "etrobo_dsl.cli", "etrobo_dsl.trials", "pymunk"),
    "etrobo_dsl.lang": ("etrobo_dsl.lint", "etrobo_dsl.runtime", "etrobo_dsl.sim",
                        "etrobo_dsl.mechanisms", "etrobo_dsl.devices", "etrobo_dsl.cli",
                        "numpy", "pymunk"),
    "etrobo_dsl.lint": ("etrobo_dsl.runtime", "etrobo_dsl.sim", "etrobo_dsl.mechanisms",
                        "etrobo_dsl.devices", "etrobo_dsl.cli", "etrobo_dsl.trials",
                        "numpy", "pymunk"),
    "etrobo_dsl.lsp": ("etrobo_dsl.runtime", "etrobo_dsl.sim", "etrobo_dsl.mechanisms",
                       "etrobo_dsl.devices", "etrobo_dsl.cli", "etrobo_dsl.trials",
                       "numpy", "pymunk"),
    "etrobo_dsl.catalog": ("etrobo_dsl.runtime", "etrobo_dsl.sim", "etrobo_dsl.mechanisms",
                           "etrobo_dsl.lint", "numpy", "pymunk"),
    "etrobo_dsl.runtime": ("etrobo_dsl.sim", "etrobo_dsl.cli", "etrobo_dsl.trials", "pymunk"),
    # the replay page is built from traces and course geometry, never by running a strategy
    "etrobo_dsl.replay": ("etrobo_dsl.lang", "etrobo_dsl.lint", "etrobo_dsl.runtime",
                          "etrobo_dsl.mechanisms", "etrobo_dsl.devices", "etrobo_dsl.cli",
                          "etrobo_dsl.trials", "pymunk"),
    "etrobo_dsl.sim": ("etrobo_dsl.lang", "etrobo_dsl.lint", "etrobo_dsl.runtime",
                       "etrobo_dsl.mechanisms", "etrobo_dsl.cli", "etrobo_dsl.trials"),
}


def _module_name(path: Path) -> str:
    rel = path.relative_to(PKG.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path) -> list[tuple[str, int]]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found: list[tuple[str, int]] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(a.name, node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.append((node.module, node.lineno))
    return found


def _modules() -> list[Path]:
    return sorted(p for p in PKG.rglob("*.py") if "grammar" not in p.parts)


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PKG)))
def test_layers_are_one_way(path: Path) -> None:
    name = _module_name(path)
    for layer, forbidden in FORBIDDEN.items():
        if name == layer or name.startswith(layer + "."):
            for imported, line in _imports(path):
                for bad in forbidden:
                    assert not (imported == bad or imported.startswith(bad + ".")), (
                        f"{path.relative_to(PKG)}:{line}: {name} must not import {imported}"
                    )


def test_only_sim_imports_pymunk() -> None:
    for path in _modules():
        name = _module_name(path)
        if name.startswith("etrobo_dsl.sim"):
            continue
        for imported, line in _imports(path):
            assert not imported.startswith("pymunk"), f"{path}:{line} imports pymunk"
