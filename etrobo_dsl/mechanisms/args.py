"""Reading constructor arguments: ``args`` maps every catalog parameter to its value in
canonical units (the binder fills defaults; an optional parameter left out is None)."""

from __future__ import annotations

from typing import Callable, Mapping, cast

from etrobo_dsl.errors import EtroboError


class MechanismError(EtroboError):
    """A mechanism cannot run with what it was given (exit 2)."""

    exit_code = 2


def value_arg(args: Mapping[str, object], key: str) -> object:
    """A ``value`` argument (a layout, a route) produced by an earlier action.

    Read when the consuming action starts, not when it is built: the binder may pass a
    mapping it fills later, or a zero-argument callable that returns the value.
    """
    value = args.get(key)
    if callable(value):
        value = cast(Callable[[], object], value)()
    return value


def num(args: Mapping[str, object], key: str, default: float) -> float:
    """``args[key]`` as a float, ``default`` when absent or None."""
    value = args.get(key)
    if value is None:
        return default
    return float(value)  # type: ignore[arg-type]


def opt_num(args: Mapping[str, object], key: str) -> float | None:
    """``args[key]`` as a float, or None when absent."""
    value = args.get(key)
    return None if value is None else float(value)  # type: ignore[arg-type]


def side_sign(args: Mapping[str, object], key: str, default: str = "left") -> float:
    """+1 for ``left``, -1 for ``right`` (an enum argument)."""
    return 1.0 if str(args.get(key) or default) == "left" else -1.0


def robot_value(robot: Mapping[str, float], key: str, default: float) -> float:
    value = robot.get(key)
    return default if value is None else float(value)
