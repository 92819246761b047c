"""The hardened L strategy (issue 16 item 4): the places it used to fail, one run each.

- a start pose that puts the light sensor just right of the line: the left-edge trace
  turned away and circled off the mat; ``pickup`` notices the turn and swings back;
- the right-angle parking with the motor time constant at 0.04 s and 0.08 s instead of
  the profile's 0.06 s: the re-anchor at the curve's end (heading -85 deg) moved the turn
  by ~150 mm; the re-anchor now sits mid-curve;
- the grey marker just past the parking curve: read as the line's edge, the trace went
  straight across it and off the line's right side; it now reads as the line;
- the grey marker just past the r 250 curve: read as white, the right-edge trace turned
  left across the line and circled inside the curve; it now reads as the line too (and
  past the first curve, before the bridge);
- the line search after area II: the trace after its left swing needed a right turn
  past the one that starts the search, and went back into it again and again;
- a slower motor (time constant 0.08 s instead of 0.06 s): the trace right after a swing
  overshot the line, at the start swinging from side to side all the way to the bridge,
  after area II finding the line heading the wrong way; ``pickup`` now settles first.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("pymunk")

from etrobo_dsl.simulate import simulate  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
L = ROOT / "strategies" / "l_course.etr"
NXTRIKE = ROOT / "etrobo_dsl" / "data" / "robots" / "nxtrike.yaml"


def _section(result: dict[str, Any], name: str) -> dict[str, Any]:
    return next(s for s in result["sections"] if s["name"] == name and s["kind"] == "difficult")


def test_a_start_with_the_sensor_right_of_the_line_is_picked_up() -> None:
    # the rear axle 5 mm right of the line and 2 deg to the right (the edge of the
    # simulator's pose randomization): the sensor, 230 mm ahead, is 13 mm right of the
    # line's middle, on the white beyond its right edge
    r = simulate(L, start="400mm,295mm,-2deg", events=True)
    moves = [e["name"] for e in r["events"] if e["kind"] == "transition"]
    assert "start_edge/trace -> search" in moves, moves[:5]
    assert r["failure"] is None, r["failure"]
    assert _section(r, "double_bridge")["cleared"]


@pytest.mark.parametrize("time_constant", ["0.04", "0.08"])
def test_parking_survives_a_faster_or_slower_motor(tmp_path: Path, time_constant: str) -> None:
    """Trials 0-4 of base seed 0, every randomization, from the end of the goal section:
    before the hardening 1 of 5 (0.04 s) and 4 of 5 (0.08 s) of these parked."""
    from etrobo_dsl.trials.spec import trial_seed

    text = NXTRIKE.read_text(encoding="utf-8")
    robot = tmp_path / "robot.yaml"
    robot.write_text(re.sub(r"time_constant_s: 0\.06", f"time_constant_s: {time_constant}", text),
                     encoding="utf-8")
    assert robot.read_text(encoding="utf-8") != text
    strategy = tmp_path / "l.etr"
    strategy.write_text(re.sub(r"(?m)^robot nxtrike$", f'robot "{robot}"',
                               L.read_text(encoding="utf-8")), encoding="utf-8")
    missed = []
    for i in range(5):
        r = simulate(strategy, seed=trial_seed(0, i), randomize="all", start="s=10350mm",
                     from_item="right_angle_parking")
        parking = _section(r, "right_angle_parking")
        if not parking["cleared"]:
            missed.append((i, parking.get("why")))
    assert not missed, missed


@pytest.mark.parametrize("base_seed, trial", [(3000, 16), (5000, 29), (1000, 11), (3000, 108)])
def test_a_grey_marker_after_a_curve_reads_as_the_line(base_seed: int, trial: int) -> None:
    """Whole randomized runs whose trace, before the fix, crossed a grey marker just past
    a curve still heading ~30 deg left of the line and came off it on the wrong side:
    at s 11500 (seeds 3000 and 5000: not stopped inside the parking space) and at s 6500
    (seed 1000: circled inside the r 250 curve, area II not reached) and at s 4800
    (seed 3000, trial 108: circled before the bridge, course-out)."""
    from etrobo_dsl.trials.spec import trial_seed

    r = simulate(L, seed=trial_seed(base_seed, trial), randomize="all")
    assert r["failure"] is None, r["failure"]
    parking = _section(r, "right_angle_parking")
    assert parking["cleared"], parking.get("why")


@pytest.mark.parametrize("base_seed, trial", [(1000, 10), (3000, 79)])
def test_the_line_search_after_area_2_does_not_loop(base_seed: int, trial: int) -> None:
    """Whole randomized runs whose ``rejoin`` looped before the fix: its 80 deg left swing
    found the line, and the trace after it, turning right to follow, went straight back
    into the search (seed 1000 trial 10: seven searches, the parking began past its
    curve; seed 3000 trial 79: 17 searches, and the run ended at the time limit). The
    trace after a swing allows for the swing, and a swing that misses tries right first
    once."""
    from etrobo_dsl.trials.spec import trial_seed

    r = simulate(L, seed=trial_seed(base_seed, trial), randomize="all", events=True)
    searches = [e["name"] for e in r["events"] if e["kind"] == "transition"
                and e["name"].startswith("rejoin/") and e["name"].endswith("-> search")]
    assert len(searches) <= 3, searches  # seven at seed 1000 trial 10 before
    assert r["failure"] is None, r["failure"]
    parking = _section(r, "right_angle_parking")
    assert parking["cleared"], parking.get("why")


@pytest.mark.parametrize("base_seed, trial", [(1000, 3), (5000, 27)])
def test_a_slower_motor_settles_after_the_line_search(base_seed: int, trial: int) -> None:
    """Whole randomized runs with the simulated motor's time constant at 0.08 s (the
    profile says 0.06 s): before ``pickup`` stopped on the line after a swing, seed 1000
    trial 3 found the line after area II heading back towards area II and ran out of
    time in the parking's approach (three searches), and seed 5000 trial 27 swung from
    side to side from the start to the bridge's side (28 searches, nothing cleared)."""
    from etrobo_dsl.trials.spec import trial_seed

    r = simulate(L, seed=trial_seed(base_seed, trial), randomize="all", events=True,
                 robot_values={"motor.time_constant_s": 0.08})
    searches = [e["name"] for e in r["events"] if e["kind"] in ("transition", "timeout")
                and e["name"].endswith("-> search")]
    assert len(searches) <= 2, searches
    assert r["failure"] is None, r["failure"]
    assert r["completed"]
    for name in ("double_bridge", "area_2", "right_angle_parking"):
        assert _section(r, name)["cleared"], (name, _section(r, name).get("why"))
