"""``--scheduler`` pointing at something that is not a Dask scheduler ends in a clear
error within a few seconds: a peer that never answers, one that sends garbage, an HTTP
server, a refused port.  Everything listens on loopback only."""

from __future__ import annotations

import socket
import struct
import threading
from typing import Any, Callable, Iterator

import pytest

from etrobo_dsl.errors import UsageError

pytest.importorskip("distributed")

from etrobo_dsl.trials.executor import DaskExecutor  # noqa: E402

#: the tests' connect timeout (the default is longer); the guard below is far above it
TIMEOUT_S = 1.0
GUARD_S = 30.0


def _silent(conn: socket.socket) -> None:
    conn.recv(4096)  # read the handshake, then say nothing until the test closes us


def _garbage(conn: socket.socket) -> None:
    conn.sendall(b"\xff" * 64 + b"not the dask protocol" * 10)
    conn.recv(4096)


def _huge_frame(conn: socket.socket) -> None:
    # a well-formed header announcing a 1 PiB message: decoding it raises MemoryError
    conn.sendall(struct.pack("<Q", 2**50) + b"\0" * 64)
    conn.recv(4096)


def _http(conn: socket.socket) -> None:
    conn.recv(4096)
    conn.sendall(b"HTTP/1.0 400 Bad Request\r\nContent-Type: text/html\r\n"
                 b"Content-Length: 11\r\n\r\nbad request")


@pytest.fixture
def peer(request: pytest.FixtureRequest) -> Iterator[str]:
    """A loopback server that handles every connection with ``request.param``."""
    handle: Callable[[socket.socket], None] = request.param
    server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    server.settimeout(0.2)
    stop = threading.Event()
    conns: list[socket.socket] = []

    def serve() -> None:
        while not stop.is_set():
            try:
                conn, _ = server.accept()
            except (socket.timeout, OSError):
                continue
            conns.append(conn)
            conn.settimeout(GUARD_S)
            threading.Thread(target=_quietly, args=(handle, conn), daemon=True).start()

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    yield f"tcp://127.0.0.1:{server.getsockname()[1]}"
    stop.set()
    thread.join(5)
    for conn in conns:
        conn.close()
    server.close()


def _quietly(handle: Callable[[socket.socket], None], conn: socket.socket) -> None:
    try:
        handle(conn)
    except OSError:
        pass


def _connect_in_thread(address: str) -> BaseException | None:
    """What DaskExecutor(address) raised, or fail if it did not end within the guard."""
    box: dict[str, Any] = {}

    def attempt() -> None:
        try:
            DaskExecutor(address, connect_timeout_s=TIMEOUT_S).close()
            box["error"] = None
        except BaseException as exc:  # noqa: BLE001 - inspected by the test
            box["error"] = exc

    worker = threading.Thread(target=attempt, daemon=True)
    worker.start()
    worker.join(GUARD_S)
    assert not worker.is_alive(), f"connecting to {address} hung"
    return box["error"]


@pytest.mark.parametrize("peer", [_silent, _garbage, _huge_frame, _http], indirect=True,
                         ids=["never-answers", "garbage", "huge-frame", "http"])
def test_a_peer_that_is_not_a_scheduler_is_a_clear_error(peer: str) -> None:
    error = _connect_in_thread(peer)
    assert isinstance(error, UsageError), repr(error)
    text = str(error)
    assert f"cannot reach the Dask scheduler at {peer}" in text
    assert "dask scheduler" in text  # the hint says how to start one
    assert "Traceback" not in text


def test_a_refused_port_is_a_clear_error() -> None:
    with socket.socket() as s:  # a port that was free a moment ago: nothing listens on it
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    error = _connect_in_thread(f"tcp://127.0.0.1:{port}")
    assert isinstance(error, UsageError) and "cannot reach the Dask scheduler" in str(error)
    assert "connection refused" in str(error) and "Timed out" not in str(error), str(error)


@pytest.mark.parametrize(("address", "why"), [
    ("tcp://127.0.0.1:notaport", "the port 'notaport' is not a number"),
    ("tcp://127.0.0.1:99999", "the port '99999' is not a number from 1 to 65535"),
    ("tcp://127.0.0.1", "no port"),
    ("nonsense", "no port"),
    ("tcp://:::", "IPv6 host is written in brackets"),
    ("tcp://[::1", "IPv6 host is written [HOST]:PORT"),
    ("tcp://:8786", "no host"),
    ("inproc://x", "the scheme 'inproc' is not supported"),
    ("tcp://127.0.0.1:87\x1b[2J86", "control character"),
])
def test_a_malformed_address_is_refused_before_anything_is_contacted(
        address: str, why: str, monkeypatch: pytest.MonkeyPatch) -> None:
    def no_contact(*_args: Any, **_kwargs: Any) -> Any:
        raise AssertionError("a malformed address was contacted")

    monkeypatch.setattr(socket, "create_connection", no_contact)
    error = _connect_in_thread(address)
    assert isinstance(error, UsageError), repr(error)
    assert "malformed address" in str(error) and why in str(error), str(error)
    assert "Dask protocol" not in str(error)


def test_a_timeout_that_is_not_positive_is_refused() -> None:
    with pytest.raises(UsageError, match="positive"):
        DaskExecutor("tcp://127.0.0.1:9", connect_timeout_s=0)


@pytest.mark.parametrize("peer", [_http], indirect=True, ids=["http"])
def test_the_trials_command_reports_it_in_one_line(peer: str, monkeypatch: pytest.MonkeyPatch,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    from trials_support import TINY

    from etrobo_dsl.cli.main import main
    from etrobo_dsl.trials import executor

    monkeypatch.setattr(executor, "DASK_CONNECT_TIMEOUT_S", TIMEOUT_S)
    box: dict[str, int] = {}
    worker = threading.Thread(target=lambda: box.update(code=main(
        ["trials", str(TINY), "-n", "2", "--engine", "dask", "--scheduler", peer,
         "--trial-fn", "trial_fakes:fake_sim"])), daemon=True)
    worker.start()
    worker.join(GUARD_S)
    assert not worker.is_alive(), "the trials command hung"
    err = capsys.readouterr().err
    assert box.get("code") == 2, err
    assert f"cannot reach the Dask scheduler at {peer}" in err and "Traceback" not in err
