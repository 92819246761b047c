"""``robustness``: a probe stops once its first trials decide it, robot-profile
assumptions as items, YAML literals, the Dask engine and the plot."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from etrobo_dsl.cli.main import main
from etrobo_dsl.errors import CourseError
from etrobo_dsl.lang import load_text
from etrobo_dsl.robot import load_robot, with_values
from etrobo_dsl.trials.robot_items import assumptions, profile_text, robot_items
from etrobo_dsl.trials.robustness import (check_rewrite, collect_items, decisive, format_value, judge,
                                          rewrite_literal, verdict)
from etrobo_dsl.trials.executor import LocalExecutor
from etrobo_dsl.trials.runner import run_trials
from etrobo_dsl.trials.spec import Trial, comparable, make_trials

from test_robustness import STRATEGY

ROOT = Path(__file__).resolve().parents[2]


def _record(i: int, completed: bool, cleared: tuple[bool, ...]) -> dict[str, Any]:
    return {"trial": i, "status": "ok", "completed": completed, "reason_key": "ok" if completed else "x",
            "reason": "" if completed else "fell", "result_time_s": 10.0,
            "sections": [{"name": f"s{j}", "kind": "difficult", "cleared": c, "why": "w"}
                         for j, c in enumerate(cleared)]}


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.booleans(), st.booleans(), st.booleans()), min_size=1, max_size=12),
       st.sampled_from([0.5, 0.8, 0.9, 1.0]))
def test_an_early_verdict_is_the_verdict_of_every_trial(runs: list[tuple[bool, bool, bool]],
                                                        target: float) -> None:
    records = [_record(i, *r[:1], r[1:]) for i, r in enumerate(runs)]
    full = judge(records, target)[0]
    for k in range(1, len(records) + 1):
        early = verdict(records[:k], len(records), target)
        assert early is None or early == full
    k = decisive(records, len(records), target)
    assert verdict(records[:k], len(records), target) in (None, full)


def test_two_failures_of_ten_decide_a_failure_at_90_percent() -> None:
    ok, bad = _record(0, True, (True,)), _record(1, False, (True,))
    assert verdict([ok, bad], 10, 0.9) is None  # one failure may still be 9/10
    assert verdict([ok, bad, bad], 10, 0.9) is False
    assert verdict([ok] * 8, 10, 0.9) is None and verdict([ok] * 9, 10, 0.9) is True
    assert decisive([ok, bad, bad, ok, ok], 10, 0.9) == 3
    # a section failing in one trial and another section in another: 90 % each, a pass
    split = [_record(0, True, (False, True)), _record(1, True, (True, False))]
    assert verdict(split, 10, 0.9) is None and verdict(split + [ok] * 0, 2, 0.5) is True


def counting_fn(trial: Trial) -> dict[str, Any]:
    """A trial that fails from trial 1 on (picklable: module level)."""
    return _record(trial.index, trial.index == 0, (trial.index == 0,))


def test_run_trials_stops_when_the_first_records_decide(tmp_path: Path) -> None:
    strategy = tmp_path / "s.etr"
    strategy.write_text("strategy s\n", encoding="utf-8")
    trials = make_trials(strategy, 10)
    out = tmp_path / "r.jsonl"
    one = LocalExecutor(1)  # in this process, in trial order
    report = run_trials(trials, fn=counting_fn, out=out, executor=one,
                        until=lambda first: verdict(first, 10, 0.9) is not None)
    assert report.stopped and report.ran == 3  # trials 1 and 2 fail: decided
    assert len(out.read_text().splitlines()) == 3
    again = run_trials(trials, fn=counting_fn, out=out, resume=True, executor=one,
                       until=lambda first: verdict(first, 10, 0.9) is not None)
    assert again.ran == 0 and again.stopped and len(again.records) == 3
    whole = run_trials(trials, fn=counting_fn, executor=one)
    assert whole.ran == 10 and not whole.stopped


PROFILE = """name: t
geometry:
  wheel_diameter_mm: 81.6    # measured
  tread_mm: 150              # assumption (unpublished)
  caster_mm: 0               # assumption
motor:
  time_constant_s: 0.06      # Assumption: first-order response
  label: slow                # assumption, but not a number
sim:                         # every value here is an assumption
  body_mm: 60
  inner:
    surge_pct: 90
devices:
  nxt:
    period_ms: 50            # assumption: not simulated
