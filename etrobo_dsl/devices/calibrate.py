"""The calibration flow on a real robot: wait for the user, then sample the light sensor.

REQ03-01/02 (seed): read the light value on black and on white before the run. The
user puts the sensor over the surface and confirms with Enter or the touch sensor
(press and release, like the seed's start button); the adapter then averages a short
burst of readings, so one noisy sample does not set the threshold.
"""

from __future__ import annotations

import select
import sys
from collections.abc import Callable
from typing import IO, Protocol

from etrobo_dsl.devices.port import Surface

#: readings averaged per calibration sample (assumption: 20 periods, 0.2 s at 10 ms)
SAMPLES = 20


class CalibrationPrompt(Protocol):
    """How the user is asked and how they confirm."""

    def show(self, message: str) -> None: ...

    def confirmed(self) -> bool:
        """Non-blocking: True once the user has confirmed the last message."""
        ...


class StreamPrompt:
    """Prompts on ``out`` and takes a line on ``inp`` (a terminal or a pipe) as "confirmed".

    On a terminal the check never blocks (``select``), so the touch button works at
    the same time; on a pipe or a file it reads the next line (EOF counts as yes).
    """

    def __init__(self, inp: IO[str] | None = None, out: IO[str] | None = None) -> None:
        self.inp = inp if inp is not None else sys.stdin
        self.out = out if out is not None else sys.stderr

    def show(self, message: str) -> None:
        print(message, file=self.out, flush=True)

    def confirmed(self) -> bool:
        try:
            interactive = self.inp.isatty()
            fd = self.inp.fileno()
        except (AttributeError, OSError, ValueError):
            interactive, fd = False, -1
        if interactive:
            ready, _w, _x = select.select([fd], [], [], 0)
            if not ready:
                return False
        self.inp.readline()
        return True


def wait_for_user(
    message: str,
    prompt: CalibrationPrompt | None,
    touch: Callable[[], bool] | None,
    sleep: Callable[[float], None],
    period_s: float,
) -> None:
    """Show ``message`` and return when the user confirms (Enter, or touch pressed and released).

    With neither a prompt nor a touch sensor there is nobody to wait for: it returns
    at once (scripted runs, rehearsal).
    """
    if prompt is None and touch is None:
        return
    if prompt is not None:
        prompt.show(message)
    pressed = False
    while True:
        if prompt is not None and prompt.confirmed():
            return
        if touch is not None:
            now = touch()
            if pressed and not now:
                return
            pressed = pressed or now
        sleep(period_s)


def sample_light(
    surface: Surface,
    *,
    read_light: Callable[[], float],
    touch: Callable[[], bool] | None,
    prompt: CalibrationPrompt | None,
    sleep: Callable[[float], None],
    period_s: float,
    samples: int = SAMPLES,
) -> float:
    """Ask for ``surface``, then return the mean raw light over ``samples`` periods."""
    how = "press Enter or the touch sensor" if touch is not None else "press Enter"
    wait_for_user(f"calibration: put the light sensor over {surface.upper()}, then {how}",
                  prompt, touch, sleep, period_s)
    total = 0.0
    for _ in range(samples):
        total += read_light()
        sleep(period_s)
    return total / samples
