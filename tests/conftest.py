"""Suite-wide fixtures."""

from __future__ import annotations

import os
from typing import Iterator

import pytest


@pytest.fixture(scope="session", autouse=True)
def _private_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """Keep the tests' caches (parser tables, course rasters) out of the user's
    ``~/.cache``: one temporary cache folder for the whole session, which subprocesses
    inherit. A test that needs its own (or none) sets ``XDG_CACHE_HOME`` /
    ``ETROBO_DSL_NO_CACHE`` itself with ``monkeypatch``."""
    saved = {k: os.environ.get(k) for k in ("XDG_CACHE_HOME",)}
    os.environ["XDG_CACHE_HOME"] = str(tmp_path_factory.mktemp("cache"))
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
