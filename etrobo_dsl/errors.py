"""One exception hierarchy for the package.

Every user-facing error knows its exit code (like click's exceptions) and, where it
has one, the source location it is about.  Lint findings are *not* exceptions: they
are :class:`etrobo_dsl.diagnostics.Diagnostic` values.
"""

from __future__ import annotations

from etrobo_dsl.ir import Span


class EtroboError(Exception):
    """Base class. ``exit_code`` is what the CLI exits with."""

    exit_code = 2

    def __init__(self, message: str, span: Span | None = None, hint: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.span = span
        self.hint = hint

    def __str__(self) -> str:
        where = f"{self.span}: " if self.span is not None else ""
        tail = f"\n  hint: {self.hint}" if self.hint else ""
        return f"{where}{self.message}{tail}"


class UsageError(EtroboError):
    """Bad command-line usage or unreadable input (exit 2)."""

    exit_code = 2


class StrategyError(EtroboError):
    """The strategy has error-level findings and cannot be run (exit 1)."""

    exit_code = 1

    def __init__(self, message: str, diagnostics: tuple[object, ...] = (), span: Span | None = None) -> None:
        super().__init__(message, span)
        self.diagnostics = diagnostics


class CourseError(EtroboError):
    """A course or robot profile file is missing or malformed (exit 2)."""

    exit_code = 2


class DeviceError(EtroboError):
    """A device is absent, not answering or failed during a run (exit 2)."""

    exit_code = 2


class DeviceTimeout(DeviceError):
    """A device did not answer within its deadline."""
