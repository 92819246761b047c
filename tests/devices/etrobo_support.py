"""Helpers for the etrobo-python tests: the real library in a subprocess against our
sim-server or a scripted fake simulator, all on 127.0.0.1 (the library's fixed ports
54001-54004; these tests run one at a time)."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Callable

from etrobo_dsl.simserver import protocol as p

ROOT = Path(__file__).resolve().parents[2]
ENV = {**os.environ, "PYTHONUNBUFFERED": "1"}


def cli(*args: str, timeout: float = 90.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "etrobo_dsl", *args], capture_output=True,
                          text=True, timeout=timeout, cwd=ROOT, env=ENV)


def start_cli(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen([sys.executable, "-m", "etrobo_dsl", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd=ROOT, env=ENV)


def wait_listening(port: int = 54001, timeout: float = 30.0) -> None:
    """Until something is bound to UDP ``port`` on 127.0.0.1."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return  # taken: the server is up
        finally:
            s.close()
        time.sleep(0.05)
    raise TimeoutError(f"nothing listens on UDP {port}")


SKIP = b"skip"


class FakeSimulator:
    """A scripted peer: answers each controller datagram with the world one period on,
    until ``misbehave(n, packet)`` returns something else to send (None: stay silent;
    ``SKIP``: the datagram of this period is lost, the next period's is sent)."""

    def __init__(self, misbehave: Callable[[int, bytearray], bytes | None] | None = None,
                 period_us: int = 10_000) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", p.PORTS["left"][0]))
        self.sock.settimeout(0.1)
        self.misbehave = misbehave
        self.period_us = period_us
        self.received: list[bytes] = []
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def packet(self, t_us: int) -> bytearray:
        buf = p.new_packet(p.MAGIC_RX, t_us, t_us)
        p.put(buf, p.RX, "reflect", 40)
        p.put(buf, p.RX, "sonar", 255)
        return buf

    def run(self) -> None:
        t_us, n = self.period_us, 0
        while not self.stop.is_set():
            try:
                data, _addr = self.sock.recvfrom(p.SIZE + 1)
            except socket.timeout:
                continue
            self.received.append(data)
            peer = ("127.0.0.1", p.PORTS["left"][1])
            if len(self.received) == 1:  # the handshake: twice the first period
                self.sock.sendto(self.packet(t_us), peer)
                self.sock.sendto(self.packet(t_us), peer)
                continue
            n += 1
            t_us += self.period_us
            out: bytes | None = self.packet(t_us)
            if self.misbehave is not None:
                out = self.misbehave(n, self.packet(t_us))
                if out is SKIP:
                    t_us += self.period_us
                    out = self.packet(t_us)
            if out is not None:
                self.sock.sendto(out, peer)

    def close(self) -> None:
        self.stop.set()
        self.thread.join(5)
        self.sock.close()

    def powers(self, slot: int) -> list[int]:
        return [p.get(d, p.TX, "power", slot=slot)[0] for d in self.received if len(d) == p.SIZE]
