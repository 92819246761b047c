"""Fail safe: whatever ends a run, the motors end it stopped.

:class:`FailSafe` wraps any :class:`~etrobo_dsl.devices.port.Device` for the length of
a run (``with FailSafe(device) as dev: ...``):

- every call into the device is guarded: an exception from the hardware library
  becomes a :class:`~etrobo_dsl.errors.DeviceError` naming the device, and the motors
  are stopped before it propagates;
- ``read()`` runs under a watchdog deadline (a sensor read that hangs raises
  :class:`~etrobo_dsl.errors.DeviceTimeout` instead of blocking the run);
- SIGINT (Ctrl-C) and SIGTERM are turned into :class:`RunAborted`, raised on the
  main thread at once, so the loop unwinds within the current control period; the
  previous handlers are restored when the run ends;
- leaving the ``with`` block (normal end, mechanism exception, abort) always calls
  ``stop_all`` with signals held off, so a second Ctrl-C cannot cut the stop short.

Stopping is not done inside the signal handler itself: the handler may run while the
main thread holds the transport's lock (nxt-python's brick lock), and a stop from
there would deadlock. Unwinding to ``__exit__`` takes microseconds.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable
from types import FrameType, TracebackType
from typing import Any, TypeVar

from etrobo_dsl.devices.deadline import deadline
from etrobo_dsl.devices.port import Device, Reading, Surface
from etrobo_dsl.errors import DeviceError, DeviceTimeout

T = TypeVar("T")

#: exit codes a shell expects after a signal (128 + signal number)
SIGNAL_EXIT = {signal.SIGINT: 130, signal.SIGTERM: 143}


class RunAborted(BaseException):
    """The run was stopped by a signal (Ctrl-C / SIGTERM).

    A ``BaseException`` like ``KeyboardInterrupt``, so a mechanism's
    ``except Exception`` cannot swallow it.
    """

    def __init__(self, signum: int) -> None:
        self.signum = signum
        super().__init__(f"stopped by {signal.Signals(signum).name}")

    @property
    def exit_code(self) -> int:
        return SIGNAL_EXIT.get(signal.Signals(self.signum), 128 + self.signum)


class FailSafe:
    """A :class:`Device` that forwards to ``device`` and stops its motors on every way out.

    ``read_deadline_s`` bounds one ``read()`` (default: 25 control periods, at least
    0.5 s: long enough for a Bluetooth round trip, short enough that the robot has not
    gone far). ``name`` appears in error messages (``"EV3 (ev3dev)"``).
    """

    def __init__(
        self,
        device: Device,
        *,
        name: str | None = None,
        read_deadline_s: float | None = None,
        handle_signals: bool = True,
    ) -> None:
        self.device = device
        self.name = name or type(device).__name__
        self.period_s = device.period_s
        self.read_deadline_s = (
            read_deadline_s if read_deadline_s is not None else max(0.5, 25 * device.period_s)
        )
        self.handle_signals = handle_signals
        self.fault: str | None = None  # why the run ended early, if it did
        self.stop_error: str | None = None  # set when even stopping failed
        self._previous: dict[int, Any] = {}
        self._holding = False  # signals are held off while stopping
        self._pending: int | None = None
        self._alarm = False  # the read watchdog's SIGALRM handler is installed

    # -- the Device port -------------------------------------------------------
    def read(self) -> Reading:
        if self._alarm:  # main thread: the handler is installed for the run, arm it per read
            def _read() -> Reading:
                signal.setitimer(signal.ITIMER_REAL, self.read_deadline_s)
                try:
                    return self.device.read()
                finally:
                    signal.setitimer(signal.ITIMER_REAL, 0)
        else:
            def _read() -> Reading:
                with deadline(self.read_deadline_s, f"{self.name}: sensor read", self._emergency_stop):
                    return self.device.read()

        return self._guard("read", _read)

    def write(self, left_pct: float, right_pct: float, steer_deg: float) -> None:
        self._guard("write", lambda: self.device.write(left_pct, right_pct, steer_deg))

    def sync(self) -> bool:
        return self._guard("sync", self.device.sync)

    def stop_all(self) -> None:
        self._stop()

    def calibration_sample(self, surface: Surface) -> float:
        return self._guard("calibration", lambda: self.device.calibration_sample(surface))

    def close(self) -> None:
        try:
            self.device.close()
        except Exception as exc:  # noqa: BLE001 - closing must not mask the run's outcome
            self.stop_error = self.stop_error or f"close failed: {exc}"

    def timing(self) -> dict[str, float | int]:
        """The wrapped adapter's loop statistics (empty if it keeps none)."""
        timing = getattr(self.device, "timing", None)
        return dict(timing()) if callable(timing) else {}

    # -- context ---------------------------------------------------------------
    def __enter__(self) -> "FailSafe":
        main = threading.current_thread() is threading.main_thread()
        if self.handle_signals and main:
            for signum in (signal.SIGINT, signal.SIGTERM):
                self._previous[signum] = signal.signal(signum, self._on_signal)
        if main and hasattr(signal, "setitimer") and self.read_deadline_s > 0:
            self._previous[signal.SIGALRM] = signal.signal(signal.SIGALRM, self._on_alarm)
            self._alarm = True
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if exc is not None and self.fault is None:
            self.fault = _describe(exc)
        try:
            self._stop()
        finally:
            if self._alarm:
                signal.setitimer(signal.ITIMER_REAL, 0)
                self._alarm = False
            for signum, handler in self._previous.items():
                signal.signal(signum, handler)
            self._previous.clear()

    # -- internals -------------------------------------------------------------
    def _on_signal(self, signum: int, frame: FrameType | None) -> None:
        if self._holding:
            self._pending = signum  # honoured once the stop is through
            return
        self.fault = f"stopped by {signal.Signals(signum).name}"
        raise RunAborted(signum)

    def _on_alarm(self, signum: int, frame: FrameType | None) -> None:
        # Raised inside the blocked read (PEP 475: a handler that raises ends the system
        # call), which unwinds any transport lock; _guard then stops the motors.
        raise DeviceTimeout(f"{self.name}: sensor read did not answer within {self.read_deadline_s:g} s",
                            hint="check the cable or Bluetooth link and that the device is switched on")

    def _guard(self, what: str, call: Callable[[], T]) -> T:
        try:
            return call()
        except (RunAborted, KeyboardInterrupt):
            raise
        except DeviceError as exc:
            self.fault = self.fault or str(exc)
            self._stop()
            raise
        except Exception as exc:  # noqa: BLE001 - any library failure means: stop, then report
            self.fault = self.fault or f"{self.name}: {what} failed: {type(exc).__name__}: {exc}"
            self._stop()
            raise DeviceError(self.fault, hint="the motors were stopped") from exc

    def _emergency_stop(self) -> None:
        """Called from the watchdog thread when a read overran its deadline off the main thread."""
        try:
            self.device.stop_all()
        except Exception:  # noqa: BLE001 - the main thread's stop will retry and report
            pass

    def _stop(self) -> None:
        self._holding = True
        try:
            errors: list[str] = []
            for _attempt in range(2):  # one retry: a single lost command must not leave motors on
                try:
                    self.device.stop_all()
                    errors.clear()
                    break
                except Exception as exc:  # noqa: BLE001
                    errors.append(f"{type(exc).__name__}: {exc}")
            if errors:
                self.stop_error = (
                    f"{self.name}: could not stop the motors ({errors[-1]}); "
                    "stop the robot by hand"
                )
        finally:
            self._holding = False
        if self._pending is not None:
            signum, self._pending = self._pending, None
            self.fault = self.fault or f"stopped by {signal.Signals(signum).name}"
            raise RunAborted(signum)


def _describe(exc: BaseException) -> str:
    if isinstance(exc, RunAborted):
        return str(exc)
    if isinstance(exc, KeyboardInterrupt):
        return "stopped by SIGINT"
    return f"{type(exc).__name__}: {exc}"
