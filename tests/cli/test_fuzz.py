"""The fuzzer (tools/fuzz.py) in small: a few mutated inputs of each kind never reach
exit 3, the inputs are reproducible, and an internal error is caught and counted."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _fuzz() -> ModuleType:
    spec = importlib.util.spec_from_file_location("fuzz_tool", ROOT / "tools" / "fuzz.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["fuzz_tool"] = module
    spec.loader.exec_module(module)
    return module


fuzz = _fuzz()


@pytest.mark.parametrize("kind", fuzz.KINDS)
def test_mutated_inputs_never_reach_exit_3(kind: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    found: list[str] = []
    codes = fuzz.fuzz(kind, 12, seed=18, keep=tmp_path / "found", report=found.append)
    assert codes[3] == 0, found
    assert sum(codes.values()) >= 12
    assert not (tmp_path / "found").exists()


def test_the_same_seed_gives_the_same_inputs() -> None:
    assert list(fuzz.inputs("etr", 5, 7)) == list(fuzz.inputs("etr", 5, 7))
    assert list(fuzz.inputs("etr", 5, 7)) != list(fuzz.inputs("etr", 5, 8))


def test_an_internal_error_is_counted_and_kept(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import etrobo_dsl.cli.main as cli

    def broken(args: list[str]) -> int:
        raise ZeroDivisionError("on purpose")

    monkeypatch.setattr(cli, "main", broken)
    found: list[str] = []
    codes = fuzz.fuzz("yaml", 2, seed=1, keep=tmp_path / "found", report=found.append)
    assert codes[3] == 4 and len(found) == 4  # two commands per YAML input
    assert "ZeroDivisionError: on purpose" in found[0]
    assert len(list((tmp_path / "found").iterdir())) == 2
