"""Detectors on synthetic Tick sequences."""

from __future__ import annotations

import pytest

from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.mechanisms.detection.barcode import (
    bits_from_layout, decide_bits, decode, layout_from_bits, phase_offset)
from etrobo_dsl.mechanisms.detection.distance import (
    CourseDistance, Distance, Elapsed, Heading, LeftEncoder, RightEncoder, RunTime, Touched)
from etrobo_dsl.mechanisms.detection.grey_marker import GreyMarker
from etrobo_dsl.mechanisms.detection.line import Light, LineFound, LineLost
from etrobo_dsl.mechanisms.detection.sonar import Sonar, TrainPassed
from etrobo_dsl.mechanisms.detection.t_junction import TJunction
from etrobo_dsl.mechanisms.detection.wheel_stall import WheelStall

DT = 0.004


def _advance(tick: Tick, mm: float = 0.0, light: float | None = None) -> Tick:
    tick.t_s += DT
    tick.odo.left_mm += mm
    tick.odo.right_mm += mm
    tick.odo.distance_mm += mm
    if light is not None:
        tick.light = light
    return tick


def first_true(detector, tick: Tick, steps, **kw) -> int | None:  # type: ignore[no-untyped-def]
    """Index of the first step at which the detector holds."""
    detector.reset(tick)
    for i, (mm, light) in enumerate(steps):
        _advance(tick, mm, light)
        if detector.update(tick):
            return i
    return None


@pytest.mark.parametrize("window,moving_ticks", [(0.2, 10), (0.1, 0), (0.5, 30)])
def test_wheel_stall_after_the_window_while_driven(window: float, moving_ticks: int) -> None:
    det = WheelStall({"for": window, "min_power": 10.0})
    tick = Tick(left_pct=40.0, right_pct=40.0)
    det.reset(tick)
    fired = None
    for i in range(400):
        tick.t_s += DT
        if i < moving_ticks:
            tick.enc_left_deg += 2.0
            tick.enc_right_deg += 2.0
        if det.update(tick):
            fired = i
            break
    # the window starts at the last tick the wheels moved
    assert fired is not None
    assert (fired - max(moving_ticks - 1, 0)) * DT == pytest.approx(window, abs=DT * 1.01)


def test_wheel_stall_needs_power_and_both_wheels_still() -> None:
    det = WheelStall({"for": 0.1, "min_power": 10.0})
    tick = Tick(left_pct=5.0, right_pct=5.0)  # not driven hard enough
    det.reset(tick)
    assert not any(_stall_step(det, tick, 0.0, 0.0) for _ in range(100))
    tick.left_pct = tick.right_pct = 50.0
    assert not any(_stall_step(det, tick, 1.0, 0.0) for _ in range(100))  # one wheel turns
    assert any(_stall_step(det, tick, 0.0, 0.0) for _ in range(30))
    tick.left_pct = tick.right_pct = 0.0
    assert not _stall_step(det, tick, 0.0, 0.0)  # motors off: not a stall


def _stall_step(det: WheelStall, tick: Tick, dl: float, dr: float) -> bool:
    tick.t_s += DT
    tick.enc_left_deg += dl
    tick.enc_right_deg += dr
    return bool(det.update(tick))


def test_t_junction_needs_deep_black_over_the_length() -> None:
    det = TJunction({"length": 30.0})
    # an edge trace hovering on the threshold, dipping into the line briefly
    wiggle = [(1.0, 0.2 if i % 20 < 8 else 0.6) for i in range(400)]  # dips of 8 mm
    assert first_true(det, Tick(threshold=0.5), wiggle) is None
    crossbar = [(1.0, 0.6)] * 10 + [(1.0, 0.3)] * 40
    assert first_true(det, Tick(threshold=0.5), crossbar) == 10 + 29


def test_t_junction_ignores_the_line_it_starts_on() -> None:
    """A reset with the sensor already on deep black (a start on the line) does not
    count that black: the detector arms only once the light has left it."""
    det = TJunction({"length": 10.0})
    on_line = [(1.0, 0.2)] * 50  # 50 mm inside the line from the reset on
    assert first_true(det, Tick(threshold=0.5), on_line) is None
    # leaving the line arms it; the crossbar after that is found over its length
    leave_then_bar = [(1.0, 0.2)] * 20 + [(1.0, 0.6)] * 5 + [(1.0, 0.3)] * 20
    assert first_true(det, Tick(threshold=0.5), leave_then_bar) == 20 + 5 + 9
    # a second reset while on black disarms it again
    tick = Tick(threshold=0.5, light=0.2)
    assert first_true(det, tick, [(1.0, 0.6), (1.0, 0.2)] + [(1.0, 0.2)] * 12) == 10
    assert first_true(det, tick, [(1.0, 0.2)] * 30) is None


def test_line_lost_and_found() -> None:
    lost = LineLost({"length": 40.0})
    steps = [(1.0, 0.3)] * 5 + [(1.0, 0.95)] * 60
    assert first_true(lost, Tick(threshold=0.5), steps) == 5 + 39
    # an edge trace holding a curve on the white side of the threshold is not lost
    assert first_true(lost, Tick(threshold=0.5), [(1.0, 0.85)] * 200) is None
    backwards = [(-2.0, 0.95)] * 30  # travel backwards counts as well
    assert first_true(lost, Tick(threshold=0.5), backwards) == 19
    found = LineFound()
    tick = Tick(threshold=0.5, light=0.6)
    assert not found.update(tick)
    tick.light = 0.49
    assert found.update(tick)
    assert Light().update(tick) == pytest.approx(49.0)