"""


def test_assumptions_are_the_numbers_a_comment_marks() -> None:
    assert assumptions(PROFILE) == [("geometry.tread_mm", 150.0), ("motor.time_constant_s", 0.06),
                                    ("sim.body_mm", 60.0), ("sim.inner.surge_pct", 90.0)]
    shipped = dict(assumptions(profile_text("nxtrike")))
    assert shipped["motor.time_constant_s"] == 0.06 and "geometry.wheel_diameter_mm" not in shipped
    items = robot_items(None, "x.etr", "nxtrike")
    tc = next(it for it in items if it.name == "robot:motor.time_constant_s")
    assert (tc.low, tc.high, tc.kind) == (pytest.approx(0.03), pytest.approx(0.09), "robot")


def test_robot_values_move_a_copy_and_are_part_of_the_trial(tmp_path: Path) -> None:
    nominal = load_robot("nxtrike")
    moved = with_values(nominal, {"motor.time_constant_s": 0.08})
    assert moved.section("motor")["time_constant_s"] == 0.08
    assert nominal.section("motor")["time_constant_s"] == 0.06
    with pytest.raises(CourseError, match="motor.nope is not a number"):
        with_values(nominal, {"motor.nope": 1.0})
    strategy = tmp_path / "s.etr"
    strategy.write_text("strategy s\n", encoding="utf-8")
    plain = make_trials(strategy, 1)[0]
    robot = make_trials(strategy, 1, robot_values=[("motor.time_constant_s", 0.08)])[0]
    assert plain.key != robot.key and plain.robot_values == ()


def _oval(tmp_path: Path, robot: str = "nxtrike", name: str = "lap.etr") -> Path:
    path = tmp_path / name
    path.write_text(STRATEGY.replace("LIMIT", "50").replace("robot nxtrike", f"robot \"{robot}\"" if "." in robot else f"robot {robot}"),
                    encoding="utf-8")
    return path


def test_only_the_simulated_robot_moves(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # a team's profile claims its wheel is an assumption; a smaller real wheel covers less
    # ground than the program's odometry counts, and the lap ends before the goal gate
    nxt = profile_text("nxtrike").replace("wheel_diameter_mm: 81.6    # docs/facts.md: rear wheel 81.6 mm",
                                          "wheel_diameter_mm: 81.6    # assumption: measure yours")
    (tmp_path / "mine.yaml").write_text(nxt, encoding="utf-8")
    path = _oval(tmp_path, "mine.yaml")
    plot = tmp_path / "w.png"
    argv = ["robustness", str(path), "-n", "2", "--workers", "2", "--items",
            "robot:geometry.wheel_diameter_mm", "--robot-span", "0.2", "--format", "json",
            "--plot", str(plot)]
    assert main(argv) == 0
    row = json.loads(capsys.readouterr().out)["items"][0]
    assert row["kind"] == "robot" and row["value"] == 81.6
    assert 70 < row["low"] < 81.6 and "goal gate" in row["beyond_low"]
    assert row["high"] == pytest.approx(81.6 * 1.2) and row["high_is_range_end"]
    assert "search limit" in row["beyond_high"]
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_yaml_literals_are_rewritten_at_their_span() -> None:
    for f in sorted((ROOT / "strategies").glob("*_course.yaml")):
        text = f.read_text(encoding="utf-8")
        items = [it for it in collect_items(load_text(text, str(f)).strategy, str(f)) if it.kind == "literal"]
        assert len(items) > 30
        for it in items:
            value = round(it.value * 1.1 + 1.25, 6)
            new = rewrite_literal(text, it.span, format_value(value, it.unit))
            assert check_rewrite(new, str(f), it, value) is None, it.name


def _yaml_twin(etr: Path) -> Path:
    from etrobo_dsl.lang.writer_yaml import write_yaml

    yml = etr.with_suffix(".yaml")
    yml.write_text(write_yaml(load_text(etr.read_text(), str(etr)).strategy), encoding="utf-8")
    return yml


def _literal_where(path: Path, value: float) -> str:
    strategy = load_text(path.read_text(), str(path)).strategy
    it = next(i for i in collect_items(strategy, str(path)) if i.kind == "literal" and i.value == value)
    return it.name.rsplit(":", 2)[1] + ":" + it.name.rsplit(":", 2)[2]


def _report(argv: list[str], capsys: pytest.CaptureFixture[str]) -> dict[str, Any]:
    assert main(["robustness", *argv, "--format", "json"]) == 0
    return json.loads(capsys.readouterr().out)["items"][0]  # type: ignore[no-any-return]


def _same(row: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in row.items() if k != "item"}


def test_a_literal_has_the_same_window_in_both_syntaxes(tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    etr = _oval(tmp_path)
    etr.write_text(etr.read_text().replace("lap_end = 6050 mm", "lap_end = 5658 mm"))
    yml = _yaml_twin(etr)
    rows = [_report([str(p), "-n", "2", "--workers", "2", "--search-limit", "4",
                     "--items", _literal_where(p, 50.0)], capsys) for p in (etr, yml)]
    assert rows[0]["item"].startswith(str(yml.with_suffix(".etr")))
    assert rows[1]["item"].startswith(str(yml)) and rows[0]["low"] <= 50 < rows[0]["high"]
    assert "goal gate" in rows[0]["beyond_low"] and rows[0]["high_is_range_end"]
    assert _same(rows[0]) == _same(rows[1])


def test_dask_gives_the_records_and_the_report_of_the_local_pool(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("distributed")
    from etrobo_dsl.trials.executor import DaskExecutor

    calls = []
    run = DaskExecutor.run
    monkeypatch.setattr(DaskExecutor, "run", lambda self, fn, trials: calls.append(1) or run(self, fn, trials))
    path = _oval(tmp_path)
    path.write_text(path.read_text().replace("lap_end = 6050 mm", "lap_end = 5680 mm"))
    base = [str(path), "-n", "2", "--items", "lap_end", "--search-limit", "4"]
    local = _report([*base, "--workers", "1", "--out", str(tmp_path / "local.jsonl")], capsys)
    dask = _report([*base, "--workers", "2", "--engine", "dask", "--out", str(tmp_path / "dask.jsonl")],
                   capsys)
    assert dask == local and "goal gate" in local["beyond_low"]
    assert len(calls) >= 3  # the probes ran on the cluster

    def records(name: str) -> dict[str, Any]:
        lines = (tmp_path / name).read_text().splitlines()
        return {r["key"]: comparable(r) for r in map(json.loads, lines)}

    ran_local, ran_dask = records("local.jsonl"), records("dask.jsonl")
    common = ran_local.keys() & ran_dask.keys()
    assert len(common) >= local["trials_now"] + sum(p["trials"] for p in local["probes"])
    assert all(ran_local[k] == ran_dask[k] for k in common)


def test_matplotlib_is_imported_only_for_a_plot(tmp_path: Path) -> None:
    path = _oval(tmp_path)
    code = ("import sys; from etrobo_dsl.cli.main import main; "
            f"main(['robustness', {str(path)!r}, '-n', '1', '--workers', '1', '--items', 'lap_end', "
            "'--robot-span', '0.1']); print('PLOT' if 'matplotlib' in sys.modules else 'NONE')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                         cwd=ROOT, check=False)
    assert out.stdout.strip().endswith("NONE"), out.stderr


def test_bad_plot_and_span_are_usage_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _oval(tmp_path)
    assert main(["robustness", str(path), "--plot", str(tmp_path / "w.txt")]) == 2
    assert "expected a .png" in capsys.readouterr().err
    assert main(["robustness", str(path), "--robot-span", "1.5"]) == 2
    assert not (tmp_path / "w.txt").exists()


def test_every_item_at_its_value_is_the_nominal_run_but_a_set_param(tmp_path: Path) -> None:
    import argparse

    from etrobo_dsl.cli.cmd_robustness import Prober
    from etrobo_dsl.trials.robustness import Item

    path = _oval(tmp_path)
    prober = Prober(argparse.Namespace(resume=False), path, [("lap_end", "6000mm")], (), None, tmp_path)
    nominal = (path.read_text(), [("lap_end", "6000mm")], ())
    assert prober._setting(Item("x.etr:18:40", "literal", 50.0, "mm"), 50.0) == nominal
    assert prober._setting(Item("robot:motor.time_constant_s", "robot", 0.06, None), 0.06) == nominal
    # the user's --set of the probed param is replaced by the value probed, its default too
    assert prober._setting(Item("lap_end", "param", 6050.0, "mm"), 6050.0)[1] == [("lap_end", "6050mm")]
    assert prober._setting(Item("robot:motor.time_constant_s", "robot", 0.06, None), 0.07)[2] == (
        ("motor.time_constant_s", 0.07),)


def test_a_step_back_to_zero_is_written_as_zero_not_minus_zero() -> None:
    value = 6.0 - 0.6 * 10  # -8.9e-16: what the search computes for a 6 s literal
    assert format_value(value, "s") == "0 s"
    assert format_value(-0.0, "mm") == "0 mm" and format_value(0.25, "s") == "0.25 s"
