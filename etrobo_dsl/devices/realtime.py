"""Real-time pacing for hardware adapters: fixed-period deadlines and overrun accounting.

A real robot cannot step its world like the simulator; ``sync()`` instead sleeps until
the next period deadline on a monotonic clock. When a tick's work overruns its period
the loop does not try to catch up with a burst of short ticks (the controllers assume
a steady period): it counts the missed deadline and re-anchors the schedule at "now".

The clock and the sleep function are injectable so tests and the rehearsal mode can
run the real adapter code on simulated time.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

Clock = Callable[[], float]
Sleep = Callable[[float], None]


@dataclass(slots=True)
class LoopTimer:
    """Paces a control loop at ``period_s`` and keeps loop-time statistics.

    ``loop time`` is the time from one tick's start (the previous deadline, or the
    previous wake-up after an overrun) to the moment ``wait`` is called: the work the
    runtime did in that period. A tick whose work took longer than the period is a
    missed deadline.
    """

    period_s: float
    clock: Clock = time.monotonic
    sleep: Sleep = time.sleep
    ticks: int = 0
    missed: int = 0
    total_loop_s: float = 0.0
    max_loop_s: float = 0.0
    _tick_start: float | None = field(default=None, repr=False)
    _started: float | None = field(default=None, repr=False)

    def start(self) -> None:
        """Begin the schedule now (the first tick starts at this instant)."""
        self._started = self._tick_start = self.clock()

    def elapsed_s(self) -> float:
        """Seconds since :meth:`start` on the loop's clock (0 before it)."""
        return 0.0 if self._started is None else self.clock() - self._started

    def wait(self) -> None:
        """Account this tick and sleep until the next deadline."""
        if self._tick_start is None:
            self.start()
        start = self._tick_start if self._tick_start is not None else self.clock()
        now = self.clock()
        loop = now - start
        self.ticks += 1
        self.total_loop_s += loop
        self.max_loop_s = max(self.max_loop_s, loop)
        deadline = start + self.period_s
        if now > deadline:
            # Overrun: skip the lost deadlines instead of bursting to catch up.
            self.missed += 1
            self._tick_start = now
            return
        self.sleep(deadline - now)
        self._tick_start = deadline

    def timing(self) -> dict[str, float | int]:
        """Loop statistics: what ``run`` prints at the end and stores in the trace."""
        mean = self.total_loop_s / self.ticks if self.ticks else 0.0
        return {
            "period_ms": round(self.period_s * 1000.0, 3),
            "ticks": self.ticks,
            "mean_loop_ms": round(mean * 1000.0, 3),
            "max_loop_ms": round(self.max_loop_s * 1000.0, 3),
            "deadlines_missed": self.missed,
        }


def format_timing(timing: dict[str, float | int]) -> str:
    """One line for the end of a run: ``loop 10 ms: mean 1.2 ms, max 3.4 ms, 0 of 812 late``."""
    return (
        f"loop {timing.get('period_ms', 0):g} ms: mean {timing.get('mean_loop_ms', 0):.3f} ms, "
        f"max {timing.get('max_loop_ms', 0):.3f} ms, "
        f"{timing.get('deadlines_missed', 0)} of {timing.get('ticks', 0)} deadlines missed"
    )
