"""The runtime reports the plan item marked `goal` and when the run passed it."""

from __future__ import annotations

import pytest

from etrobo_dsl import ir
from etrobo_dsl.runtime import bind
from runtime_fakes import SP, A, B, N, Nm, PointRobot, fake_implementations, strategy

TRACE = A("line_trace", edge=Nm("left"), speed=N(50, "%"))


def _section(name: str, mm: float, goal: bool = False) -> ir.Section:
    until = B(">=", Nm("course_distance"), N(mm, "mm"))
    return ir.Section(name, TRACE, until, N(10, "s"), span=SP(1), goal=goal)


def _run(s: ir.Strategy):  # type: ignore[no-untyped-def]
    impls = fake_implementations([])
    return bind(s, implementations=impls, check=False).run(PointRobot(), time_limit_s=10.0)


def test_goal_item_and_its_time_are_reported() -> None:
    # 50 % -> 365 mm/s on the point robot: the goal item ends at 200 mm
    result = _run(strategy(plan=(_section("a", 100), _section("to_goal", 200, goal=True),
                                 _section("after", 300))))
    assert [i.goal for i in result.items] == [False, True, False]
    assert result.goal_s == pytest.approx(200 / 365, abs=0.005)
    assert result.goal_s == result.items[1].end_s
    assert [i.to_json()["goal"] for i in result.items] == [False, True, False]


def test_no_goal_item_no_goal_time() -> None:
    result = _run(strategy(plan=(_section("a", 100), _section("b", 200))))
    assert result.goal_s is None and not any(i.goal for i in result.items)
