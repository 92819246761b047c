"""Hardware-in-the-loop rehearsal: real python-ev3dev2 on the fake sysfs tree, the simulator as the robot."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.rehearsal import Rehearsal
from etrobo_dsl.robot import load_robot
from etrobo_dsl.tracefile import load_trace

STRATEGY = str(Path(__file__).parent / "data" / "oval_ev3.etr")


def test_line_trace_around_the_oval_through_ev3dev2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from etrobo_dsl.cli.cmd_run import _checked
    from etrobo_dsl.devices.failsafe import FailSafe
    from etrobo_dsl.runtime import bind

    strategy, overrides = _checked(STRATEGY, [])
    profile = load_robot("ev3")
    rehearsal = Rehearsal("oval", profile)
    device = rehearsal.device()
    with FailSafe(device) as safe:
        result = bind(strategy, overrides=overrides, robot=profile, check=False).run(safe, time_limit_s=40)
    fake = rehearsal.fake
    score = rehearsal.score()
    assert result.end_reason == "plan_complete"
    assert score["completed"], rehearsal.sim.failure  # through the goal gate, no course-out
    assert rehearsal.sim.failure is None
    # the real library path carried the run: duty cycles written by ev3dev2, every tick
    duties = [e for e in fake.events("outB") if e.attribute == "duty_cycle_sp"]
    assert len(duties) > 500
    assert result.calibration["white"] - result.calibration["black"] > 40  # EV3 reflect: lighter = larger
    assert all(fake.is_stopped(p) for p in ("outA", "outB", "outC"))
    timing = device.timing()
    assert timing["ticks"] == result.ticks and timing["deadlines_missed"] == 0
    # the loop time is the adapter code path's wall time, not the simulated clock's 0
    assert 0.0 < timing["mean_loop_ms"] <= timing["max_loop_ms"]
    device.close()


def test_run_command_rehearses_and_writes_a_plottable_trace(tmp_path: Path,
                                                           capsys: pytest.CaptureFixture[str]) -> None:
    trace = tmp_path / "hil.npz"
    code = main(["run", STRATEGY, "--device", "ev3dev", "--rehearse", "oval", "--trace", str(trace), "--yes"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "rehearsal on oval: completed" in out
    assert "deadlines missed" in out
    assert "mean 0.000 ms" not in out and "max 0.000 ms" not in out
    t = load_trace(trace)
    assert t.meta["device"] == "ev3dev" and t.meta["rehearsal"] is True
    assert t.meta["timing"]["ticks"] == len(t)
    assert t.meta["timing"]["mean_loop_ms"] > 0.0
    assert t.meta["end_reason"] == "plan_complete"
    # odometry went round: the path spans the oval and heading turned a full lap
    assert t["x_mm"].max() - t["x_mm"].min() > 1000
    assert abs(t["heading_deg"][-1] - t["heading_deg"][0]) > 300


def test_a_two_wheel_robot_rehearses_through_ev3dev2(tmp_path: Path) -> None:
    """hackev (differential, no steering motor) laps the oval through the real library."""
    from etrobo_dsl.devices.failsafe import FailSafe
    from etrobo_dsl.lang import load_file
    from etrobo_dsl.runtime import bind

    path = tmp_path / "oval_hackev.etr"
    path.write_text(Path(STRATEGY).read_text(encoding="utf-8").replace("robot ev3", "robot hackev")
                    .replace("kp=0.6, ki=0.0, kd=0.04, speed=40 %", "kp=0.4, ki=0, kd=0, speed=30 %"),
                    encoding="utf-8")
    strategy = load_file(path).strategy
    assert strategy is not None and strategy.robot == "hackev"
    profile = load_robot("hackev")
    rehearsal = Rehearsal("oval", profile)
    device = rehearsal.device()
    try:
        assert sorted(rehearsal.fake.motors) == ["outB", "outC"]  # no steering motor
        with FailSafe(device) as safe:
            result = bind(strategy, robot=profile, check=False).run(safe, time_limit_s=60)
        assert result.end_reason == "plan_complete"
        assert rehearsal.score()["completed"], rehearsal.sim.failure
        assert all(rehearsal.fake.is_stopped(p) for p in ("outB", "outC"))
    finally:
        device.close()
        rehearsal.close()
