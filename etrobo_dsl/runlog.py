"""etrobo-python run logs read as traces (``fit-robot``).

etrobo-python writes a binary run log when ``dispatch(logfile=...)`` is given
(``etrobo-dsl run --device etrobo-python --etrobo-log FILE`` passes it): a header of
two bytes (big-endian length) and the UTF-8 list ``name:type,name:type,...`` of the
handler's devices, then one fixed-size record per period with what each device
*read*: the hub's clock (ms) and buttons, each motor's angle, the colour sensor's
brightness, the touch state, the sonar distance, the gyro's angle and rate.

The records are read with the library's own ``etrobo_python.log.LogReader``; here they
are checked (a header that is not the library's, a clock that goes back, a cut-off
record) and turned into the columns of a :class:`~etrobo_dsl.tracefile.Trace`: ``t_s``
from the hub, ``light_raw`` the brightness (as the etrobo-python backend reads it),
``sonar_cm`` the distance (mm for a profile whose ``sonar.unit`` is mm, as the backend
converts it), ``gyro_read_dps`` the rate it read (a simulated trace's ``gyro_dps`` is
the true rate, without the noise), and ``speed_mm_s`` from the wheel motors' angles
(a device named ``left...``/``right...``; the wheel diameter from the profile).

A run log holds no command: the powers the handler set are not in it, so the columns
``left_pct``/``right_pct`` are zero, ``meta["commands"]`` is False, and nothing that
needs the commands (the drive's no-load speed and time constant) is fitted from it.
There is no pose either (``x_mm``/``y_mm``/``heading_deg`` are NaN).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from etrobo_dsl.errors import UsageError
from etrobo_dsl.fileio import input_problem
from etrobo_dsl.robot import RobotProfile
from etrobo_dsl.tracefile import COLUMNS, Trace, load_trace

#: bytes per record of each device type (the library's log format)
RECORD_BYTES = {"hub": 5, "motor": 4, "color_sensor": 5, "touch_sensor": 1, "sonar_sensor": 2,
                "gyro_sensor": 4}
#: a log larger than this is refused rather than read into memory (6 h at 10 ms is ~70 MB)
MAX_BYTES = 256 * 1024 * 1024
_HINT = "run logs are written by etrobo-python's dispatch(logfile=FILE) or 'etrobo-dsl run --etrobo-log FILE'"


def _header(head: bytes) -> tuple[list[tuple[str, str]] | None, str]:
    """The device list of a log's first bytes, or None and why it is not one."""
    if len(head) < 2:
        return None, "shorter than a header"
    size = int.from_bytes(head[:2], "big")
    if size == 0 or size > len(head) - 2:
        return None, f"its first two bytes give a device list of {size} bytes"
    try:
        text = head[2:2 + size].decode("utf-8")
    except UnicodeDecodeError:
        return None, "its device list is not UTF-8 text"
    devices = []
    for i, token in enumerate(text.split(",")):
        name, colon, kind = token.partition(":")
        if not colon or not name or kind not in RECORD_BYTES:
            shown = token if len(token) <= 40 else token[:40] + "..."
            return None, f"device {i + 1} of its list is {shown!r}, not NAME:{'|'.join(RECORD_BYTES)}"
        devices.append((name, kind))
    return devices, ""


def load_recording(path: str | Path, robot: RobotProfile) -> Trace:
    """A trace file or an etrobo-python run log, told apart by content (a trace is a
    zip archive), whatever the file's name."""
    p = Path(path)
    if p.is_file():  # a missing file, a directory or a FIFO: load_trace says which
        try:
            with open(p, "rb") as fh:
                head = fh.read(2 + 65535)
        except OSError as exc:
            raise UsageError(f"{p}: cannot read it: {exc.strerror or exc}") from None
        if not head.startswith(b"PK\x03\x04"):
            devices, why = _header(head)
            if devices is None:
                raise UsageError(f"{p}:byte 0: not an etrobo-dsl trace file (not a .npz archive) "
                                 f"nor an etrobo-python run log ({why})",
                                 hint="trace files are written by 'etrobo-dsl sim --trace FILE'; " + _HINT)
            return load_run_log(p, robot)
    return load_trace(p)


