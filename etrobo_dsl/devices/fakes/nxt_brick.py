"""A fake NXT brick behind the socket-like object nxt-python's backends use.

nxt-python's :class:`nxt.brick.Brick` talks to a "sock" with ``send(bytes)`` and
``recv() -> bytes`` carrying direct-command telegrams (the USB and Bluetooth backends
differ only below that). :class:`FakeNXTSock` is such a sock; it answers the
telegrams the adapter uses from a small simulated brick (:class:`FakeNXT`):
SETOUTPUTSTATE, GETOUTPUTSTATE, RESETMOTORPOSITION, SETINPUTMODE, GETINPUTVALUES,
LSWRITE / LSGETSTATUS / LSREAD (an ultrasonic sensor's I2C registers),
GETBATTERYLEVEL and KEEPALIVE. Every SETOUTPUTSTATE is recorded.

Faults for tests: :meth:`FakeNXT.hang` makes replies stop coming (a read that times
out), :meth:`FakeNXT.drop_link` makes the current link fail (a disconnect; a new
connection through :class:`FakeNXTBackend` works again unless the brick is ``gone``).
"""

from __future__ import annotations

import struct
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Any, Iterator

# direct-command opcodes (LEGO MINDSTORMS NXT Direct Commands, appendix 2)
SET_OUT, SET_IN, GET_OUT, GET_IN, RESET_POS = 0x04, 0x05, 0x06, 0x07, 0x0A
BATTERY, KEEP_ALIVE, LS_STATUS, LS_WRITE, LS_READ = 0x0B, 0x0D, 0x0E, 0x0F, 0x10
DEVICE_INFO = 0x9B  # system command: brick name and Bluetooth address (locator filters)

#: NXT motor no-load speed: ~170 rpm at PWM 100 and 9 V (docs/facts.md) = 1020 deg/s
NO_LOAD_DPS = 170 * 6.0


@dataclass
class Output:
    power: int = 0
    mode: int = 0  # bit 0 ON, bit 1 BRAKE, bit 2 REGULATED
    regulation: int = 0
    turn_ratio: int = 0
    run_state: int = 0  # 0x00 IDLE, 0x20 RUNNING
    tacho_limit: int = 0
    tacho: float = 0.0  # tacho_count (deg)
    block: float = 0.0
    rotation: float = 0.0

    @property
    def driving_power(self) -> int:
        """Power actually applied: zero unless the motor is on and running."""
        return self.power if (self.mode & 0x01) and self.run_state else 0


@dataclass
class Input:
    sensor_type: int = 0
    mode: int = 0
    raw: int = 0
    scaled: int = 0


@dataclass(frozen=True, slots=True)
class OutputCommand:
    t_s: float
    port: int  # 0 = A, 1 = B, 2 = C
    power: int
    mode: int
    run_state: int

    @property
    def stops(self) -> bool:
        return self.power == 0 or not (self.mode & 0x01) or self.run_state == 0


