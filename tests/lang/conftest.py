"""Shared helpers for the language tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.lang import LoadResult, load_text

DATA = Path(__file__).parent / "data"


def etr(body: str, header: str = "strategy t\n") -> LoadResult:
    """Load ``header + body`` as .etr text."""
    return load_text(header + body, "t.etr")


def codes(result: LoadResult) -> list[str]:
    return [d.code for d in result.diagnostics]


@pytest.fixture(scope="session")
def full_etr() -> LoadResult:
    return load_text((DATA / "full.etr").read_text(encoding="utf-8"), str(DATA / "full.etr"))


@pytest.fixture(scope="session")
def full_yaml() -> LoadResult:
    return load_text((DATA / "full.yaml").read_text(encoding="utf-8"), str(DATA / "full.yaml"))