def load_run_log(path: str | Path, robot: RobotProfile) -> Trace:
    """The log at ``path`` as a trace without commands (see the module doc); a usage
    error with the byte offset for a file that is not such a log or is damaged."""
    p = Path(path)
    problem = input_problem(p, missing="not found")
    if problem is not None:
        raise UsageError(f"{p}: cannot read the run log: {problem}")
    size = p.stat().st_size
    if size > MAX_BYTES:
        raise UsageError(f"{p}: {size} bytes, more than the {MAX_BYTES // 2**20} MiB a run log is read up to")
    with open(p, "rb") as fh:
        head = fh.read(2 + 65535)
    devices, why = _header(head)
    if devices is None:
        raise UsageError(f"{p}:byte 0: not an etrobo-python run log ({why})", hint=_HINT)
    start = 2 + int.from_bytes(head[:2], "big")
    width = sum(RECORD_BYTES[k] for _, k in devices)
    if not any(k == "hub" for _, k in devices):
        raise UsageError(f"{p}:byte 2: the run log has no hub, so no clock: "
                         "add_hub() before dispatch() records one")
    records, partial = divmod(size - start, width)
    if records < 2:
        raise UsageError(f"{p}:byte {start}: the run log holds {records} record(s) of {width} bytes")
    raw = _read_records(p, devices, records)
    cols, problem_at = _columns(devices, raw, robot)
    if problem_at is not None:
        k, text = problem_at
        raise UsageError(f"{p}:byte {start + k * width}: record {k + 1}: {text}")
    meta: dict[str, Any] = {"source": "etrobo-python run log", "commands": False,
                            "devices": [f"{n}:{k}" for n, k in devices]}
    if partial:
        meta["ignored_tail_bytes"] = partial  # a run cut off mid-record: the library's reader stops there too
    return Trace(cols, [], [""], meta)


def _read_records(p: Path, devices: list[tuple[str, str]], records: int) -> np.ndarray:
    """The records as one row of bytes each, through the library's reader."""
    from etrobo_dsl.devices.etrobo import import_etrobo_python

    log = import_etrobo_python("etrobo_python.log", need="reading an etrobo-python run log", error=UsageError)
    rows = bytearray()
    with log.LogReader(p) as reader:
        if [tuple(d) for d in reader.get_devices()] != devices:
            raise UsageError(f"{p}:byte 2: the library reads another device list than the header's")
        for record in reader:
            rows += b"".join(record)
    width = sum(RECORD_BYTES[k] for _, k in devices)
    return np.frombuffer(bytes(rows), dtype=np.uint8).reshape(-1, width)[:records]


def _field(raw: np.ndarray, at: int, n: int, signed: bool) -> np.ndarray:
    """Big-endian ``n``-byte integers at byte ``at`` of each record."""
    b = raw[:, at:at + n].astype(np.int64)
    value = np.zeros(len(raw), dtype=np.int64)
    for i in range(n):
        value = (value << 8) | b[:, i]
    if signed:
        value = np.where(value >= 1 << (8 * n - 1), value - (1 << (8 * n)), value)
    return value


def _columns(devices: list[tuple[str, str]], raw: np.ndarray,
             robot: RobotProfile) -> tuple[dict[str, np.ndarray], tuple[int, str] | None]:
    from etrobo_dsl.devices.etrobo import sonar_cm_of

    n = len(raw)
    cols = {c: np.zeros(n) for c in COLUMNS}
    for c in ("x_mm", "y_mm", "heading_deg"):
        cols[c] = np.full(n, math.nan)
    cols["sonar_cm"] = np.full(n, 255.0)
    at, motors = 0, {}
    fields: dict[str, np.ndarray] = {}
    for name, kind in devices:
        if kind == "hub" and "t_s" not in fields:
            fields["t_s"] = _field(raw, at, 4, False) / 1000.0
        elif kind == "motor":
            side = "left" if name.lower().startswith("left") else "right" if name.lower().startswith("right") else None
            motors[side or name] = _field(raw, at, 4, True).astype(float)
        elif kind == "color_sensor" and "light_raw" not in fields:
            fields["light_raw"] = raw[:, at].astype(float)
        elif kind == "sonar_sensor" and "sonar_cm" not in fields:
            sonar = robot.section("sonar")
            fields["sonar_cm"] = sonar_cm_of(_field(raw, at, 2, False).astype(float),
                                             sonar.get("unit") == "mm", float(sonar.get("nothing_mm", 2000)))
        elif kind == "gyro_sensor" and "gyro_read_dps" not in fields:
            fields["gyro_read_dps"] = _field(raw, at + 2, 2, True).astype(float)
        at += RECORD_BYTES[kind]
    cols.update(fields)
    t = cols["t_s"]
    back = np.flatnonzero(np.diff(t) < 0)
    if len(back):
        k = int(back[0]) + 1
        return cols, (k, f"the hub's clock goes back from {t[k - 1] * 1000:.0f} ms to {t[k] * 1000:.0f} ms")
    # the wheels are the motors named left.../right...; without such names every motor
    # counts (then the speed is only good for telling standing from moving), and
    # without a motor there is no telling: NaN
    wheels = [motors[s] for s in ("left", "right") if s in motors] or list(motors.values())
    if not wheels:
        cols["speed_mm_s"] = np.full(n, math.nan)
        return cols, None
    geo, mot = robot.section("geometry"), robot.section("motor")
    mm_per_count = math.pi * float(geo.get("wheel_diameter_mm", 81.6)) / 360.0 \
        / float(mot.get("encoder_counts_per_deg", 1) or 1)
    h = np.diff(t)
    v = np.zeros(n)
    v[1:] = np.diff(np.mean(wheels, axis=0)) * mm_per_count / np.where(h > 0, h, np.inf)
    cols["speed_mm_s"] = v
    return cols, None
