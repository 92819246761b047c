"""The course runner: sections in order, their end conditions, budgets as REQ02
checkpoints, calibration, params and overrides, profiles."""

from __future__ import annotations

from typing import Any, Mapping

import pytest

from etrobo_dsl import ir
from etrobo_dsl.errors import StrategyError
from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.runtime import bind
from runtime_fakes import SP, A, B, C, N, Nm, PointRobot, fake_implementations, on, strategy

TRACE = A("line_trace", edge=Nm("left"), speed=N(50, "%"))


def section(name: str, until: ir.Expr | None, budget: ir.Expr | None = None,
            do: ir.ActionRef = TRACE, line: int = 1) -> ir.Section:
    return ir.Section(name, do, until, budget, span=SP(line))


def course_at_least(mm: float) -> ir.Binary:
    return B(">=", Nm("course_distance"), N(mm, "mm"))


def run(s: ir.Strategy, device: PointRobot | None = None, limit: float = 10.0, **kw: Any):
    journal: list[tuple[str, ...]] = []
    impls = kw.pop("implementations", None) or fake_implementations(journal)
    device = device or PointRobot()
    return bind(s, implementations=impls, check=False, **kw).run(device, time_limit_s=limit), journal, device


def test_sections_run_in_order_until_their_conditions() -> None:
    # 50 % -> 365 mm/s on the point robot
    s = strategy(plan=(section("one", course_at_least(100)),
                       section("two", B(">=", Nm("distance"), N(20, "cm"))),
                       section("three", B(">=", Nm("elapsed"), N(0.5, "s")))))
    result, _, device = run(s)
    assert result.end_reason == "plan_complete"
    one, two, three = result.items
    assert one.start_s == 0.0 and one.end_s == pytest.approx(100 / 365, abs=0.005)
    assert two.time_s == pytest.approx(200 / 365, abs=0.005)
    assert three.time_s == pytest.approx(0.5, abs=1e-9)
    assert device.x_mm == pytest.approx(300 + 0.5 * 365, abs=3)
    assert [e.name for e in result.events.of_kind("item_start")] == ["one", "two", "three"]


def test_budgets_are_checkpoints_from_the_previous_budgeted_item() -> None:
    # one 0.274 s (no budget), two ends at 0.822 s: checkpoint 0.822 s against 0.8 s -> missed;
    # three: 0.5 s after two's end, budget 1 s -> met
    s = strategy(plan=(section("one", course_at_least(100)),
                       section("two", course_at_least(300), N(800, "ms")),
                       section("three", B(">=", Nm("elapsed"), N(0.5, "s")), N(1, "s"))))
    result, _, _ = run(s)
    one, two, three = result.items
    assert one.budget_met is None and one.checkpoint_s is None
    assert two.checkpoint_s == pytest.approx(300 / 365, abs=0.005) and two.budget_met is False
    assert three.checkpoint_s == pytest.approx(0.5) and three.budget_met is True
    budget_events = result.events.of_kind("budget")
    assert [e.name for e in budget_events] == ["two", "three"]
    assert "missed" in budget_events[0].detail and budget_events[0].where == "test.etr:1:1"


def test_an_item_the_run_never_finishes_misses_its_budget() -> None:
    s = strategy(plan=(section("one", course_at_least(100_000), N(1, "s")),))
    result, _, _ = run(s, limit=0.3)
    assert result.end_reason == "watchdog"
    assert result.items[0].budget_met is False and result.items[0].end_s is None
    assert result.stuck is not None and result.stuck["state"] == "one"


def test_section_without_until_ends_when_its_action_is_done() -> None:
    drive = A("drive", left=N(30, "%"), right=N(30, "%"), distance=N(20, "mm"))
    result, journal, device = run(strategy(plan=(section("d", None, do=drive), section("w", None,
                                                                                      do=A("wait", time=N(0.1, "s"))))))
    assert [j[1] for j in journal if j[0] == "stop"] == ["drive", "wait"]
    assert 20 <= device.x_mm < 22


