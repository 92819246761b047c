"""The simulator's noise table kept on disk for the first seeds (etrobo_dsl.sim.noise)."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.sim import noise
from etrobo_dsl.sim.physics import NOISE_N


@pytest.fixture
def folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.delenv("ETROBO_DSL_NO_CACHE", raising=False)
    monkeypatch.setattr(noise, "_MEMORY", {})
    return tmp_path / "etrobo-dsl" / "noise"


def _no_numpy(monkeypatch: pytest.MonkeyPatch) -> None:
    """A new process whose table must come from the file: drawing it fails the test."""
    noise._MEMORY.clear()

    def refuse(seed: int, n: int) -> list[float]:
        raise AssertionError("drawn, not read")

    monkeypatch.setattr(noise, "draw", refuse)


def test_a_kept_table_is_the_drawn_one_bit_for_bit(folder: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import numpy as np

    drawn = noise.table(0, NOISE_N)
    expected = np.random.default_rng(0 * 7919 + 1).standard_normal(NOISE_N)
    assert np.asarray(drawn).tobytes() == expected.tobytes()
    assert len(list(folder.glob("seed0-*.bin"))) == 1
    _no_numpy(monkeypatch)
    again = noise.table(0, NOISE_N)
    assert again == drawn and again is not drawn  # read from the file


def test_a_damaged_or_foreign_file_is_drawn_again(folder: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    drawn = noise.table(1, 4096)
    path = next(folder.glob("seed1-*.bin"))
    raw = bytearray(path.read_bytes())
    raw[-100] ^= 0x01  # one bit of one value
    path.write_bytes(bytes(raw))
    noise._MEMORY.clear()
    assert noise.table(1, 4096) == drawn  # refused, drawn again and rewritten
    assert path.read_bytes() != bytes(raw)
    path.write_bytes(path.read_bytes()[:-8])  # truncated
    noise._MEMORY.clear()
    assert noise.table(1, 4096) == drawn
    _no_numpy(monkeypatch)
    with pytest.raises(AssertionError, match="drawn"):
        noise.table(1, 2048)  # another length is another key: not read from this file


def test_only_the_first_seeds_are_kept(folder: Path) -> None:
    for seed in (noise.KEPT_SEEDS - 1, noise.KEPT_SEEDS, 12345):
        noise.table(seed, 1024)
    assert [p.name.split("-")[0] for p in folder.glob("*.bin")] == [f"seed{noise.KEPT_SEEDS - 1}"]


def test_no_cache_keeps_nothing(folder: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ETROBO_DSL_NO_CACHE", "1")
    assert len(noise.table(0, 1024)) == 1024
    assert not folder.exists() or not list(folder.iterdir())
