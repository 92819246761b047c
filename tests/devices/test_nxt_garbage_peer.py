"""The nxt backend's socket link (``--address HOST:PORT``, an ``nxt-server``) against a
loopback peer that is not one: every answer is a clear protocol error naming the
address, never a decoding error from deep inside nxt-python."""

from __future__ import annotations

import socket
import threading
from typing import Callable, Iterator

import pytest

from etrobo_dsl.errors import DeviceError
from etrobo_dsl.robot import load_robot

pytest.importorskip("nxt")

from etrobo_dsl.devices.nxt import NXTDevice  # noqa: E402


def _binary(conn: socket.socket) -> None:
    conn.recv(16)
    conn.sendall(b"\xb5\x00\xff garbage")  # the handshake answer is not ASCII
    conn.recv(16)


def _text_then_garbage(conn: socket.socket) -> None:
    conn.recv(16)
    conn.sendall(b"usb")  # a plausible handshake answer...
    while conn.recv(64):  # ...then nonsense to every direct command
        conn.sendall(b"\xb5\xb5")


def _closes(conn: socket.socket) -> None:
    conn.recv(16)  # says nothing and hangs up


@pytest.fixture
def peer(request: pytest.FixtureRequest) -> Iterator[str]:
    handle: Callable[[socket.socket], None] = request.param
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    server.settimeout(10)

    def serve() -> None:
        try:
            conn, _ = server.accept()
        except OSError:
            return
        with conn:
            conn.settimeout(10)
            try:
                handle(conn)
            except OSError:
                pass

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    yield f"127.0.0.1:{server.getsockname()[1]}"
    server.close()
    thread.join(10)


@pytest.mark.parametrize("peer", [_binary, _text_then_garbage, _closes], indirect=True,
                         ids=["binary-handshake", "garbage-replies", "hangs-up"])
def test_a_peer_that_is_not_an_nxt_is_a_protocol_error(peer: str) -> None:
    with pytest.raises(DeviceError) as info:
        NXTDevice(load_robot("nxtrike"), address=peer, connect_timeout_s=5.0)
    text = str(info.value)
    assert peer in text, text
    assert "does not speak the NXT protocol" in text, text
    assert "codec" not in text and "Traceback" not in text, text
