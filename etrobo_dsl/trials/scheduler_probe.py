"""Make sure an address given to ``--scheduler`` is a Dask scheduler, within a deadline.

``distributed.Client(address, timeout=...)`` bounds only the TCP connect: a peer that
accepts and never answers (or speaks HTTP) leaves the handshake read waiting for ever,
and one that sends garbage makes the frame decoder fail with ``MemoryError`` or
``ValueError``.  So before a client is made, :func:`probe_scheduler` opens one comm,
asks the peer who it is (the scheduler's ``identity`` handler) and checks the answer,
all under one overall deadline, in a thread of its own that is abandoned if the
deadline passes.  Every way of failing becomes :class:`SchedulerUnreachable`.
"""

from __future__ import annotations

import asyncio
import socket
import threading
from typing import Any, Callable, TypeVar

T = TypeVar("T")


class MalformedAddress(ValueError):
    """``--scheduler`` is not a ``tcp://HOST:PORT`` address; the text says why."""


def parse_scheduler_address(address: str) -> tuple[str, int]:
    """``(host, port)`` of ``tcp://HOST:PORT`` (or ``HOST:PORT``; an IPv6 host in
    brackets), or :class:`MalformedAddress` saying what is wrong, before anything is
    contacted."""
    scheme, sep, rest = address.partition("://")
    if not sep:
        scheme, rest = "tcp", address
    if scheme != "tcp":
        raise MalformedAddress(f"the scheme '{scheme}' is not supported (only tcp://)")
    if not rest or any(c.isspace() or not c.isprintable() for c in rest):
        raise MalformedAddress("no host" if not rest else "a space or control character in it")
    if rest.startswith("["):
        host, bracket, tail = rest[1:].partition("]")
        if not bracket or not tail.startswith(":"):
            raise MalformedAddress("an IPv6 host is written [HOST]:PORT")
        port_text = tail[1:]
    else:
        host, colon, port_text = rest.rpartition(":")
        if not colon:
            raise MalformedAddress("no port (HOST:PORT)")
        if ":" in host:
            raise MalformedAddress("an IPv6 host is written in brackets, [HOST]:PORT")
    if not host:
        raise MalformedAddress("no host before the port")
    if not port_text.isdigit() or not 1 <= int(port_text) <= 65535:
        raise MalformedAddress(f"the port '{port_text}' is not a number from 1 to 65535")
    return host, int(port_text)


def _tcp_reachable(host: str, port: int, timeout_s: float) -> None:
    """Open (and close) a plain TCP connection, so that a refused port or an unknown
    host is said as such at once (Dask's connect retries them until its timeout)."""
    try:
        socket.create_connection((host, port), timeout=timeout_s).close()
    except ConnectionRefusedError:
        raise SchedulerUnreachable("connection refused: nothing listens on that port") from None
    except socket.gaierror as exc:
        raise SchedulerUnreachable(f"unknown host '{host}' ({exc.strerror})") from None
    except (socket.timeout, TimeoutError):
        raise SchedulerUnreachable(f"no answer within {timeout_s:g} s") from None
    except OSError as exc:
        raise SchedulerUnreachable(exc.strerror or str(exc)) from None


class SchedulerUnreachable(Exception):
    """No Dask scheduler answered at the address; ``why`` says how it failed."""

    def __init__(self, why: str) -> None:
        super().__init__(why)
        self.why = why


def within(seconds: float, fn: Callable[[], T], what: str) -> T:
    """``fn()`` run in a daemon thread; :class:`SchedulerUnreachable` if it raises or
    has not returned after ``seconds`` (the thread is then left to finish on its own:
    a blocked socket read cannot be interrupted from outside)."""
    box: dict[str, Any] = {}

    def target() -> None:
        try:
            box["value"] = fn()
        except BaseException as exc:  # noqa: BLE001 - reported to the caller below
            box["error"] = exc

    worker = threading.Thread(target=target, name=f"etrobo-dsl {what}", daemon=True)
    worker.start()
    worker.join(seconds)
    if worker.is_alive():
        raise SchedulerUnreachable(f"no answer within {seconds:g} s")
    if "error" in box:
        exc = box["error"]
        if isinstance(exc, SchedulerUnreachable):
            raise exc
        if isinstance(exc, (KeyboardInterrupt, SystemExit)):
            raise exc
        raise SchedulerUnreachable(_describe(exc))
    return box["value"]  # type: ignore[no-any-return]


def _describe(exc: BaseException) -> str:
    name = type(exc).__name__
    text = str(exc).strip().splitlines()[0][:160] if str(exc).strip() else ""
    detail = f"{name}: {text}" if text else name
    if isinstance(exc, OSError):  # refused, reset, closed, or the connect timed out
        return detail
    # MemoryError: a garbage frame length asked for terabytes; ValueError, TypeError,
    # msgpack's errors...: bytes that do not decode as Dask messages
    return f"the peer's answer is not the Dask protocol ({detail})"


async def _ask_identity(address: str, timeout_s: float) -> dict[str, Any]:
    from distributed.comm import connect

    # deserialize=False: nothing the peer sends is unpickled, only msgpack-decoded
    comm = await connect(address, timeout=timeout_s, deserialize=False)
    try:
        await comm.write({"op": "identity", "reply": True})
        answer = await comm.read()
    finally:
        comm.abort()
    if not isinstance(answer, dict):
        raise SchedulerUnreachable("the peer answered, but not as a Dask scheduler")
    return answer


def probe_scheduler(address: str, timeout_s: float) -> dict[str, Any]:
    """The scheduler's ``identity`` answer, or :class:`SchedulerUnreachable` within
    about ``timeout_s`` (connect and answer together) plus a second of slack."""

    try:
        host, port = parse_scheduler_address(address)
    except MalformedAddress as exc:
        raise SchedulerUnreachable(f"malformed address: {exc}") from None
    within(timeout_s + 1.0, lambda: _tcp_reachable(host, port, timeout_s), "scheduler connect")

    def run() -> dict[str, Any]:
        return asyncio.run(asyncio.wait_for(_ask_identity(address, timeout_s), timeout_s))

    try:
        answer = within(timeout_s + 1.0, run, "scheduler probe")
    except SchedulerUnreachable as exc:
        if exc.why.startswith("TimeoutError"):
            raise SchedulerUnreachable(f"no answer within {timeout_s:g} s") from None
        raise
    if answer.get("type") != "Scheduler":
        kind = answer.get("type")
        raise SchedulerUnreachable(
            f"the peer is a {kind}, not a scheduler" if isinstance(kind, str) and kind
            else "the peer answered, but not as a Dask scheduler")
    return answer
