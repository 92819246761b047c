"""The seed's step climb and Figure L manoeuvre, open loop through the port (tests only)."""

from __future__ import annotations

from etrobo_dsl.sim import Simulator
from tests.sim.drive import drive, drive_distance, normalised, trace_step


def wait_stall(sim: Simulator, power: float, edge: str, stall_s: float = 0.2, limit_s: float = 10.0,
               trace: bool = True) -> bool:
    """Trace (or drive straight) until the rear encoders have not changed for ``stall_s``."""
    last = None
    since = 0.0
    for _ in range(int(limit_s / sim.period_s)):
        r = sim.read()
        enc = (int(r.enc_left_deg), int(r.enc_right_deg))
        if enc == last:
            since += sim.period_s
            if since >= stall_s:
                return True
        else:
            since, last = 0.0, enc
        if trace:
            trace_step(sim, power, edge, gain=60.0)
        else:
            sim.write(power, power, 0.0)
        if not sim.sync():
            return False
    return False


def climb(sim: Simulator) -> bool:
    """Seed: full-power surge lifts the front wheel, low power until the rear wheels stall
    against the edge, then more power to climb the rear wheels."""
    if not drive(sim, 100, 100, 0, 0.25):
        return False
    if not wait_stall(sim, 30, "right", 0.1, 3.0, trace=False):
        return False
    return drive(sim, 80, 80, 0, 0.4)


def figure_l(sim: Simulator, back_up_mm: float) -> bool:
    """Seed's Figure L: stall at the step, climb, trace the right edge to the T, back up,
    turn 55 deg at 80/0 for 50 mm, trace the left edge down. False if the run ended."""
    if not wait_stall(sim, 40, "right"):  # seed 01-09: climb on the right side of the line
        return False
    if not climb(sim):
        return False
    black_mm = 0.0
    for _ in range(int(6.0 / sim.period_s)):  # trace right edge until the T (black under the sensor)
        n = trace_step(sim, 35, "right", gain=60.0)
        black_mm = black_mm + abs(sim.truth.speed_mm_s) * sim.period_s if n < 0.15 else 0.0
        if not sim.sync():
            return False
        if black_mm >= 8.0:
            break
    if not drive(sim, 0, 0, 0, 0.2):
        return False
    if back_up_mm > 0 and not drive_distance(sim, -30, -30, 0, back_up_mm):
        return False
    if not drive_distance(sim, 80, 0, 55, 50):
        return False
    for _ in range(int(5.0 / sim.period_s)):
        trace_step(sim, 35, "left", gain=60.0)
        if not sim.sync():
            return False
    return True
