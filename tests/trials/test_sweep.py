"""Sweep grids: ranges with units, lists, bad syntax; the table and the plot."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.errors import UsageError
from etrobo_dsl.trials.executor import LocalExecutor
from etrobo_dsl.trials.plot import plot_sweep
from etrobo_dsl.trials.runner import run_trials
from etrobo_dsl.trials.spec import make_trials
from etrobo_dsl.trials.sweep import (format_sweep, grid_points, parse_grid, shown_sections,
                                     sweep_json, sweep_rows)

import trial_fakes

STRATEGY = Path(__file__).parent / "data" / "tiny.etr"


@pytest.mark.parametrize(
    ("spec", "values", "numbers"),
    [
        ("back_up=0mm..40mm:5mm", ["0 mm", "5 mm", "10 mm", "15 mm", "20 mm", "25 mm", "30 mm",
                                   "35 mm", "40 mm"], [0, 5, 10, 15, 20, 25, 30, 35, 40]),
        ("wait=0s..1.5s:0.5s", ["0 s", "0.5 s", "1 s", "1.5 s"], [0, 0.5, 1, 1.5]),
        ("back_up=0 mm .. 3 cm : 1 cm", ["0 mm", "10 mm", "20 mm", "30 mm"], [0, 10, 20, 30]),
        ("turn=50deg..56deg:4deg", ["50 deg", "54 deg"], [50, 54]),  # STOP off the step: not reached
        ("kp=0.1..0.3:0.1", ["0.1", "0.2", "0.3"], [0.1, 0.2, 0.3]),
        ("wait=0s,0.5s,1s,1.5s", ["0s", "0.5s", "1s", "1.5s"], [0, 0.5, 1, 1.5]),
        ("off=-10mm,1cm", ["-10mm", "1cm"], [-10, 10]),
        ("edge=left,right", ["left", "right"], None),
    ],
)
def test_grid_values(spec: str, values: list[str], numbers: list[float] | None) -> None:
    grid = parse_grid(spec)
    assert list(grid.values) == values
    if numbers is None:
        assert grid.numbers is None
    else:
        assert list(grid.numbers or ()) == pytest.approx(numbers)


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("back_up", "expected NAME=VALUES"),
        ("=5mm", "expected NAME=VALUES"),
        ("back_up=0mm..40mm", "needs a step"),
        ("back_up=0mm..40s:5mm", "units of one kind"),
        ("back_up=0mm..40mm:5", "units of one kind"),
        ("back_up=0mm..40mm:0mm", "STEP must be positive"),
        ("back_up=40mm..0mm:5mm", "STOP is below START"),
        ("back_up=0furlong..4furlong:1furlong", "unknown unit 'furlong'"),
        ("back_up=zero..40mm:5mm", "'zero' is not a number"),
        ("back_up=0mm..1m:0.001mm", "too many"),
        ("wait=0s,,1s", "empty value"),
    ],
)
def test_bad_grids_say_what_is_wrong(spec: str, message: str) -> None:
    with pytest.raises(UsageError, match=message) as info:
        parse_grid(spec)
    assert info.value.hint  # every message says how to write it right


def test_several_grids_give_the_cartesian_product() -> None:
    points = grid_points([parse_grid("a=1mm,2mm"), parse_grid("b=0s..1s:0.5s")])
    assert len(points) == 6
    assert points[0] == (("a", "1mm"), ("b", "0 s")) and points[-1] == (("a", "2mm"), ("b", "1 s"))
    with pytest.raises(UsageError, match="swept twice"):
        grid_points([parse_grid("a=1mm"), parse_grid("a=2mm")])


@pytest.fixture(scope="module")
def sweep(tmp_path_factory: pytest.TempPathFactory) -> tuple[list, list, list]:
    grids = [parse_grid("back_up=0mm..30mm:15mm")]
    points = grid_points(grids)
    trials = [t for p in points for t in make_trials(STRATEGY, 12, overrides=list(p))]
    records = run_trials(trials, fn=trial_fakes.fake_sim, executor=LocalExecutor(1), keep_records=True).records
    return grids, points, sweep_rows(points, records)


def test_sweep_table_has_a_row_per_setting(sweep: tuple[list, list, list]) -> None:
    _grids, _points, rows = sweep
    names = shown_sections(rows, None)
    assert names == ["figure_l", "completed"]
    assert [r["summary"]["n"] for r in rows] == [12, 12, 12]
    rates = [r["summary"]["sections"][0]["successes"] for r in rows]
    assert rates[1] >= max(rates[0], rates[2])  # the fake is best at 15 mm
    table = format_sweep(rows, names)
    assert "back_up=15 mm" in table and "/12" in table
    doc = sweep_json(rows, ["figure_l"])
    assert doc["points"][1]["setting"] == {"back_up": "15 mm"}
    assert set(doc["points"][1]["rates"]["figure_l"]) >= {"successes", "n", "ci_low", "ci_high"}


def test_unknown_section_is_named_with_the_choices(sweep: tuple[list, list, list]) -> None:
    with pytest.raises(UsageError, match="did you mean 'figure_l'"):
        shown_sections(sweep[2], "figure_k")


def test_sweep_plot_is_written(sweep: tuple[list, list, list], tmp_path: Path) -> None:
    grids, _points, rows = sweep
    out = plot_sweep(tmp_path / "sweep.png", grids, rows, ["figure_l", "completed"], title="tiny")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out.stat().st_size > 5000


def test_sweep_plot_of_two_grids_and_words(tmp_path: Path) -> None:
    grids = [parse_grid("edge=left,right"), parse_grid("back_up=10mm,20mm")]
    points = grid_points(grids)
    trials = [t for p in points for t in make_trials(STRATEGY, 3, overrides=list(p))]
    rows = sweep_rows(points, run_trials(trials, fn=trial_fakes.fake_sim, executor=LocalExecutor(1), keep_records=True).records)
    out = plot_sweep(tmp_path / "two.svg", grids, rows, ["figure_l"])
    assert b"<svg" in out.read_bytes()[:500]


def test_a_sweep_streams_its_records_into_one_summary_per_setting(tmp_path: Path) -> None:
    from etrobo_dsl.trials.sweep import PointTallies

    points = grid_points([parse_grid("back_up=0mm..30mm:15mm")])
    trials = [t for p in points for t in make_trials(STRATEGY, 8, overrides=list(p))]
    tallies = PointTallies(points)
    out = tmp_path / "sweep.jsonl"
    run_trials(trials[:10], fn=trial_fakes.flaky_sim, executor=LocalExecutor(2), out=out)
    report = run_trials(trials, fn=trial_fakes.flaky_sim, executor=LocalExecutor(2), out=out,
                        resume=True, tally=tallies)
    assert report.tally is tallies and tallies.total == len(trials)
    from etrobo_dsl.trials.store import load_results

    final = load_results(out).records
    assert tallies.rows() == sweep_rows(points, [final[t.key] for t in trials])
    assert [r["summary"]["n"] + r["summary"]["errors"] for r in tallies.rows()] == [8, 8, 8]
