"""``fit-robot`` on device traces: the drive fitted to the counted encoder angles.

The runs here are made with the simulator through its device port, written as
``run --trace`` writes them (the tick's reading, the powers that answer it, the
encoder angles as read), so they need neither the etrobo-python library nor UDP;
tests/devices/test_etrobo_runlog.py fits a run made through the real library.
"""

from __future__ import annotations

import pytest
import yaml

from etrobo_dsl.tracefile import Trace, TraceRecorder
from tests.cli.conftest import ROOT

pytest.importorskip("scipy")
pytest.importorskip("pymunk")

#: the hidden profile: the shipped hackev with its motor moved 12-25 %
HIDDEN = {"no_load_rpm": 150.0, "time_constant_s": 0.075}


def _hidden() -> "RobotProfile":  # noqa: F821
    from etrobo_dsl.robot import RobotProfile

    data = yaml.safe_load((ROOT / "etrobo_dsl/data/robots/hackev.yaml").read_text(encoding="utf-8"))
    data["motor"].update(HIDDEN)
    return RobotProfile("hackev", data)


def _powers(t: float) -> tuple[float, float]:
    """Steps of power and a turn: 0.2 s still, 40 %, 70 %, a 20/60 turn, still (0.6 m)."""
    for until, left, right in ((0.2, 0, 0), (0.8, 40, 40), (1.2, 70, 70), (1.7, 20, 60), (2.5, 0, 0)):
        if t < until:
            return left, right
    return 0.0, 0.0


def _device_run(*, link: int = 0, straight_s: float = 0.0) -> Trace:
    """A run written as ``run --trace`` writes it; the powers reach the motors ``link``
    periods later than on the etrobo-python simulator backend (a slower link).
    ``straight_s``: instead of the steps, 50 % straight on into the obstacle ahead."""
    from etrobo_dsl.sim import Simulator
    from etrobo_dsl.sim.geometry import Pose

    sim = Simulator(course="grid", robot=_hidden(), start=Pose(200.0, 900.0, 2.0))  # 1.26 m from area II's block
    rec = TraceRecorder({"battery_v": sim.conditions.battery_v, "timing": {}})
    queue = [(0.0, 0.0)] * link
    while sim.t < (straight_s or 2.5) - 1e-9:
        r = sim.read()
        left, right = (50.0, 50.0) if straight_s and r.t_s >= 0.2 else _powers(r.t_s)
        rec.row(r.t_s, 0, 0, 0, r.light_raw, r.sonar_cm, left, right, r.steer_deg, 0.0)
        rec.extra("enc_left_deg", r.enc_left_deg)
        rec.extra("enc_right_deg", r.enc_right_deg)
        queue.append((left, right))
        sim.write(*queue.pop(0), 0.0)
        sim.sync()
    return rec.to_trace()


def _fit(trace: Trace) -> tuple[dict[str, float], list[str]]:
    from etrobo_dsl.fit_robot import fit_profile
    from etrobo_dsl.robot import load_robot

    notes: list[str] = []
    fitted = fit_profile(load_robot("hackev"), [trace], notes)
    return {f.key: f.value for f in fitted if f.section == "motor"}, notes


@pytest.mark.parametrize("link", [0, 1])
def test_the_motor_and_the_delay_are_fitted_from_the_counted_angles(link: int) -> None:
    fitted, notes = _fit(_device_run(link=link))
    for key, value in HIDDEN.items():
        assert fitted[key] == pytest.approx(value, rel=0.05), (key, fitted)
    (drive,) = [n for n in notes if n.startswith("drive:")]
    assert f"the wheels {1 + link} period(s) after the reading" in drive, drive


def test_the_residual_singles_out_the_delay() -> None:
    """At the hidden profile, the residual at the run's delay is well below the others'."""
    import math

    from etrobo_dsl.fit_encoders import DELAYS, EncoderFit
    from etrobo_dsl.fit_robot import _Setup

    setup = _Setup(_hidden())
    fit = EncoderFit(setup, [_device_run()])
    v0 = HIDDEN["no_load_rpm"] / 60.0 * 2 * math.pi * setup.r_wheel
    rms = {d: float((fit.residual([v0, HIDDEN["time_constant_s"]], d) ** 2).mean() ** 0.5) for d in DELAYS}
    assert min(rms, key=rms.__getitem__) == 1, rms
    assert all(rms[d] > 2 * rms[1] for d in DELAYS if d != 1), rms


def test_a_blocked_robot_is_left_out() -> None:
    """50 % straight on into a block: the rows against it (encoders still under power)
    are left out, and the model restarts from standstill."""
    from etrobo_dsl.fit_encoders import EncoderFit
    from etrobo_dsl.fit_robot import _Setup

    trace = _device_run(straight_s=6.0)
    fit = EncoderFit(_Setup(_hidden()), [trace])
    assert fit._blocked[1][0].sum() > 100  # more than a second against the block
    fitted, _notes = _fit(trace)
    for key, value in HIDDEN.items():
        assert fitted[key] == pytest.approx(value, rel=0.05), (key, fitted)


def test_a_damaged_device_trace_is_a_usage_error(tmp_path: "Path", capsys: pytest.CaptureFixture[str]) -> None:  # noqa: F821
    """An encoder column of the wrong length is refused when read, with its name; a
    power that is not a number leaves the trace nothing to fit the drive from."""
    import json

    import numpy as np

    from tests.cli.conftest import run_cli

    trace = _device_run()
    meta = {"format": "etrobo-dsl-trace", "version": 1, "meta": trace.meta, "labels": trace.labels, "events": []}
    cut = {**trace.columns, "enc_left_deg": trace["enc_left_deg"][:-5]}
    nan = {**trace.columns, "left_pct": np.where(np.arange(len(trace)) == 50, np.nan, trace["left_pct"])}
    for name, cols, message in (("cut.npz", cut, "damaged trace file: column enc_left_deg has 245 rows, but t_s has 250"),
                                ("nan.npz", nan, "too few usable rows to fit the drive")):
        path = tmp_path / name
        np.savez(path, meta_json=np.array(json.dumps(meta)), **cols)
        got = run_cli(["fit-robot", str(path), "--robot", "hackev", "-o", str(tmp_path / "f.yaml")], capsys)
        assert got.code == 2 and message in got.err and "Traceback" not in got.text, got.text
        assert not (tmp_path / "f.yaml").exists()
