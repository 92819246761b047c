"""A real LSP client (pytest-lsp) talking to ``etrobo-dsl lsp`` over stdio."""

from __future__ import annotations

import shutil
import sys
from pathlib import Path
from typing import Any

import importlib.util

import pytest

if importlib.util.find_spec("pytest_lsp") is None or importlib.util.find_spec("pygls") is None:
    # the [lsp] extra is not installed: the server cannot run, so there is nothing to test
    collect_ignore_glob = ["test_*.py"]
else:
    import pytest_lsp
    from lsprotocol import types
    from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities

    @pytest_lsp.fixture(config=ClientServerConfig(
        server_command=[sys.executable, "-m", "etrobo_dsl", "lsp"]))
    async def client(lsp_client: LanguageClient) -> Any:
        params = types.InitializeParams(capabilities=client_capabilities("visual-studio-code"))
        await lsp_client.initialize_session(params)
        yield
        await lsp_client.shutdown_session()

ROOT = Path(__file__).resolve().parents[2]
STRATEGIES = ROOT / "strategies"


@pytest.fixture
def workdir(tmp_path: Path) -> Path:
    """The seed strategies and their requirements file, in a folder of the test's own."""
    for name in ("r_course.etr", "r_course.yaml", "l_course.etr", "requirements.yaml"):
        shutil.copy(STRATEGIES / name, tmp_path / name)
    return tmp_path
