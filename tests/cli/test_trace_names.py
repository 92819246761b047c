"""``sim --trace NAME`` writes exactly NAME (whatever its suffix) and ``plot NAME`` reads it."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.sim import Simulator
from etrobo_dsl.tracefile import load_trace

from .conftest import SHORT, run_cli


def _names(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_sim_writes_the_trace_under_exactly_the_given_name_and_plot_reads_it(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    trace = tmp_path / "r.trace"
    got = run_cli(["sim", str(SHORT), "--trace", str(trace)], capsys)
    assert got.code == 0, got.err
    assert _names(tmp_path) == ["r.trace"]  # not r.trace.npz, no temporary file left
    assert len(load_trace(trace)) > 0
    picture = tmp_path / "r.png"
    got = run_cli(["plot", str(trace), "-o", str(picture)], capsys)
    assert got.code == 0, got.err
    assert picture.stat().st_size > 10_000


@pytest.mark.parametrize("name", ["run", "run.trace", "run.npz"])
def test_save_keeps_the_name(tmp_path: Path, name: str) -> None:
    rec = Simulator("oval", seed=1).record()
    rec.row(0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0)
    assert rec.save(tmp_path / name) == tmp_path / name
    assert _names(tmp_path) == [name]
    assert list(load_trace(tmp_path / name)["x_mm"]) == [1.0]


def test_plot_points_to_a_trace_an_earlier_version_named_with_npz(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rec = Simulator("oval", seed=1).record()
    rec.save(tmp_path / "r.trace.npz")
    got = run_cli(["plot", str(tmp_path / "r.trace")], capsys)
    assert got.code == 2 and "not found" in got.err
    assert "r.trace.npz" in got.err and "Traceback" not in got.err
