"""The R and L strategies for the two-wheel `spike` robot (strategies/spike_*_course.etr):
lint clean, no trike-only usage, and on the default seed every difficult section
cleared (the randomized trial rates are in the README, from `etrobo-dsl trials`)."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.lang import load_file

pytest.importorskip("pymunk")

from etrobo_dsl.simulate import simulate  # noqa: E402

STRATEGIES = Path(__file__).resolve().parents[2] / "strategies"
RUNS = [("spike_r_course.etr", "R", 35.0), ("spike_l_course.etr", "L", 60.0)]


@pytest.mark.parametrize("name, course, run_s", RUNS)
def test_spike_strategy_clears_every_section(name: str, course: str, run_s: float,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    path = STRATEGIES / name
    assert main(["lint", str(path)]) == 0
    out = capsys.readouterr().out
    assert "warning" not in out.lower(), out
    st = load_file(path).strategy
    assert st is not None and st.robot == "spike" and st.course == course
    assert "steer=" not in path.read_text(encoding="utf-8").split("\nplan {", 1)[1]
    r = simulate(path, seed=0)
    difficult = [s for s in r["sections"] if s["kind"] == "difficult"]
    assert len(difficult) == 3 and all(s["cleared"] for s in difficult), \
        [(s["name"], s["why"]) for s in difficult]
    assert r["failure"] is None and r["completed"] and r["run_time_s"] <= run_s