def test_grey_marker_band_and_length() -> None:
    det = GreyMarker({"length": 15.0, "low": 25.0, "high": 75.0})
    steps = [(1.0, 0.9)] * 5 + [(1.0, 0.5)] * 10 + [(1.0, 0.9)] + [(1.0, 0.45)] * 20
    assert first_true(det, Tick(), steps) == 16 + 14
    assert first_true(det, Tick(), [(1.0, 0.1)] * 50) is None


def test_readings_since_reset() -> None:
    tick = Tick()
    tick.t_s = 3.0
    tick.odo.left_mm = tick.odo.right_mm = tick.odo.distance_mm = 100.0
    tick.odo.heading_deg = 10.0
    tick.enc_left_deg, tick.enc_right_deg = 50.0, 60.0
    dets = [Distance(), CourseDistance(), Elapsed(), RunTime(), Heading(), LeftEncoder(), RightEncoder()]
    for d in dets:
        d.reset(tick)
    tick.t_s = 4.5
    tick.odo.left_mm, tick.odo.right_mm = 160.0, 140.0
    tick.odo.distance_mm = 2000.0  # re-anchored meanwhile: does not move `distance`
    tick.odo.heading_deg = -5.0
    tick.enc_left_deg, tick.enc_right_deg = 80.0, 40.0
    assert [d.update(tick) for d in dets] == [pytest.approx(50.0), 2000.0, pytest.approx(1.5), 4.5,
                                              -15.0, 30.0, -20.0]
    tick.odo.left_mm = tick.odo.right_mm = 40.0  # backing up: signed
    assert dets[0].update(tick) == pytest.approx(-60.0)


def test_sonar_in_mm_and_touch() -> None:
    tick = Tick(sonar_cm=25.0, touch=True)
    assert Sonar().update(tick) == 250.0
    assert Touched().update(tick) is True


def test_train_passed_seen_then_clear() -> None:
    det = TrainPassed({"within": 300.0, "clear": 0.1})
    tick = Tick(sonar_cm=255.0)
    det.reset(tick)
    readings = [255.0] * 10 + [20.0] * 50 + [255.0] * 40
    fired = None
    for i, cm in enumerate(readings):
        tick.t_s += DT
        tick.sonar_cm = cm
        if det.update(tick):
            fired = i
            break
    assert fired == 60 + 24  # 0.1 s after the last close reading (25 ticks)
    tick.sonar_cm = 20.0
    assert det.update(tick)  # latched until reset
    det.reset(tick)
    tick.sonar_cm = 255.0
    assert not any(det.update(tick) for _ in range(100))  # never seen: never passed


@pytest.mark.parametrize("layout", [(0, 1, 2, 3), (3, 3, 0, 1), (2, 0, 1, 3), (0, 0, 0, 0)])
def test_layout_bits_round_trip(layout: tuple[int, ...]) -> None:
    bits = bits_from_layout(layout)
    assert len(bits) == 8 and layout_from_bits(bits) == layout


def test_layout_from_bits_formula() -> None:
    # row_j = 2 b[2j] + b[2j+1]
    assert layout_from_bits((1, 0, 0, 1, 1, 1, 0, 0)) == (2, 1, 3, 0)


@pytest.mark.parametrize("offset", [-14.0, -7.0, 0.0, 7.0, 14.0])
@pytest.mark.parametrize("layout", [(0, 1, 2, 3), (3, 0, 2, 1), (1, 1, 1, 1)])
def test_decide_bits_by_median_tolerates_half_a_bit(offset: float, layout: tuple[int, ...]) -> None:
    code = (1, *bits_from_layout(layout), 1)  # start and stop bits black
    positions, lights = [], []
    pos = -20.0
    while pos < 330.0:
        true_pos = pos + offset  # the robot thinks it is at pos; it is at pos + offset
        k = int(true_pos // 30.0)
        black = 0 <= k < 10 and code[k] == 1
        noise = 0.15 if int(pos * 7) % 5 == 0 else 0.0  # some outliers the median ignores
        positions.append(pos)
        lights.append((0.1 if black else 0.9) + (noise if black else -noise))
        pos += 0.712
    assert layout_from_bits(decide_bits(positions, lights, 8, 30.0, 0.5)) == layout


def _samples(code: tuple[int, ...], offset: float) -> tuple[list[float], list[float]]:
    positions, lights = [], []
    pos = -40.0
    while pos < 340.0:
        k = int((pos + offset) // 30.0)
        black = k < 0 or k >= 10 or code[k] == 1  # the line runs into the start and stop bits
        positions.append(pos)
        lights.append(0.1 if black else 0.9)
        pos += 0.712
    return positions, lights


@pytest.mark.parametrize("offset", [-14.5, -9.0, 0.0, 9.0, 14.5])
def test_phase_offset_recovers_the_start_error(offset: float) -> None:
    code = (1, *bits_from_layout((1, 3, 0, 2)), 1)
    positions, lights = _samples(code, offset)
    assert phase_offset(positions, lights, 8, 30.0, 0.5) == pytest.approx(-offset, abs=0.5)
    assert layout_from_bits(decode(positions, lights, 8, 30.0, 0.5)) == (1, 3, 0, 2)


def test_phase_offset_is_zero_without_crossings() -> None:
    code = (1,) * 10
    positions, lights = _samples(code, 5.0)
    assert phase_offset(positions, lights, 8, 30.0, 0.5) == 0.0
    assert decode(positions, lights, 8, 30.0, 0.5) == (1,) * 8


def test_decide_bits_skips_start_and_stop() -> None:
    positions = [i * 1.0 for i in range(300)]
    lights = [0.0 if p < 30 or p >= 270 else 1.0 for p in positions]  # only start/stop black
    assert decide_bits(positions, lights, 8, 30.0, 0.5) == (0,) * 8
