"""The core type-checks clean under ``mypy --strict`` (the project's rule: "mypy clean in strict
mode for the core").

The checked files and the strictness live in ``[tool.mypy]`` of pyproject.toml, so
``mypy`` on the command line and this test agree. The incremental cache sits in the
system temp directory: a warm run takes a few seconds, a cold one under thirty.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import pytest

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = ROOT / "pyproject.toml"

#: the finished layers that must stay strict-clean (a module leaves only by a decision)
CORE = [
    "etrobo_dsl/ir.py", "etrobo_dsl/units.py", "etrobo_dsl/diagnostics.py",
    "etrobo_dsl/errors.py", "etrobo_dsl/robot.py", "etrobo_dsl/requirements.py",
    "etrobo_dsl/catalog", "etrobo_dsl/lint", "etrobo_dsl/export", "etrobo_dsl/devices",
    "etrobo_dsl/runtime", "etrobo_dsl/sim", "etrobo_dsl/simulate.py",
]


def _mypy_config() -> dict[str, object]:
    data = tomllib.loads(PYPROJECT.read_text(encoding="utf-8"))
    config: dict[str, object] = data["tool"]["mypy"]
    return config


def test_config_checks_the_core_strictly() -> None:
    config = _mypy_config()
    assert config.get("strict") is True
    files = config.get("files")
    assert isinstance(files, list)
    missing = [path for path in CORE if path not in files]
    assert not missing, f"[tool.mypy] files lacks core paths: {missing}"
    for path in files:
        assert (ROOT / path).exists(), f"[tool.mypy] files names a missing path: {path}"


def test_core_is_mypy_strict_clean(monkeypatch: pytest.MonkeyPatch) -> None:
    api = pytest.importorskip("mypy.api")
    cache = Path(tempfile.gettempdir()) / "etrobo_dsl-mypy-cache"
    # `files` in the config are relative to the project root
    monkeypatch.chdir(ROOT)
    stdout, stderr, status = api.run(
        ["--config-file", str(PYPROJECT), "--cache-dir", str(cache),
         "--no-error-summary", "--show-error-codes", "--no-color-output"])
    report = "\n".join(part for part in (stdout.strip(), stderr.strip()) if part)
    assert status == 0, f"mypy --strict found problems in the core:\n{report}"
