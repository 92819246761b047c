"""``fit-robot`` on etrobo-python run logs, recorded through the real library.

One run: ``etrobo-dsl run --device etrobo-python --etrobo-log --trace`` against
``sim-server`` with a hidden, perturbed hackev (30 s standing in front of an obstacle,
then 500 mm of line). The library's log carries the readings but no command, so the
light, gyro and sonar noise are fitted back and the drive is named as not fitted; the
run's trace carries the commands and the encoder angles, and the motor is fitted back
from it. The course's right
side (UDP 54003/54004) keeps these runs off the ports test_etrobo_python.py uses (left,
54001/54002).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml

pytest.importorskip("etrobo_python")
pytest.importorskip("pymunk")
pytest.importorskip("scipy")

from tests.cli.conftest import run_cli  # noqa: E402
from tests.devices.etrobo_support import ROOT, cli, start_cli, wait_listening  # noqa: E402

#: the hidden profile: hackev with these values moved (the noise 3-4x the shipped)
HIDDEN = {("light", "noise_raw"): 1.5, ("sim", "gyro_noise_dps"): 1.2, ("sim", "sonar_noise_cm"): 1.5,
          ("motor", "no_load_rpm"): 150.0, ("motor", "time_constant_s"): 0.075}

STRATEGY = "examples/etrobo_python/stand_then_trace.etr"  # 30 s standing, then 500 mm of line


@pytest.fixture(scope="module")
def recorded_run(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """One run against sim-server with the hidden profile: the library's run log, the
    run's trace and the world's trace (sim-server's)."""
    tmp = tmp_path_factory.mktemp("runlog")
    data = yaml.safe_load((ROOT / "etrobo_dsl/data/robots/hackev.yaml").read_text(encoding="utf-8"))
    for (section, key), value in HIDDEN.items():
        data[section][key] = value
    (tmp / "hidden.yaml").write_text(yaml.safe_dump(data), encoding="utf-8")
    files = {"log": tmp / "run.log", "trace": tmp / "run.npz", "world": tmp / "world.npz"}
    server = start_cli("sim-server", "--course", "grid", "--start", "200mm,900mm,2deg",  # faces an obstacle
                       "--robot", str(tmp / "hidden.yaml"), "--trace", str(files["world"]),
                       "--side", "right", "--once", "--idle", "1", "--http-port", "0")
    try:
        wait_listening(54003)
        run = cli("run", STRATEGY, "--device", "etrobo-python", "--side", "right", "--yes",
                  "--etrobo-log", str(files["log"]), "--trace", str(files["trace"]), "--peer-timeout", "3")
        server.communicate(timeout=60)
    finally:
        server.kill()
    assert run.returncode == 0, run.stderr
    return files


@pytest.fixture(scope="module")
def recorded(recorded_run: dict[str, Path]) -> Path:
    """The library's run log of that run."""
    return recorded_run["log"]


def test_a_device_trace_fits_the_motor_back(recorded_run: dict[str, Path], tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    """The run's trace (commands, encoder angles) gives the hidden no-load speed and time
    constant within 5 %, and the fit finds the commands act one period after the reading."""
    out = tmp_path / "fitted.yaml"
    got = run_cli(["fit-robot", str(recorded_run["trace"]), "--robot", "hackev", "-o", str(out)], capsys)
    assert got.code == 0, got.text
    fitted = yaml.safe_load(out.read_text(encoding="utf-8"))
    for key in (("motor", "no_load_rpm"), ("motor", "time_constant_s")):
        assert fitted[key[0]][key[1]] == pytest.approx(HIDDEN[key], rel=0.05), (key, got.out)
    assert "the commands drive the wheels 1 period(s) after the reading they answer" in got.out


def test_a_rows_commands_drive_the_worlds_next_period(recorded_run: dict[str, Path]) -> None:
    """The chain the fit's delay stands for, read off the world's own trace: the powers
    of the run's row k (as the library sends them, whole numbers) are those sim-server
    stepped its world with from row k's reading to row k + 1's."""
    import numpy as np

    from etrobo_dsl.tracefile import load_trace

    run, world = load_trace(recorded_run["trace"]), load_trace(recorded_run["world"])
    n = len(run)
    assert n > 3000 and len(world) >= n
    assert np.count_nonzero(run["left_pct"]) > 100
    for side in ("left_pct", "right_pct"):
        assert (world[side][:n] == np.round(run[side])).all(), side
    assert np.allclose(world["t_s"][:n], run["t_s"])  # world row k: the world after that period


def test_a_run_log_fits_the_noise_back_and_names_what_it_cannot(
        recorded: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "fitted.yaml"
    got = run_cli(["fit-robot", str(recorded), "--robot", "hackev", "-o", str(out)], capsys)
    assert got.code == 0, got.text
    assert "to 0 trace(s) and 1 run log(s)" in got.out
    fitted = yaml.safe_load(out.read_text(encoding="utf-8"))
    for key in (("light", "noise_raw"), ("sim", "gyro_noise_dps"), ("sim", "sonar_noise_cm")):
        assert fitted[key[0]][key[1]] == pytest.approx(HIDDEN[key], rel=0.05), key
    # no command in the log: the drive is left as it was, and the output says why
    assert fitted["motor"]["no_load_rpm"] == 170
    assert "not fitted: motor.no_load_rpm, motor.time_constant_s: need the powers" in got.out
    assert "not fitted: light.black_raw, light.white_raw: need calibration samples" in got.out


def test_a_log_and_a_trace_are_told_apart_by_content(recorded: Path, tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    named_as_trace = tmp_path / "run.npz"
    shutil.copy(recorded, named_as_trace)
    got = run_cli(["fit-robot", str(named_as_trace), "--robot", "hackev"], capsys)
    assert got.code == 0 and "1 run log(s)" in got.out, got.text
    trace = tmp_path / "sim.log"  # a simulated trace under a log's name
    assert cli("sim", "examples/07_official_simulator.etr", "--trace", str(trace)).returncode == 0
    got = run_cli(["fit-robot", str(trace), "--robot", "hackev"], capsys)
    assert got.code == 0 and "to 1 trace(s)\n" in got.out and "motor.time_constant_s" in got.out, got.text


def _damaged(recorded: Path, tmp_path: Path) -> dict[str, tuple[bytes, str]]:
    """Damaged copies of the real log, each with the message fit-robot must give."""
    good = recorded.read_bytes()
    size = int.from_bytes(good[:2], "big")
    head, body = good[:2 + size], good[2 + size:]
    width = 5 + 4 + 4 + 5 + 2 + 4 + 1  # hub, two motors, colour, sonar, gyro, touch
    assert good[2:2 + size].decode() == ("hub:hub,left_motor:motor,right_motor:motor,light:color_sensor,"
                                         "sonar:sonar_sensor,gyro:gyro_sensor,touch:touch_sensor")
    rec = bytearray(body)
    k = 40  # record 41's clock set to 0 ms: the clock goes back
    rec[k * width:k * width + 4] = bytes(4)
    names = b"hub:hub,left:wheel"
    return {
        "noise.log": (b"\x00\x05hello", ":byte 0: not an etrobo-dsl trace file (not a .npz archive) nor an "
                                         "etrobo-python run log (device 1 of its list is 'hello'"),
        "kind.log": (len(names).to_bytes(2, "big") + names + body,
                     "device 2 of its list is 'left:wheel', not NAME:hub|motor"),
        "short.log": (good[:1], ":byte 0: not an etrobo-dsl trace file (not a .npz archive) nor an "
                                "etrobo-python run log (shorter than a header)"),
        "cut.log": (head + body[:width + 3], f":byte {2 + size}: the run log holds 1 record(s) of {width} bytes"),
        "back.log": (head + bytes(rec), f":byte {2 + size + k * width}: record {k + 1}: the hub's clock "
                                        "goes back from 400 ms to 0 ms"),
        "nohub.log": (b"\x00\x0aleft:motor" + bytes(40), ":byte 2: the run log has no hub, so no clock"),
    }


def test_a_damaged_log_is_a_located_usage_error(recorded: Path, tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    for name, (data, message) in _damaged(recorded, tmp_path).items():
        path = tmp_path / name
        path.write_bytes(data)
        got = run_cli(["fit-robot", str(path), "--robot", "hackev", "-o", str(tmp_path / "f.yaml")], capsys)
        assert got.code == 2, (name, got.text)
        assert message in got.err, (name, got.err)
        assert "Traceback" not in got.text
        assert not (tmp_path / "f.yaml").exists()


def test_a_log_cut_mid_record_is_read_up_to_the_cut(recorded: Path, tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """A run that lost power mid-write: the whole records are read (as the library's
    own reader does), and the fit is the same as from the whole log bar the tail."""
    cut = tmp_path / "cut.log"
    cut.write_bytes(recorded.read_bytes()[:-7])
    got = run_cli(["fit-robot", str(cut), "--robot", "hackev"], capsys)
    assert got.code == 0, got.text
    whole = run_cli(["fit-robot", str(recorded), "--robot", "hackev"], capsys)
    noise = [ln for ln in whole.out.splitlines() if "light.noise_raw" in ln]
    assert len(noise) == 1 and noise[0] in got.out.splitlines()  # the cut is in the lap, not the standstill


def test_a_spike_log_reads_the_sonar_in_mm_and_the_wheels_by_name(tmp_path: Path) -> None:
    """A hand-made RasPike log: the sonar in mm (2000 = nothing) becomes the port's cm,
    the motors named left/right give the speed through the profile's wheel."""
    from etrobo_dsl.robot import load_robot
    from etrobo_dsl.runlog import load_recording

    names = b"body:hub,arm:motor,left_wheel:motor,right_wheel:motor,us:sonar_sensor"
    rows = b""
    for i, (mm, deg) in enumerate([(123, 0), (2000, 10), (65535, 30)]):  # 65535: the library's -1
        rows += ((i + 1) * 10).to_bytes(4, "big") + b"\x00" + (999 * i).to_bytes(4, "big", signed=True) \
            + deg.to_bytes(4, "big", signed=True) * 2 + mm.to_bytes(2, "big")
    path = tmp_path / "spike.bin"
    path.write_bytes(len(names).to_bytes(2, "big") + names + rows)
    robot = load_robot("spike")
    trace = load_recording(path, robot)
    assert list(trace["t_s"]) == [0.01, 0.02, 0.03]
    assert list(trace["sonar_cm"]) == [12.3, 255.0, 255.0]
    mm_per_deg = 3.141592653589793 * robot.section("geometry")["wheel_diameter_mm"] / 360.0
    assert trace["speed_mm_s"][1:] == pytest.approx([10 * mm_per_deg / 0.01, 20 * mm_per_deg / 0.01])
    assert trace.meta["commands"] is False and (trace["left_pct"] == 0).all()


def test_a_log_that_shows_nothing_fittable_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Wheels turning from the first record, no sonar target: nothing a log can give."""
    names = b"hub:hub,left_motor:motor,right_motor:motor,light:color_sensor"
    rows = b"".join((i * 10).to_bytes(4, "big") + b"\x00" + (5 * i).to_bytes(4, "big") * 2
                    + bytes([40 + i % 3, 0, 0, 0, 0]) for i in range(200))
    path = tmp_path / "moving.log"
    path.write_bytes(len(names).to_bytes(2, "big") + names + rows)
    got = run_cli(["fit-robot", str(path), "--robot", "hackev", "-o", str(tmp_path / "f.yaml")], capsys)
    assert got.code == 2 and "nothing to fit: the run logs record no commands" in got.err, got.text
    assert not (tmp_path / "f.yaml").exists()
