"""Tiny port-only drivers for the simulator tests (the real mechanisms live elsewhere)."""

from __future__ import annotations

from etrobo_dsl.sim import Simulator

#: the last few simulators' calibrations by id (the simulator kept with it, so the id is
#: its own); not a WeakKeyDictionary: the compiled build's Simulator has no weak references
_CAL: dict[int, tuple[Simulator, tuple[float, float]]] = {}


def normalised(sim: Simulator, raw: float) -> float:
    """0 = black .. 1 = white, from the sim's calibration samples (seed REQ03-03)."""
    kept = _CAL.get(id(sim))
    if kept is not None:
        cal = kept[1]
    else:
        b = sum(sim.calibration_sample("black") for _ in range(5)) / 5
        w = sum(sim.calibration_sample("white") for _ in range(5)) / 5
        cal = (b, w)
        if len(_CAL) >= 8:
            del _CAL[next(iter(_CAL))]
        _CAL[id(sim)] = (sim, cal)
    return (raw - cal[0]) / (cal[1] - cal[0])


def trace_step(sim: Simulator, power: float, edge: str = "left", gain: float = 120.0,
               limit_deg: float = 50.0) -> float:
    """One tick of a proportional edge tracer; returns the normalised light it saw."""
    r = sim.read()
    n = normalised(sim, r.light_raw)
    err = n - 0.5
    steer = gain * err if edge == "left" else -gain * err
    steer = max(-limit_deg, min(limit_deg, steer))
    sim.write(power, power, steer)
    return n


def trace(sim: Simulator, power: float, seconds: float, edge: str = "left", gain: float = 120.0,
          until=None) -> bool:
    """Trace for ``seconds`` or until ``until(sim)``; False when the run ended."""
    for _ in range(int(round(seconds / sim.period_s))):
        trace_step(sim, power, edge, gain)
        if not sim.sync():
            return False
        if until is not None and until(sim):
            return True
    return True


def drive(sim: Simulator, left: float, right: float, steer: float, seconds: float) -> bool:
    """Open loop for ``seconds``."""
    for _ in range(int(round(seconds / sim.period_s))):
        sim.read()
        sim.write(left, right, steer)
        if not sim.sync():
            return False
    return True


def drive_distance(sim: Simulator, left: float, right: float, steer: float, distance_mm: float,
                   limit_s: float = 10.0) -> bool:
    """Open loop until the mean encoder distance changed by ``distance_mm`` (sign ignored)."""
    r0 = sim.read()
    start = (r0.enc_left_deg + r0.enc_right_deg) / 2
    per_deg = 3.141592653589793 * 2 * sim.r_wheel / 360
    for _ in range(int(limit_s / sim.period_s)):
        r = sim.read()
        if abs((r.enc_left_deg + r.enc_right_deg) / 2 - start) * per_deg >= abs(distance_mm):
            return True
        sim.write(left, right, steer)
        if not sim.sync():
            return False
    return True