def test_params_and_overrides_reach_the_arguments() -> None:
    back = ir.Param("back_up", N(15, "mm"))
    s = strategy(params=(back,), plan=(section("b", None, do=A("drive", left=N(-30, "%"), right=N(-30, "%"),
                                                              distance=Nm("back_up"))),))
    _, journal, _ = run(s)
    assert ("start", "drive", "15.0") in journal
    _, journal, _ = run(s, overrides={"back_up": N(2, "cm")})
    assert ("start", "drive", "20.0") in journal
    with pytest.raises(StrategyError, match="no param 'nope'"):
        run(s, overrides={"nope": N(1, "mm")})


def test_calibration_sampled_or_fixed() -> None:
    sampled = ir.Calibration(Nm("sample"), Nm("sample"), N(40, "%"))
    result, _, device = run(strategy(calibration=sampled, plan=(section("s", course_at_least(10)),)))
    assert device.samples == ["black", "white"]
    assert result.calibration == {"black": 600.0, "white": 500.0, "threshold": 0.4}
    fixed = ir.Calibration(N(591), N(542), N(50, "%"))
    result, _, device = run(strategy(calibration=fixed, plan=(section("s", course_at_least(10)),)))
    assert device.samples == [] and result.calibration["black"] == 591.0
    # no calibration block: the robot profile's raw values (nxtrike.yaml)
    result, _, _ = run(strategy(plan=(section("s", course_at_least(10)),)))
    assert result.calibration == {"black": 591.0, "white": 542.0, "threshold": 0.5}


def test_profiles_switch_per_section() -> None:
    built: list[tuple[str, float]] = []

    class Gain:
        def __init__(self, args: Mapping[str, Any], robot: Mapping[str, float]) -> None:
            built.append(("pid", args["kp"]))
            self.speed = args["speed"]

    journal: list[tuple[str, ...]] = []
    impls = fake_implementations(journal)
    impls.controllers["pid"] = Gain
    trace = impls.actions["line_trace"]

    class ProfileTrace(trace):  # type: ignore[misc, valid-type]
        def act(self, tick: Tick) -> None:
            tick.left_pct = tick.right_pct = self.args["profile"].speed

    impls.actions["line_trace"] = ProfileTrace
    profiles = (ir.Profile("fast", C("pid", kp=N(0.5), speed=N(80, "%"))),
                ir.Profile("slow", C("pid", kp=N(2))))
    s = ir.Strategy("p", "nxtrike", plan=(
        section("a", course_at_least(100), do=A("line_trace", profile=Nm("fast"))),
        section("b", course_at_least(150), do=A("line_trace", profile=Nm("slow")))), profiles=profiles)
    result, _, device = run(s, implementations=impls)
    assert built == [("pid", 0.5), ("pid", 2.0)]
    speeds = {round(w[1]) for w in device.writes}
    assert speeds == {80, 50}  # slow: the catalog default speed 50 %


def test_unknown_primitive_and_missing_implementation_are_located_errors() -> None:
    bad = ir.Section("s", ir.ActionRef(ir.Call("fly", span=SP(3))), None, span=SP(3))
    with pytest.raises(StrategyError) as err:
        run(strategy(plan=(bad,)))
    assert "fly" in str(err.value) and err.value.span == SP(3)
    journal: list[tuple[str, ...]] = []
    impls = fake_implementations(journal)
    del impls.actions["wait"]
    with pytest.raises(StrategyError, match="no implementation"):
        run(strategy(plan=(section("w", None, do=A("wait", time=N(1, "s"))),)), implementations=impls)


def test_run_machine_plan_item_and_machine_arguments_from_params() -> None:
    m = ir.Machine("m", "go", (ir.State("go", do=A("drive", left=N(30, "%"), right=N(30, "%"), distance=Nm("d")),
                                        transitions=(on(Nm("done"), "end"),)), ir.State("end", final=True)),
                   params=(ir.Param("d", N(5, "mm")),))
    s = strategy(params=(ir.Param("p", N(12, "mm")),), machines=(m,), plan=(
        ir.RunMachine(C("m", d=Nm("p")), "first", N(1, "s")), ir.RunMachine(C("m"), None)))
    result, journal, _ = run(s)
    assert [j for j in journal if j[0] == "start"] == [("start", "drive", "12.0"), ("start", "drive", "5.0")]
    assert [i.name for i in result.items] == ["first", "m"]
    assert result.items[0].budget_met is True


