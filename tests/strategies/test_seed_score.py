"""The seed's goal on the simulator, default seed, nominal conditions (issue 5 item 3).

One simulated run per course: all three difficult sections cleared, run time at most
45 s (R) and 80 s (L), every REQ02 budget met, and L + R at most -30 s.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("pymunk")

from etrobo_dsl.simulate import simulate  # noqa: E402

STRATEGIES = Path(__file__).resolve().parents[2] / "strategies"


def _check(result: dict[str, Any], target_s: float) -> None:
    difficult = [s for s in result["sections"] if s["kind"] == "difficult"]
    assert len(difficult) == 3
    assert all(s["cleared"] for s in difficult), [(s["name"], s["why"]) for s in difficult]
    assert result["failure"] is None, result["failure"]
    assert result["completed"] and result["run_time_s"] <= target_s
    budgeted = [s for s in result["sections"] if s["kind"] == "plan" and s.get("budget_s")]
    assert budgeted and all(s["budget_met"] for s in budgeted), budgeted


@pytest.fixture(scope="module")
def r_run() -> dict[str, Any]:
    return simulate(STRATEGIES / "r_course.etr", seed=0)


def test_r_course_clears_every_section_within_45_s(r_run: dict[str, Any]) -> None:
    _check(r_run, 45.0)
    # the R course's share of the -30 s goal: bonus 50 s for a run well under 45 s
    assert r_run["bonus_s"] == pytest.approx(50.0)
    assert r_run["result_time_s"] < -20.0


@pytest.fixture(scope="module")
def l_run() -> dict[str, Any]:
    return simulate(STRATEGIES / "l_course.etr", seed=0)


def test_l_course_clears_every_section_within_80_s(l_run: dict[str, Any]) -> None:
    _check(l_run, 80.0)
    assert l_run["bonus_s"] == pytest.approx(105.0)


def test_total_result_meets_the_seed_goal(l_run: dict[str, Any], r_run: dict[str, Any]) -> None:
    """The seed's goal: result time (L + R) at most -30 s."""
    assert l_run["result_time_s"] + r_run["result_time_s"] <= -30.0
