"""``fit-robot``: a run recorded with a hidden, perturbed profile is fitted back."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from etrobo_dsl.simulate import simulate
from etrobo_dsl.tracefile import load_trace
from tests.cli.conftest import ROOT, run_cli

pytest.importorskip("scipy")

#: the hidden profile: the shipped nxtrike with these values moved 12-17 %
HIDDEN = {("motor", "no_load_rpm"): 150.0, ("motor", "time_constant_s"): 0.07,
          ("steering", "max_rate_deg_s"): 200.0}


def _record(tmp_path: Path) -> tuple[Path, Path]:
    data = yaml.safe_load((ROOT / "etrobo_dsl/data/robots/nxtrike.yaml").read_text(encoding="utf-8"))
    for (section, key), value in HIDDEN.items():
        data[section][key] = value
    hidden = tmp_path / "hidden.yaml"
    hidden.write_text(yaml.safe_dump(data), encoding="utf-8")
    trace = tmp_path / "run.trace"
    simulate(ROOT / "examples/01_line_trace.etr", robot=str(hidden), trace_path=str(trace))
    return hidden, trace


def test_fits_a_hidden_profile_back_and_reproduces_the_path(tmp_path: Path,
                                                            capsys: pytest.CaptureFixture[str]) -> None:
    _hidden, trace = _record(tmp_path)
    out = tmp_path / "fitted.yaml"
    got = run_cli(["fit-robot", str(trace), "--robot", "nxtrike", "-o", str(out)], capsys)
    assert got.code == 0, got.text
    assert "motor.time_constant_s" in got.out and "± stderr" in got.out
    fitted = yaml.safe_load(out.read_text(encoding="utf-8"))
    for (section, key), value in HIDDEN.items():
        assert fitted[section][key] == pytest.approx(value, rel=0.05), (section, key)
    assert "# fitted by etrobo-dsl fit-robot (was 170)" in out.read_text(encoding="utf-8")
    # the fitted profile drives the same path: positions at the same times within 10 mm
    # over the 6.1 m lap (measured 7.7 mm; all of it from light.black_raw, fitted from the
    # run's one calibration sample, 592 against the hidden 591: with 591 the paths agree)
    again = tmp_path / "again.trace"
    simulate(ROOT / "examples/01_line_trace.etr", robot=str(out), trace_path=str(again))
    a, b = load_trace(trace), load_trace(again)
    n = min(len(a), len(b))
    assert n > 0.95 * max(len(a), len(b))
    err = np.hypot(a["x_mm"][:n] - b["x_mm"][:n], a["y_mm"][:n] - b["y_mm"][:n])
    assert err.max() < 10.0, err.max()
    # the start profile alone does not: the fit is what closes the gap
    plain = tmp_path / "plain.trace"
    simulate(ROOT / "examples/01_line_trace.etr", trace_path=str(plain))
    c = load_trace(plain)
    m = min(len(a), len(c))
    assert np.hypot(a["x_mm"][:m] - c["x_mm"][:m], a["y_mm"][:m] - c["y_mm"][:m]).max() > 50.0


def test_bad_input_is_a_usage_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    junk = tmp_path / "junk.trace"
    junk.write_text("not a trace", encoding="utf-8")
    got = run_cli(["fit-robot", str(junk), "--robot", "nxtrike"], capsys)
    assert got.code == 2 and "not an etrobo-dsl trace file" in got.err and "Traceback" not in got.text
    got = run_cli(["fit-robot", str(tmp_path / "nope.trace"), "--robot", "nxtrike"], capsys)
    assert got.code == 2 and "not found" in got.err


def test_a_trace_without_driving_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from etrobo_dsl.tracefile import TraceRecorder

    rec = TraceRecorder({"battery_v": 9.0})
    for i in range(50):
        rec.row(i * 0.004, 0, 0, 0, 560, 255, 0, 0, 0, 0)
    path = rec.save(tmp_path / "still.trace")
    got = run_cli(["fit-robot", str(path), "--robot", "nxtrike", "-o", str(tmp_path / "f.yaml")], capsys)
    assert got.code == 2 and "too few usable rows" in got.err
    assert not (tmp_path / "f.yaml").exists()


def test_missing_scipy_names_the_extra(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                       monkeypatch: pytest.MonkeyPatch) -> None:
    _hidden, trace = _record(tmp_path)
    monkeypatch.setitem(sys.modules, "scipy", None)  # import scipy now raises ImportError
    got = run_cli(["fit-robot", str(trace), "--robot", "nxtrike"], capsys)
    assert got.code == 2 and "etrobo-dsl[fit]" in got.err


def _synthetic(noise_light: float, noise_sonar: float, seed: int = 1) -> "Trace":
    """A recorded run made by hand: 0.5 s standing on white, then 4 s closing on a wall."""
    from etrobo_dsl.tracefile import TraceRecorder

    rng = np.random.default_rng(seed)
    rec = TraceRecorder({"battery_v": 9.0})
    sonar = 255.0
    for i in range(1125):
        t = (i + 1) * 0.004
        moving = t > 0.5
        d = 150.0 - 25.0 * max(0.0, t - 0.5)  # cm to the wall, 250 mm/s
        if i % 10 == 0:  # one reading per 40 ms sonar period, held in between
            sonar = float(np.clip(np.round(d + noise_sonar * rng.standard_normal()), 3, 254))
        light = float(np.round(545 + noise_light * rng.standard_normal()))
        rec.row(t, 0, 0, 0, light, sonar, 40 if moving else 0, 40 if moving else 0, 0, 250 if moving else 0)
    return rec.to_trace()


@pytest.mark.parametrize("sd", [0.6, 1.0, 2.0])
def test_sensor_noise_is_recovered(sd: float) -> None:
    from etrobo_dsl.fit_robot import fit_light, fit_sonar
    from etrobo_dsl.robot import load_robot

    robot = load_robot("nxtrike")
    traces = [_synthetic(sd, sd, seed) for seed in range(6)]
    light = {f.key: f for f in fit_light(robot, traces)}
    assert light["noise_raw"].value == pytest.approx(sd, rel=0.08)
    (sonar,) = fit_sonar(robot, traces)
    assert sonar.value == pytest.approx(sd, rel=0.08)
    assert 0 < sonar.stderr < 0.1 * sd


def test_a_device_trace_pairs_each_reading_with_the_commands_before(tmp_path: Path) -> None:
    """``run --trace`` writes the tick's reading with the commands that answer it: the
    same run in that layout fits back the same, and read as a simulated trace it does not."""
    from etrobo_dsl.fit_robot import fit_profile
    from etrobo_dsl.robot import load_robot
    from etrobo_dsl.tracefile import Trace

    _hidden, path = _record(tmp_path)
    sim = load_trace(path)
    cols = {k: v[:-1].copy() for k, v in sim.columns.items()}
    cols["left_pct"], cols["right_pct"] = sim["left_pct"][1:], sim["right_pct"][1:]
    device = Trace(cols, [], list(sim.labels), {"battery_v": 9.0, "timing": {}})
    fitted = {f.key: f.value for f in fit_profile(load_robot("nxtrike"), [device])}
    assert fitted["no_load_rpm"] == pytest.approx(150.0, rel=0.01)
    assert fitted["time_constant_s"] == pytest.approx(0.07, rel=0.01)
    notes: list[str] = []
    fit_profile(load_robot("nxtrike"), [device], notes)  # a device trace of before the encoder columns
    assert any("without encoder angles" in n and "record the run again" in n for n in notes), notes
    wrong = Trace(cols, [], list(sim.labels), {"battery_v": 9.0})
    misread = {f.key: f.value for f in fit_profile(load_robot("nxtrike"), [wrong])}
    assert misread["time_constant_s"] != pytest.approx(0.07, rel=0.05)