@dataclass
class FakeNXT:
    """The simulated brick: three outputs, four inputs, a sonar, a battery, a clock."""

    sonar_port: int | None = 1  # S2
    light_port: int | None = 2  # S3
    touch_port: int | None = 0  # S1
    battery_mv: int = 8200
    light_raw: int = 560  # NXT raw: darker = larger (docs/facts.md: black 591 / white 542)
    sonar_cm: int = 255
    touched: bool = False
    name: str = "NXT"
    host: str = "00:16:53:01:02:03"
    time_s: float = 0.0
    outputs: list[Output] = field(default_factory=lambda: [Output() for _ in range(3)])
    inputs: list[Input] = field(default_factory=lambda: [Input() for _ in range(4)])
    log: list[OutputCommand] = field(default_factory=list)
    telegrams: int = 0
    gone: bool = False  # no new connection succeeds
    fail_reads: bool = False  # sensor reads answer "communication bus error"
    _hung: threading.Event = field(default_factory=threading.Event)
    _i2c_reply: dict[int, bytes] = field(default_factory=dict)

    # -- simulated world ------------------------------------------------------
    def clock(self) -> float:
        return self.time_s

    def sleep(self, dt: float) -> None:
        self.advance(dt)

    def advance(self, dt: float) -> None:
        volts = self.battery_mv / 9000.0
        for out in self.outputs:
            delta = out.driving_power / 100.0 * NO_LOAD_DPS * volts * dt
            out.tacho += delta
            out.block += delta
            out.rotation += delta
        self.time_s += dt

    # -- faults ----------------------------------------------------------------
    def hang(self) -> None:
        """From now on the brick takes commands but never replies."""
        self._hung.set()

    def unhang(self) -> None:
        self._hung.clear()

    def last_command(self, port: int) -> OutputCommand | None:
        cmds = [c for c in self.log if c.port == port]
        return cmds[-1] if cmds else None

    # -- the direct-command interpreter ----------------------------------------
    def handle(self, pkt: bytes) -> bytes | None:
        """Execute one telegram; the reply, or None when no reply was requested."""
        self.telegrams += 1
        kind, op, body = pkt[0], pkt[1], pkt[2:]
        status, payload = 0, b""
        if op == SET_OUT:
            port, power, mode, reg, turn, run_state, limit = struct.unpack("<BbBBbBI", body[:10])
            ports = range(3) if port == 0xFF else [port]
            for p in ports:
                o = self.outputs[p]
                o.power, o.mode, o.regulation, o.turn_ratio, o.run_state, o.tacho_limit = (
                    power, mode, reg, turn, run_state, limit)
                self.log.append(OutputCommand(self.time_s, p, power, mode, run_state))
        elif op == GET_OUT:
            o = self.outputs[body[0]]
            payload = struct.pack("<BbBBbBIiii", body[0], o.power, o.mode, o.regulation, o.turn_ratio,
                                  o.run_state, o.tacho_limit, int(o.tacho), int(o.block), int(o.rotation))
        elif op == RESET_POS:
            o = self.outputs[body[0]]
            if body[1]:
                o.block = 0.0
            else:
                o.tacho = o.block = 0.0
        elif op == SET_IN:
            i = self.inputs[body[0]]
            i.sensor_type, i.mode = body[1], body[2]
        elif op == GET_IN and self.fail_reads:
            status, payload = 0xDD, bytes(14)  # communication bus error
        elif op == GET_IN:
            port = body[0]
            i = self.inputs[port]
            raw, scaled = 0, 0
            if port == self.light_port:
                raw, scaled = self.light_raw, 1023 - self.light_raw
            elif port == self.touch_port:
                raw, scaled = (183 if self.touched else 1023), int(self.touched)
            payload = struct.pack("<B??BBHHhh", port, True, False, i.sensor_type, i.mode,
                                  raw, 1023 - raw, scaled, scaled)
        elif op == BATTERY:
            payload = struct.pack("<H", self.battery_mv)
        elif op == KEEP_ALIVE:
            payload = struct.pack("<I", 600000)
        elif op == DEVICE_INFO:
            mac = bytes(int(x, 16) for x in self.host.split(":")) + b"\0"
            payload = self.name.encode("ascii").ljust(15, b"\0") + mac + bytes(4) + struct.pack("<I", 0)
        elif op in (LS_WRITE, LS_STATUS, LS_READ):
            status, payload = self._lowspeed(op, body)
        else:
            status = 0xBE  # unknown command opcode
        if kind & 0x80:
            return None
        return bytes((0x02, op, status)) + payload

    def _lowspeed(self, op: int, body: bytes) -> tuple[int, bytes]:
        port = body[0]
        if port != self.sonar_port:
            return 0xE0, b"" if op != LS_READ else bytes(17)  # channel not configured
        if op == LS_WRITE:
            tx_len, rx_len = body[1], body[2]
            tx = body[3:3 + tx_len]
            if rx_len:
                self._i2c_reply[port] = self._sonar_register(tx[1], rx_len)
            return 0, b""
        if op == LS_STATUS:
            return 0, bytes((len(self._i2c_reply.get(port, b"")),))
        data = self._i2c_reply.pop(port, b"")
        return 0, bytes((len(data),)) + data.ljust(16, b"\0")

    def _sonar_register(self, register: int, size: int) -> bytes:
        regs = bytearray(0x60)
        regs[0x00:0x08] = b"V1.0\0\0\0\0"
        regs[0x08:0x10] = b"LEGO\0\0\0\0"
        regs[0x10:0x18] = b"Sonar\0\0\0"
        regs[0x42] = max(0, min(255, int(self.sonar_cm)))
        return bytes(regs[register:register + size])


class FakeNXTSock:
    """The socket-like link nxt-python's Brick sends telegrams through."""

    bsize = 60
    type = "usb"

    def __init__(self, brick: FakeNXT) -> None:
        self.brick = brick
        self.broken = False
        self._replies: deque[bytes] = deque()

    def __str__(self) -> str:
        return "FakeNXTSock"

    def send(self, data: bytes) -> None:
        if self.broken:
            raise ConnectionResetError("fake NXT: link lost")
        reply = self.brick.handle(bytes(data))
        if reply is not None:
            self._replies.append(reply)

    def recv(self) -> bytes:
        if self.broken:
            raise ConnectionResetError("fake NXT: link lost")
        if self.brick._hung.is_set():
            # A brick that stopped answering: block like a USB/Bluetooth read would.
            # The wait is interruptible, so the adapter's deadline can cut it short.
            while self.brick._hung.is_set():
                time.sleep(0.02)
            self._replies.clear()
            raise ConnectionResetError("fake NXT: reply lost")
        return self._replies.popleft()

    def close(self) -> None:
        self._replies.clear()


class FakeNXTBackend:
    """An nxt-python backend (``find(**kwargs)`` yields bricks) for ``nxt.locator.find``."""

    def __init__(self, brick: FakeNXT | None) -> None:
        self.brick = brick
        self.socks: list[FakeNXTSock] = []

    def find(self, **kwargs: object) -> Iterator[Any]:  # nxt.brick.Brick (nxt-python is untyped)
        import nxt.brick

        if self.brick is None or self.brick.gone:
            return
        sock = FakeNXTSock(self.brick)
        self.socks.append(sock)
        yield nxt.brick.Brick(sock)

    def drop_link(self) -> None:
        """The current connection fails from now on (cable pulled / Bluetooth dropped)."""
        for sock in self.socks:
            sock.broken = True
