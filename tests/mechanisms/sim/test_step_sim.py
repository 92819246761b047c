"""Rear-wheel stop against a step and the seed's front-lift climb, in the simulator."""

from __future__ import annotations

import pytest

from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.mechanisms.control.pid import PID
from etrobo_dsl.mechanisms.detection.wheel_stall import WheelStall
from etrobo_dsl.mechanisms.running.climb_step import ClimbStep
from etrobo_dsl.mechanisms.running.drive import Drive
from etrobo_dsl.mechanisms.running.line_trace import LineTrace
from tests.mechanisms.sim.harness import Loop, Phase

pytest.importorskip("pymunk")

ON_BOARD = ("step", "step", "step")
CLIMB_ARGS = {"surge": 100.0, "surge_time": 0.25, "low": 35.0, "climb": 100.0, "stall": 0.2,
              "climb_time": 0.6}


def approach(loop: Loop, window_s: float, speed: float = 30.0, edge: str = "left"
             ) -> tuple[float, float]:
    """Trace into the step until the rear-wheel stop; (time blocked, time detected)."""
    trace = LineTrace({"edge": edge, "profile": PID({"kp": 1.0, "kd": 0.05, "speed": speed})},
                      loop.robot)
    stall = WheelStall({"for": window_s, "min_power": 10.0})
    blocked: list[float] = []

    def until(tick: Tick) -> bool:
        tr = loop.sim.truth
        if not blocked and tick.odo.distance_mm > 300.0 and abs(tr.speed_mm_s) < 1.0:
            blocked.append(tr.t_s)
        return bool(stall.update(tick))

    stall.reset(loop.tick)
    res = loop.run([Phase(trace, until=until, timeout_s=8.0)])[0]
    assert res.ended_by == "until" and blocked
    return blocked[0], res.t_end


@pytest.mark.parametrize("window_s", [0.1, 0.2, 0.4])
def test_rear_wheel_stop_is_detected_against_the_step(window_s: float) -> None:
    loop = Loop("step")
    t_block, t_detect = approach(loop, window_s)
    assert loop.sim.truth.boards == ("", "", "")  # still in front of the step
    # detected one window after the wheels stopped (encoders are whole degrees: a few ms)
    assert window_s - 1e-9 <= t_detect - t_block <= window_s + 0.03


def _on_board_watch(loop: Loop, seen: list[tuple[str, str, str]]):  # type: ignore[no-untyped-def]
    def until(tick: Tick) -> bool:
        seen.append(loop.sim.truth.boards)
        return False
    return until


def test_climb_step_gets_onto_the_board() -> None:
    loop = Loop("step")
    approach(loop, 0.2)
    climb = ClimbStep(CLIMB_ARGS, loop.robot)
    res = loop.run([Phase(climb, until=None, timeout_s=5.0)])[0]
    assert res.ended_by == "done"
    truth = loop.sim.truth
    assert truth.failure is None and truth.boards == ON_BOARD  # done while on top


@pytest.mark.parametrize("power", [40.0, 70.0, 100.0])
def test_driving_into_the_step_without_the_manoeuvre_does_not_climb(power: float) -> None:
    loop = Loop("step")
    push = Drive({"steer": 0.0, "left": power, "right": power, "distance": None, "time": None},
                 loop.robot)
    seen: list[tuple[str, str, str]] = []
    loop.run([Phase(push, until=_on_board_watch(loop, seen), timeout_s=4.0)])
    truth = loop.sim.truth
    assert truth.failure is None
    assert ON_BOARD not in seen and truth.boards[1:] == ("", "")  # the rear never got up
    assert truth.x_mm < 1300.0  # stuck in front of the edge (board from x = 1300)
