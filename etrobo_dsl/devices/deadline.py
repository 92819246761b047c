"""Deadlines for device calls that may block (a brick that stops answering).

On the main thread of a POSIX process a deadline is a one-shot ``SIGALRM`` timer: it
interrupts a blocking system call (a socket ``recv``, a sleep) and raises
:class:`~etrobo_dsl.errors.DeviceTimeout` right there, so the run never hangs on a
dead link. Elsewhere (another thread, Windows) the call runs undisturbed and a
watchdog thread calls ``on_expire`` (the fail-safe stops the motors) when the
deadline passes; the late call's result is then rejected with the same error.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from types import FrameType

from etrobo_dsl.errors import DeviceTimeout


def _alarm_usable() -> bool:
    return hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()


@contextmanager
def deadline(seconds: float | None, what: str, on_expire: Callable[[], None] | None = None) -> Iterator[None]:
    """Run the ``with`` body within ``seconds`` or raise :class:`DeviceTimeout` naming ``what``.

    ``None`` or a non-positive value means no deadline. Nested deadlines are not
    supported (the inner one would cancel the outer timer); callers keep them flat.
    """
    if seconds is None or seconds <= 0:
        yield
        return
    message = f"{what} did not answer within {seconds:g} s"
    hint = "check the cable or Bluetooth link and that the device is switched on"
    if _alarm_usable():
        # No on_expire here: the handler runs on the thread that may hold the
        # transport's lock; raising unwinds it and the caller's finally stops safely.
        def _expired(signum: int, frame: FrameType | None) -> None:
            raise DeviceTimeout(message, hint=hint)

        previous = signal.signal(signal.SIGALRM, _expired)
        signal.setitimer(signal.ITIMER_REAL, seconds)
        try:
            yield
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
        return
    fired = threading.Event()

    def _watch() -> None:
        fired.set()
        if on_expire is not None:
            on_expire()

    timer = threading.Timer(seconds, _watch)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
    if fired.is_set():
        raise DeviceTimeout(message, hint=hint)
