"""The seed's step climb, open loop through the port (tests only)."""

from __future__ import annotations

from etrobo_dsl.sim import Simulator
from tests.sim.drive import drive, trace_step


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