def test_reanchor_as_an_entry_action_moves_the_course_distance() -> None:
    from etrobo_dsl.mechanisms.running.reanchor import Reanchor

    journal: list[tuple[str, ...]] = []
    impls = fake_implementations(journal)
    impls.actions["reanchor"] = Reanchor
    # at 100 mm a landmark says "you are at 1000 mm"; the next section ends at 1100 mm
    m = ir.Machine("m", "a", (
        ir.State("a", do=TRACE, transitions=(on(course_at_least(100), "b"),)),
        ir.State("b", do=TRACE, entry=(A("reanchor", course_distance=N(1, "m")),),
                 transitions=(on(course_at_least(1100), "end"),)),
        ir.State("end", final=True)))
    result, _, device = run(strategy(plan=(ir.RunMachine(C("m")),), machines=(m,)), implementations=impls)
    assert result.end_reason == "plan_complete"
    assert device.x_mm == pytest.approx(200, abs=3)
    (action,) = result.events.of_kind("action")
    assert action.name == "reanchor"


def test_watchdog_when_the_device_stops_at_the_time_limit() -> None:
    s = strategy(plan=(section("forever", course_at_least(1e9)),))
    result, _, _ = run(s, PointRobot(end_at_s=0.5), limit=0.5)
    assert result.end_reason == "watchdog"
    assert result.stuck == {"t_s": 0.5, "state": "forever", "where": "test.etr:1:1", "section": "forever"}
    result, _, _ = run(s, PointRobot(end_at_s=0.3), limit=0.5)
    assert result.end_reason == "device_end" and result.stuck is None


def test_a_user_primitive_binds_to_its_registered_implementation(monkeypatch: pytest.MonkeyPatch) -> None:
    from etrobo_dsl.catalog import USER_IMPLEMENTATIONS, Catalog, Kind, ParamSpec, Primitive, default_catalog
    from etrobo_dsl.mechanisms.base import Action
    from etrobo_dsl.runtime import default_implementations
    from etrobo_dsl.units import Dim

    class Creep(Action):
        def __init__(self, args: Mapping[str, Any], robot: Mapping[str, float]) -> None:
            self.mm = args["distance"]

        def step(self, tick: Tick) -> None:
            tick.left_pct = tick.right_pct = 20.0
            self.done = tick.odo.distance_mm >= self.mm

    creep = Primitive("creep", Kind.ACTION, (ParamSpec("distance", Dim.LENGTH, 50.0),), completes=True)
    catalog = Catalog(list(default_catalog(plugins=False)) + [creep])
    monkeypatch.setitem(USER_IMPLEMENTATIONS, "creep", Creep)
    impls = default_implementations(catalog)
    assert impls.actions["creep"] is Creep
    s = strategy(plan=(section("c", None, do=A("creep", distance=N(3, "cm"))),))
    result, _, device = run(s, implementations=impls, catalog=catalog)
    assert result.end_reason == "plan_complete" and 30 <= device.x_mm < 32


def test_a_section_may_run_a_machine_and_params_may_use_earlier_params() -> None:
    m = ir.Machine("m", "go", (ir.State("go", do=A("drive", left=N(30, "%"), right=N(30, "%"), distance=Nm("d")),
                                        transitions=(on(Nm("done"), "end"),)), ir.State("end", final=True)),
                   params=(ir.Param("d", N(5, "mm")),))
    params = (ir.Param("base", N(1, "cm")), ir.Param("twice", B("*", Nm("base"), N(2))))
    s = strategy(params=params, machines=(m,), plan=(
        section("s", None, do=ir.ActionRef(C("m", d=Nm("twice")))),))
    result, journal, _ = run(s)
    assert ("start", "drive", "20.0") in journal and result.end_reason == "plan_complete"
