"""``etrobo-dsl run``: refusals before anything moves, clear device errors, faults mid-run."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pytest
import yaml

from etrobo_dsl.cli.cmd_run import _checked, execute
from etrobo_dsl.cli.main import main
from etrobo_dsl.rehearsal import Rehearsal
from etrobo_dsl.robot import load_robot
from etrobo_dsl.tracefile import load_trace

DATA = Path(__file__).parent / "data"
STRATEGY = str(DATA / "oval_ev3.etr")

TRAIN = """strategy wait_for_train
robot ev3
plan {
  section wait_train { do stop() until train_passed }
}
"""


def test_lint_errors_refuse_before_the_device_is_touched(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.etr"
    bad.write_text(Path(STRATEGY).read_text().replace("speed=40 %", "speed=40"))  # a bare number: lint error
    code = main(["run", str(bad), "--device", "ev3dev", "--address", str(tmp_path / "no-such-tree")])
    captured = capsys.readouterr()
    assert code == 1
    assert "not run" in captured.err and "bad.etr:" in captured.out
    assert "outB" not in captured.err  # the device was never opened


def test_sensor_the_robot_lacks_on_this_backend_is_refused(tmp_path: Path,
                                                           capsys: pytest.CaptureFixture[str]) -> None:
    data = dict(load_robot("ev3").data)
    data["devices"] = {"ev3dev": {"ports": {"sonar": None}}}  # this robot has no ultrasonic sensor fitted
    profile = tmp_path / "ev3_no_sonar.yaml"
    profile.write_text(yaml.safe_dump(data))
    strategy = tmp_path / "train.etr"
    strategy.write_text(TRAIN)
    code = main(["run", str(strategy), "--device", "ev3dev", "--robot", str(profile),
                 "--address", str(tmp_path / "no-such-tree")])
    captured = capsys.readouterr()
    assert code == 1
    assert "E108" in captured.out and "sonar" in captured.out
    assert "train.etr:4:" in captured.out  # located at the condition that needs it


def test_same_strategy_passes_the_check_with_the_sonar_fitted(tmp_path: Path,
                                                              capsys: pytest.CaptureFixture[str]) -> None:
    strategy = tmp_path / "train.etr"
    strategy.write_text(TRAIN)
    code = main(["run", str(strategy), "--device", "ev3dev", "--address", str(tmp_path / "no-such-tree")])
    captured = capsys.readouterr()
    assert code == 2  # past the checks: now the (absent) device is the problem
    assert "E108" not in captured.out


def test_absent_ev3_names_the_port(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["run", STRATEGY, "--device", "ev3dev", "--address", str(tmp_path / "no-such-tree")])
    err = capsys.readouterr().err
    assert code == 2
    assert "outB" in err and "hint:" in err and "Traceback" not in err


def test_absent_nxt_names_the_address(capsys: pytest.CaptureFixture[str]) -> None:
    strategy = str(DATA / "oval_ev3.etr")
    code = main(["run", strategy, "--device", "nxt", "--robot", "nxtrike", "--address", "127.0.0.1:9"])
    err = capsys.readouterr().err
    assert code == 2
    assert "127.0.0.1:9" in err and "Traceback" not in err


def test_profile_without_a_device_section(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["run", STRATEGY, "--device", "nxt"])  # the strategy's robot is ev3: no devices.nxt
    assert code == 2
    assert "devices.nxt" in capsys.readouterr().err


def _rehearse_with(hook_at: int, action, trace: Path, box: dict) -> int:  # noqa: ANN001
    strategy, overrides = _checked(STRATEGY, [])
    profile = load_robot("ev3")
    rehearsal = box["rehearsal"] = Rehearsal("oval", profile)
    device = rehearsal.device()
    ticks = iter(range(100000))
    rehearsal.fake.hooks.append(lambda fake: action(rehearsal) if next(ticks) == hook_at else None)
    return execute(strategy, overrides, profile, device, meta={"strategy": strategy.name}, trace_path=str(trace),
                   confirm=None, time_limit_s=40, name="rehearsal")


def _all_stopped_within_a_period(fake, fault_t: float) -> None:  # noqa: ANN001
    for port in ("outA", "outB", "outC"):
        assert fake.last_command(port).value == "stop"
        assert fake.last_command(port).t_s - fault_t <= 0.010 + 1e-9  # within one 10 ms period
        assert fake.is_stopped(port)


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_signal_mid_run_stops_motors_and_keeps_the_trace(signum: int, tmp_path: Path,
                                                         capsys: pytest.CaptureFixture[str]) -> None:
    times: dict[str, float] = {}

    def fault(rehearsal: Rehearsal) -> None:
        times["fault"] = rehearsal.fake.clock()
        os.kill(os.getpid(), signum)

    box: dict = {}
    code = _rehearse_with(300, fault, tmp_path / "t.npz", box)
    assert code == 128 + signum
    _all_stopped_within_a_period(box["rehearsal"].fake, times["fault"])
    t = load_trace(tmp_path / "t.npz")
    assert 200 <= len(t) <= 300  # everything up to the fault (the hook also counts calibration ticks)
    assert t.meta["fault"] == f"stopped by {signal.Signals(signum).name}"
    assert t.meta["end_reason"] == "aborted"
    assert t.meta["timing"]["ticks"] == len(t)


def test_mechanism_exception_mid_run_stops_motors_and_keeps_the_trace(monkeypatch: pytest.MonkeyPatch,
                                                                      tmp_path: Path) -> None:
    from etrobo_dsl.mechanisms.running.line_trace import LineTrace

    calls = {"n": 0}
    step = LineTrace.step
    times: dict[str, float] = {}
    box: dict = {}

    def failing_step(self, tick):  # noqa: ANN001, ANN202
        calls["n"] += 1
        if calls["n"] == 200:
            times["fault"] = box["rehearsal"].fake.clock()
            raise ZeroDivisionError("a bug in a mechanism")
        step(self, tick)

    monkeypatch.setattr(LineTrace, "step", failing_step)
    with pytest.raises(ZeroDivisionError):
        _rehearse_with(10**9, lambda r: None, tmp_path / "t.npz", box)
    _all_stopped_within_a_period(box["rehearsal"].fake, times["fault"])
    t = load_trace(tmp_path / "t.npz")
    assert 195 <= len(t) <= 200
    assert "ZeroDivisionError" in t.meta["fault"]


def test_start_is_confirmed_before_the_first_motor_command(tmp_path: Path) -> None:
    from .conftest import Confirm

    strategy, overrides = _checked(STRATEGY, [])
    profile = load_robot("ev3")
    rehearsal = Rehearsal("oval", profile)
    device = rehearsal.device()
    asked = Confirm()
    seen: dict[str, int] = {}

    original = asked.confirmed

    def confirmed() -> bool:
        seen["duties_before_start"] = len([e for e in rehearsal.fake.events() if e.attribute == "duty_cycle_sp"])
        return original()

    asked.confirmed = confirmed  # type: ignore[method-assign]
    code = execute(strategy, overrides, profile, device, meta={}, trace_path=None, confirm=asked,
                   time_limit_s=1.0, name="rehearsal")
    assert code == 0
    assert "motors will move" in asked.shown[0]
    assert seen["duties_before_start"] == 0
