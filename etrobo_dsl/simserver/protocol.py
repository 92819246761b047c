"""The official ET Robocon simulator's UDP protocol, as the public controller libraries
speak it (etrobo-python's ``backends/simulator/connector.py``; RasPike's
``target/raspi_gcc/athrill/vdev.h``); docs/devices.md lists the sources.

Every datagram is 1,024 bytes, little-endian, with a 32-byte header:

======  =====  ==============================================================
offset  type   field
======  =====  ==============================================================
0       4s     magic: ``ETTX`` controller -> simulator, ``ETRX`` simulator -> controller
4       u32    version, 1
8       u64    controller time, µs (the controller echoes the simulator time it received)
16      u64    simulator time, µs
24      u32    512 (the size of the area the sender writes)
28      u32    512
======  =====  ==============================================================

The body's fields are :data:`TX` (what a controller writes) and :data:`RX` (what the
simulator writes). Motor fields are indexed by a *slot*; which slot a port name is,
and which slots count in the reverse direction, is the controller library's own map:
:func:`motor_slots` reads it from the installed etrobo-python, so the stand-in always
agrees with the library a team runs (a test checks it against the library).
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

SIZE = 1024
HEADER = struct.Struct("<4sIQQII")
MAGIC_TX = b"ETTX"  # controller -> simulator
MAGIC_RX = b"ETRX"  # simulator -> controller
VERSION = 1
AREA = 512

#: course side -> (port the simulator listens on, port the controller listens on)
PORTS = {"left": (54001, 54002), "right": (54003, 54004)}
HTTP_PORT = 54000

#: controller -> simulator body: field -> (offset, struct format)
TX = {"led": (32, "<I"), "power": (36, "<i"), "brake": (52, "<I"), "reset_count": (68, "<i"),
      "gyro_reset": (84, "<i")}
#: simulator -> controller body
RX = {"buttons": (32, "<i"), "ambient": (36, "<i"), "color": (40, "<i"), "reflect": (44, "<i"),
      "rgb": (48, "<iii"), "gyro_angle": (60, "<i"), "gyro_rate": (64, "<i"),
      "sonar": (120, "<i"), "listen": (124, "<i"), "touch": (144, "<i"), "count": (288, "<i")}
SLOTS = 4  # motor slots in the body

#: etrobo-python 0.6.2's map (port -> slot, reversed); used only when the library is not installed
FALLBACK_SLOTS: dict[str, tuple[int, bool]] = {"A": (2, False), "B": (0, False), "C": (1, True),
                                              "D": (3, False)}


class ProtocolError(ValueError):
    """A datagram that is not the simulator protocol (wrong size, magic or version)."""


@dataclass(frozen=True, slots=True)
class Header:
    magic: bytes
    version: int
    controller_us: int
    simulator_us: int


def motor_slots() -> dict[str, tuple[int, bool]]:
    """Port name -> (slot, reversed) for the motor ports, from the installed etrobo-python
    (its simulator backend's own table), else the 0.6.2 table."""
    try:
        from etrobo_python.backends.simulator.device import get_motor_settings
    except ImportError:
        return dict(FALLBACK_SLOTS)
    out = {}
    for port in ("A", "B", "C", "D"):
        slot, rev = get_motor_settings(port)
        out[port] = (int(slot), bool(rev))
    return out


def header(data: bytes | bytearray) -> Header:
    if len(data) < HEADER.size:
        raise ProtocolError(f"a datagram of {len(data)} bytes is shorter than the "
                            f"{HEADER.size}-byte header")
    magic, version, ctl, sim, _a, _b = HEADER.unpack_from(data, 0)
    return Header(magic, version, ctl, sim)


def check(data: bytes | bytearray, magic: bytes) -> Header:
    """The header of a whole, well-formed datagram from the other side, or ProtocolError."""
    if len(data) != SIZE:
        raise ProtocolError(f"a datagram of {len(data)} bytes, not {SIZE}")
    h = header(data)
    if h.magic != magic:
        raise ProtocolError(f"magic {h.magic!r}, not {magic!r}")
    if h.version != VERSION:
        raise ProtocolError(f"protocol version {h.version}, not {VERSION}")
    return h


def new_packet(magic: bytes, controller_us: int = 0, simulator_us: int = 0) -> bytearray:
    buf = bytearray(SIZE)
    HEADER.pack_into(buf, 0, magic, VERSION, controller_us, simulator_us, AREA, AREA)
    return buf


def put(buf: bytearray, table: dict[str, tuple[int, str]], name: str, *values: int,
        slot: int = 0) -> None:
    offset, fmt = table[name]
    struct.pack_into(fmt, buf, offset + 4 * slot, *values)


def get(buf: bytes | bytearray, table: dict[str, tuple[int, str]], name: str,
        slot: int = 0) -> tuple[int, ...]:
    offset, fmt = table[name]
    return struct.unpack_from(fmt, buf, offset + 4 * slot)
