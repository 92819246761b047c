"""The etrobo-python backend and sim-server, with the real etrobo-python library.

- the library's motor encoding read back by our protocol decoder (slots, directions);
- ``run --device etrobo-python`` laps the oval against ``sim-server``, and the world's
  path matches ``etrobo-dsl sim`` of the same strategy within a few mm;
- a plain etrobo-python handler (no etrobo-dsl import) drives ``sim-server``;
- the fault table: a peer that falls silent, sends a wrong magic, skips every 10th
  period or sends a truncated datagram ends the run with a clear message and, where
  the peer still listens, a last command of 0 on both wheels.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("etrobo_python")
pytest.importorskip("pymunk")

from etrobo_dsl.simserver import protocol as p  # noqa: E402
from tests.devices.etrobo_support import SKIP, FakeSimulator, ROOT, cli, start_cli, wait_listening  # noqa: E402

EXAMPLE = "examples/07_official_simulator.etr"
PLAIN = "examples/etrobo_python/plain_line_trace.py"


def test_the_slot_map_is_the_installed_librarys() -> None:
    from etrobo_python.backends.simulator.device import get_motor_settings

    for port in "ABCD":
        assert p.motor_slots()[port] == tuple(get_motor_settings(port))


def test_the_librarys_motor_commands_decode_as_forward_powers(tmp_path: Path) -> None:
    """A handler sets left (port C) +50 and right (port B) +30: the stand-in's decoding
    of the datagrams the library really sends gives those forward powers."""
    script = tmp_path / "powers.py"
    script.write_text(
        "from etrobo_python import ETRobo, Motor\n"
        "n = [0]\n"
        "def h(left, right):\n"
        "    n[0] += 1\n"
        "    left.set_power(50); right.set_power(30)\n"
        "    if n[0] > 3: raise StopIteration\n"
        "ETRobo(backend='simulator').add_device('left', device_type=Motor, port='C')"
        ".add_device('right', device_type=Motor, port='B').add_handler(h)"
        ".dispatch(interval=0.01, course='left', timeout=2)\n")
    fake = FakeSimulator()
    try:
        import subprocess
        import sys

        subprocess.run([sys.executable, str(script)], timeout=30, capture_output=True)
    finally:
        fake.close()
    slots = p.motor_slots()
    (c_slot, c_rev), (b_slot, b_rev) = slots["C"], slots["B"]
    raw_left = fake.powers(c_slot)[-1]
    raw_right = fake.powers(b_slot)[-1]
    assert (-raw_left if c_rev else raw_left) == 50
    assert (-raw_right if b_rev else raw_right) == 30


def test_a_strategy_laps_the_oval_through_the_real_library(tmp_path: Path) -> None:
    world = tmp_path / "world.npz"
    server = start_cli("sim-server", "--course", "oval", "--once", "--idle", "1",
                       "--http-port", "0", "--trace", str(world))
    try:
        wait_listening()
        run = cli("run", EXAMPLE, "--device", "etrobo-python", "--yes",
                  "--trace", str(tmp_path / "run.npz"), "--peer-timeout", "3")
        out, _err = server.communicate(timeout=60)
    finally:
        server.kill()
    assert run.returncode == 0, run.stderr
    assert "plan_complete" in run.stdout
    assert "goal reached" in out, out
    ours = cli("sim", EXAMPLE, "--trace", str(tmp_path / "sim.npz"))
    assert ours.returncode == 0, ours.stderr
    a, b = np.load(tmp_path / "sim.npz"), np.load(world)
    n = min(len(a["t_s"]), len(b["t_s"]))
    assert abs(len(a["t_s"]) - len(b["t_s"])) <= 2
    gap = np.hypot(a["x_mm"][:n] - b["x_mm"][:n], a["y_mm"][:n] - b["y_mm"][:n])
    # the protocol carries whole percent powers and whole sensor values: a few mm
    assert gap.max() < 5.0, gap.max()


def test_a_plain_etrobo_python_program_drives_the_stand_in() -> None:
    server = start_cli("sim-server", "--course", "oval", "--once", "--idle", "1", "--http-port", "0")
    try:
        wait_listening()
        import subprocess
        import sys

        plain = subprocess.run([sys.executable, str(ROOT / PLAIN), "5"], capture_output=True,
                               text=True, timeout=60)
        out, _err = server.communicate(timeout=60)
    finally:
        server.kill()
    assert plain.returncode == 0, plain.stderr
    assert "Stopped by handler" in plain.stdout
    periods = int(out.split("sim-server: ")[-1].split(" periods")[0])
    assert periods >= 500  # 5 s at 10 ms, through the library's handler


def _drop_every_10th(n: int, packet: bytearray) -> bytes | None:
    return SKIP if n % 10 == 0 else bytes(packet)


def _silent_after_50(n: int, packet: bytearray) -> bytes | None:
    return None if n > 50 else bytes(packet)


def _wrong_magic_at_30(n: int, packet: bytearray) -> bytes | None:
    if n == 30:
        packet[0:4] = b"XXXX"
    return bytes(packet)


def _truncated_at_30(n: int, packet: bytearray) -> bytes | None:
    return bytes(packet[:16]) if n == 30 else bytes(packet)


@pytest.mark.parametrize("fault,misbehave,message,listens", [
    ("falls silent", _silent_after_50, "stopped answering", False),
    ("wrong magic", _wrong_magic_at_30, "not the protocol", True),
    ("drops every 10th", _drop_every_10th, "skipped", True),
    ("truncated datagram", _truncated_at_30, "stopped answering", False),
])
def test_a_misbehaving_peer_stops_the_motors(fault: str, misbehave, message: str,  # type: ignore[no-untyped-def]
                                             listens: bool) -> None:
    fake = FakeSimulator(misbehave)
    try:
        run = cli("run", EXAMPLE, "--device", "etrobo-python", "--yes", "--peer-timeout", "1",
                  timeout=60)
    finally:
        fake.close()
    assert run.returncode != 0, (fault, run.stdout)
    assert message in run.stderr, (fault, run.stderr)
    assert "Traceback" not in run.stderr
    assert run.stderr.startswith("etrobo-dsl: error: ")
    slots = p.motor_slots()
    left, right = fake.powers(slots["C"][0]), fake.powers(slots["B"][0])
    assert len(left) > 10 and any(left[1:]), fault  # it was driving
    if listens:  # the peer still listened: the last command it got is a stop
        assert left[-1] == 0 and right[-1] == 0, (fault, left[-5:], right[-5:])


def test_the_http_control_endpoint() -> None:
    """GET / in the official shape; ?MEASUREMENT= moves the measurement state."""
    import json
    import urllib.request

    server = start_cli("sim-server", "--course", "oval", "--http-port", "54019")
    try:
        wait_listening()

        def get(query: str = "") -> dict:  # type: ignore[type-arg]
            with urllib.request.urlopen(f"http://127.0.0.1:54019/{query}", timeout=10) as r:
                return json.loads(r.read())

        state = get()
        assert state["MEASUREMENT"] == "READY" and state["LEFT"]["RUN_TIME"] == 0.0
        assert get("?MEASUREMENT=GO")["MEASUREMENT"] == "GO"
        assert get("?MEASUREMENT=END")["MEASUREMENT"] == "END"
        import urllib.error

        with pytest.raises(urllib.error.HTTPError) as bad:
            get("?MEASUREMENT=FLY")
        assert bad.value.code == 400

        def post(body: bytes) -> dict:  # type: ignore[type-arg]
            req = urllib.request.Request("http://127.0.0.1:54019/preferences", data=body,
                                         method="POST", headers={"Content-Type": "application/json"})
            with urllib.request.urlopen(req, timeout=10) as r:
                return json.loads(r.read())

        assert post(b'{"start": "s=3000mm"}')["LEFT"]["START"] == "s=3000mm"
        for bad_body in (b'{"start": "s=-5mm"}', b"[1]", b'{"robot": "x"}', b"not json"):
            with pytest.raises(urllib.error.HTTPError) as bad:
                post(bad_body)
            assert bad.value.code == 400
    finally:
        server.terminate()
        server.communicate(timeout=20)
    assert server.returncode == 0
