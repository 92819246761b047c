"""Determinism, the trace file and the plot command."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from etrobo_dsl.cli.main import main
from etrobo_dsl.sim import Simulator
from etrobo_dsl.tracefile import COLUMNS, load_trace
from tests.sim.drive import trace


def _run(seed: int) -> dict[str, np.ndarray]:
    sim = Simulator("oval", seed=seed, randomize="all")
    rec = sim.record()
    trace(sim, 50, 4.0, gain=80.0)
    return rec.columns()


def test_same_seed_same_trace_other_seed_differs() -> None:
    a, b, c = _run(3), _run(3), _run(4)
    assert all(np.array_equal(a[k], b[k]) for k in COLUMNS)
    assert not np.array_equal(a["light_raw"], c["light_raw"])


def test_trace_round_trip_and_plot(tmp_path: Path) -> None:
    sim = Simulator("oval", seed=1)
    rec = sim.record(every=2)
    sim.set_label("section straight")
    trace(sim, 50, 1.0, gain=80.0)
    sim.set_label("section curve")
    sim.mark(sim.read().t_s, "state", "curve entered", "oval.etr:3:1")
    trace(sim, 50, 1.0, gain=80.0)
    path = rec.save(tmp_path / "run")
    loaded = load_trace(path)
    assert len(loaded) == len(rec) == 250
    assert loaded.labels == ["", "section straight", "section curve"]
    assert set(loaded.label_names()) == {"section straight", "section curve"}
    assert loaded.events[0].source == "oval.etr:3:1" and loaded.meta["course"] == "oval"
    assert np.array_equal(loaded["x_mm"], rec.columns()["x_mm"])
    out = tmp_path / "run.png"
    assert main(["plot", str(path), "-o", str(out)]) == 0
    assert out.stat().st_size > 10_000


def test_plot_of_a_missing_trace_is_a_clean_error(tmp_path: Path, capsys) -> None:
    assert main(["plot", str(tmp_path / "none.npz")]) == 2
    assert "not found" in capsys.readouterr().err


def test_plot_of_a_file_that_is_not_a_trace_is_a_clean_error(tmp_path: Path, capsys) -> None:
    bad = tmp_path / "bad.npz"
    bad.write_text("not a trace", encoding="utf-8")
    assert main(["plot", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "not an etrobo-dsl trace file" in err and "Traceback" not in err
