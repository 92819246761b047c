"""The tutorial sequence in examples/: each step lints clean and does what it says."""

from __future__ import annotations

import sys
from importlib.metadata import EntryPoint
from pathlib import Path
from typing import Any, Iterator

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.lang import load_file

pytest.importorskip("pymunk")

from etrobo_dsl.simulate import simulate  # noqa: E402

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PLUGIN = EXAMPLES / "04_custom_primitive"


def _lint(capsys: pytest.CaptureFixture[str], *paths: Path) -> str:
    code = main(["lint", *map(str, paths)])
    out = capsys.readouterr().out
    assert code == 0, out
    return out


def _difficult(result: dict[str, Any]) -> dict[str, dict[str, Any]]:
    return {s["name"]: s for s in result["sections"] if s["kind"] == "difficult"}


def test_01_line_trace_laps_the_oval(capsys: pytest.CaptureFixture[str]) -> None:
    _lint(capsys, EXAMPLES / "01_line_trace.etr")
    r = simulate(EXAMPLES / "01_line_trace.etr")
    assert r["failure"] is None and r["completed"]  # through the goal gate
    assert r["run_time_s"] < 30.0


def test_02_sections_twins_and_budgets(capsys: pytest.CaptureFixture[str]) -> None:
    etr, yml = EXAMPLES / "02_sections.etr", EXAMPLES / "02_sections.yaml"
    _lint(capsys, etr, yml)
    assert load_file(etr).strategy == load_file(yml).strategy
    r = simulate(etr)
    assert r["failure"] is None and r["completed"]
    plan = [s for s in r["sections"] if s["kind"] == "plan"]
    assert [s["name"] for s in plan] == ["straight_1", "curve_1", "straight_2", "curve_2"]
    assert [s["budget_met"] for s in plan if s["budget_s"]] == [True, True]
    # faster than the single-profile lap of tutorial 1
    assert r["run_time_s"] < simulate(EXAMPLES / "01_line_trace.etr")["run_time_s"]


def test_03_state_machine_climbs_the_step(capsys: pytest.CaptureFixture[str]) -> None:
    _lint(capsys, EXAMPLES / "03_state_machine.etr")
    r = simulate(EXAMPLES / "03_state_machine.etr", events=True)
    assert r["failure"] is None and r["end_reason"] == "plan_complete"
    assert _difficult(r)["step"]["cleared"]
    states = [e["name"] for e in r["events"] if e["kind"] == "state_enter"]
    # the reusable sub-machine ran twice, each time as its own instance
    assert sum(1 for s in states if s.endswith("/pause/hold")) == 2
    assert "board/failed" not in states


@pytest.fixture
def creep_plugin(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    """The example package as if pip-installed: importable, with its entry point."""
    import etrobo_dsl.catalog as catalog

    monkeypatch.syspath_prepend(str(PLUGIN))
    ep = EntryPoint(name="creep", value="etrobo_creep:primitives", group=catalog.ENTRY_POINT_GROUP)
    real = catalog.entry_points

    def fake(**kw: Any) -> Any:
        found = list(real(**kw))
        return found + [ep] if kw.get("group") == catalog.ENTRY_POINT_GROUP else found

    monkeypatch.setattr(catalog, "entry_points", fake)
    monkeypatch.setattr(catalog, "_DEFAULT", None)
    yield
    catalog.USER_IMPLEMENTATIONS.pop("creep", None)
    sys.modules.pop("etrobo_creep", None)


def test_04_custom_primitive_through_the_entry_point(creep_plugin: None,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    from etrobo_dsl.catalog import USER_IMPLEMENTATIONS, default_catalog

    prim = default_catalog().get("creep")
    assert prim is not None and prim.completes
    assert USER_IMPLEMENTATIONS["creep"].__name__ == "Creep"
    _lint(capsys, PLUGIN / "creep_demo.etr")
    r = simulate(PLUGIN / "creep_demo.etr", events=True)
    assert r["failure"] is None and r["completed"]
    ease = next(s for s in r["sections"] if s["name"] == "ease_off")
    assert ease["cleared"] and ease["end_s"] > 0.2  # 100 mm at 25 % takes a while


def test_04_without_the_package_creep_is_unknown(monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    import etrobo_dsl.catalog as catalog

    monkeypatch.setattr(catalog, "_DEFAULT", None)
    if catalog.default_catalog().get("creep") is not None:
        pytest.skip("etrobo-creep is installed in this environment")
    code = main(["lint", str(PLUGIN / "creep_demo.etr")])
    out = capsys.readouterr().out
    assert code == 1 and "creep" in out


def test_05_sweep_command_in_the_tutorial_runs(capsys: pytest.CaptureFixture[str]) -> None:
    text = (EXAMPLES / "05_sweep.md").read_text(encoding="utf-8")
    line = next(ln for ln in text.splitlines() if ln.startswith("$ etrobo-dsl sweep "))
    argv = line[2:].split()[1:]
    # the documented command, smaller: 2 trials per setting, one worker
    argv = [a for a in argv]
    argv[argv.index("-n") + 1] = "2"
    code = main(argv + ["--workers", "1"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "on_board=" in out


def test_06_spike_laps_the_oval_and_climbs_the_step(capsys: pytest.CaptureFixture[str],
                                                    tmp_path: Path) -> None:
    etr = EXAMPLES / "06_spike.etr"
    _lint(capsys, etr)
    assert load_file(etr).strategy.robot == "spike"
    r = simulate(etr, events=True)
    assert r["failure"] is None and r["completed"]  # one lap, through the goal gate
    assert _difficult(r)["step"]["cleared"]
    # the same plan with a trike's steer= is refused at the argument
    bad = tmp_path / "steer.etr"
    bad.write_text(etr.read_text(encoding="utf-8").replace(
        "do climb_step()", "do drive(steer=10 deg, left=50 %, right=50 %, distance=100 mm)"),
        encoding="utf-8")
    assert main(["lint", str(bad)]) == 1
    out = capsys.readouterr().out
    assert "E109" in out and "steer=" in out and "spike turns by wheel speeds" in out


def test_07_official_simulator_robot_laps_the_oval(capsys: pytest.CaptureFixture[str]) -> None:
    """Tutorial 7 (hackev) in our simulator; tests/devices/test_etrobo_python.py runs the
    same file through etrobo-python against sim-server."""
    etr = EXAMPLES / "07_official_simulator.etr"
    _lint(capsys, etr)
    assert load_file(etr).strategy.robot == "hackev"
    r = simulate(etr, events=True)
    assert r["failure"] is None and r["end_reason"] == "plan_complete"
    assert r["sim_time_s"] > 13.0  # a whole lap of the 6 m oval at half power
