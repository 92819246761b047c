"""The plugins' entry points kept in the cache folder (etrobo_dsl.catalog.entry_points):
read back while nothing installed changes, asked of importlib.metadata again when a
distribution appears."""

from __future__ import annotations

import sys
from importlib import metadata
from pathlib import Path

import pytest

import etrobo_dsl.catalog as catalog

GROUP = catalog.ENTRY_POINT_GROUP


@pytest.fixture
def site(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An empty cache folder and an empty folder of distributions on ``sys.path``."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.delenv("ETROBO_DSL_NO_CACHE", raising=False)
    folder = tmp_path / "site"
    folder.mkdir()
    monkeypatch.syspath_prepend(str(folder))
    return folder


def _install(site: Path, name: str, value: str) -> None:
    """A distribution with one entry point in the group, as pip would leave it."""
    info = site / f"{name}-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(f"[{GROUP}]\n{name} = {value}\n")


def test_entry_points_are_kept_until_a_distribution_changes(site: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    first = catalog.entry_points(group=GROUP)
    asked: list[str] = []
    real = metadata.entry_points

    def counting(**kw: object) -> object:
        asked.append(str(kw.get("group")))
        return real(**kw)  # type: ignore[arg-type]

    monkeypatch.setattr(metadata, "entry_points", counting)
    again = catalog.entry_points(group=GROUP)
    assert asked == [] and [e.name for e in again] == [e.name for e in first]  # from the cache
    _install(site, "stroll", "stroll_pkg:primitives")
    found = catalog.entry_points(group=GROUP)
    assert asked == [GROUP] and ("stroll", "stroll_pkg:primitives") in [(e.name, e.value) for e in found]
    kept = catalog.entry_points(group=GROUP)
    assert asked == [GROUP] and [(e.name, e.value) for e in kept] == [(e.name, e.value) for e in found]
    (site / "stroll-1.0.dist-info" / "entry_points.txt").write_text(f"[{GROUP}]\n")  # edited in place
    assert "stroll" not in [e.name for e in catalog.entry_points(group=GROUP)]


def test_a_kept_entry_point_loads_its_object(site: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (site / "stroll_pkg.py").write_text("class ns:\n    @staticmethod\n    def primitives():\n        return []\n")
    _install(site, "stroll", "stroll_pkg:ns.primitives [fast]")  # extras are not part of the name
    catalog.entry_points(group=GROUP)  # asked and kept
    monkeypatch.setattr(metadata, "entry_points", None)  # would fail if asked again
    (entry,) = [e for e in catalog.entry_points(group=GROUP) if e.name == "stroll"]
    assert entry.load()() == []
    sys.modules.pop("stroll_pkg", None)
