"""Engine semantics on a point robot: order, entry/exit, interruption, timeouts, guards,
effects, machine-level transitions, sub-machines, produced values, watchdog."""

from __future__ import annotations

from typing import Any

import pytest

from etrobo_dsl import ir
from etrobo_dsl.errors import StrategyError
from etrobo_dsl.runtime import RunResult, bind
from runtime_fakes import SP, A, B, C, N, Nm, PointRobot, fake_implementations, on, strategy


def run(s: ir.Strategy, device: PointRobot | None = None, limit: float = 5.0,
        **kw: Any) -> tuple[RunResult, list[tuple[str, ...]], PointRobot]:
    journal: list[tuple[str, ...]] = []
    program = bind(s, implementations=fake_implementations(journal), check=False, **kw)
    device = device or PointRobot()
    return program.run(device, time_limit_s=limit), journal, device


def machine(name: str, states: tuple[ir.State, ...], *, initial: str | None = None,
            transitions: tuple[ir.Transition, ...] = (), params: tuple[ir.Param, ...] = ()) -> ir.Machine:
    return ir.Machine(name, initial or states[0].name, states, transitions, params)


def final(name: str) -> ir.State:
    return ir.State(name, final=True)


TRACE = A("line_trace", edge=Nm("left"), speed=N(40, "%"))
DRIVE = lambda mm: A("drive", left=N(30, "%"), right=N(30, "%"), distance=N(mm, "mm"))  # noqa: E731
RUN = lambda m: ir.RunMachine(C(m), span=SP(1))  # noqa: E731


def transitions(result: RunResult) -> list[str]:
    return [e.name for e in result.events if e.kind in ("transition", "timeout")]


def test_state_transitions_in_file_order_machine_level_first() -> None:
    # at 20 mm all three conditions hold; machine-level wins, then the first of the state's
    far = B(">=", Nm("distance"), N(20, "mm"))
    m = machine("m", (
        ir.State("a", do=TRACE, transitions=(on(far, "b", line=11), on(far, "c", line=12))),
        final("b"), final("c"), final("d")), transitions=(on(B(">=", Nm("distance"), N(40, "mm")), "d"),))
    result, _, _ = run(strategy(plan=(RUN("m"),), machines=(m,)))
    assert transitions(result) == ["m/a -> b"]
    fired = result.events.of_kind("transition")[0]
    assert fired.where == "test.etr:11:1"

    m2 = machine("m", m.states, transitions=(on(far, "d", line=9),))
    result, _, _ = run(strategy(plan=(RUN("m"),), machines=(m2,)))
    assert transitions(result) == ["m/a -> d"]


def test_entry_exit_once_and_effects_between_exit_and_entry() -> None:
    m = machine("m", (
        ir.State("a", do=TRACE, entry=(A("stop"),), exit=(A("wait", time=N(0, "s")),),
                 transitions=(on(B(">=", Nm("distance"), N(10, "mm")), "b",
                                 effects=(A("read_barcode"),)),)),
        ir.State("b", do=DRIVE(5), entry=(A("stop"),), transitions=(on(Nm("done"), "end"),)),
        final("end")))
    result, journal, _ = run(strategy(plan=(RUN("m"),), machines=(m,)))
    assert result.end_reason == "plan_complete"
    assert journal == [
        ("start", "stop", "None"), ("stop", "stop", "None"),  # a: entry
        ("start", "line_trace", "'left'"),  # a: do
        ("stop", "line_trace", "'left'"),  # a interrupted by the transition: stop once
        ("start", "wait", "None"), ("stop", "wait", "None"),  # a: exit
        ("start", "read_barcode", "None"), ("stop", "read_barcode", "None"),  # effect
        ("start", "stop", "None"), ("stop", "stop", "None"),  # b: entry
        ("start", "drive", "5.0"), ("stop", "drive", "5.0"),  # b: do until done
    ]
    kinds = [(e.kind, e.name) for e in result.events if e.kind in ("state_enter", "state_exit")]
    assert kinds == [("state_enter", "m/a"), ("state_exit", "m/a"), ("state_enter", "m/b"),
                     ("state_exit", "m/b"), ("state_enter", "m/end")]


def test_timeout_fires_after_its_time_and_after_the_state_transitions() -> None:
    m = machine("m", (
        ir.State("a", do=TRACE, transitions=(on(B(">=", Nm("elapsed"), N(1, "s")), "late"),),
                 timeout=ir.Timeout(N(200, "ms"), "early", span=SP(7))),
        final("early"), final("late")))
    result, _, _ = run(strategy(plan=(RUN("m"),), machines=(m,)))
    (t,) = result.events.of_kind("timeout")
    assert t.name == "m/a -> early" and t.where == "test.etr:7:1"
    assert t.t_s == pytest.approx(0.2, abs=1e-9)


def test_guard_checked_only_when_event_holds() -> None:
    # event holds from the start; the guard only after 30 mm
    guard = B(">", Nm("distance"), N(30, "mm"))
    m = machine("m", (ir.State("a", do=TRACE, transitions=(on(Nm("true"), "b", guard=guard),)),
                      final("b")))
    result, _, device = run(strategy(plan=(RUN("m"),), machines=(m,)))
    (t,) = result.events.of_kind("transition")
    assert 30.0 < device.x_mm < 32.0
    assert t.detail == "true if distance > 30 mm"


def test_machine_level_transition_applies_in_every_state_and_resets_per_state() -> None:
    # machine-level `elapsed >= 0.3 s` counts per state: a leaves at 0.1 s, b at 0.4 s
    m = machine("m", (
        ir.State("a", do=TRACE, transitions=(on(B(">=", Nm("elapsed"), N(0.1, "s")), "b"),)),
        ir.State("b", do=TRACE), final("escape")),
        transitions=(on(B(">=", Nm("elapsed"), N(0.3, "s")), "escape"),))
    result, _, _ = run(strategy(plan=(RUN("m"),), machines=(m,)))
    times = [(e.name, round(e.t_s, 3)) for e in result.events.of_kind("transition")]
    assert times == [("m/a -> b", 0.1), ("m/b -> escape", 0.4)]


def test_sub_machine_reused_with_different_arguments_and_done() -> None:
    back = machine("back", (ir.State("go", do=A("drive", left=N(30, "%"), right=N(30, "%"),
                                                 distance=Nm("d")),
                                     transitions=(on(Nm("done"), "ok"),)), final("ok")),
                   params=(ir.Param("d", N(1, "cm")),))
    main = machine("main", (
        ir.State("first", do=ir.ActionRef(C("back", d=N(10, "mm"))), transitions=(on(Nm("done"), "second"),)),
        ir.State("second", do=ir.ActionRef(C("back", d=N(3, "cm"))), transitions=(on(Nm("done"), "third"),)),
        ir.State("third", do=ir.ActionRef(C("back")), transitions=(on(Nm("done"), "end"),)),
        final("end")))
    result, journal, _ = run(strategy(plan=(RUN("main"),), machines=(main, back)))
    assert [j for j in journal if j[0] == "start"] == [
        ("start", "drive", "10.0"), ("start", "drive", "30.0"), ("start", "drive", "10.0")]
    done = [e.name for e in result.events.of_kind("machine_done")]
    assert done == ["main/first/back", "main/second/back", "main/third/back", "main"]
    assert result.end_reason == "plan_complete"


def test_parent_transition_interrupts_sub_machine_exits_once() -> None:
    inner = machine("inner", (ir.State("spin", do=TRACE, exit=(A("stop"),)), final("never")))
    main = machine("main", (
        ir.State("run", do=ir.ActionRef(C("inner")),
                 transitions=(on(B(">=", Nm("elapsed"), N(0.1, "s")), "end"),)),
        final("end")))
    result, journal, _ = run(strategy(plan=(RUN("main"),), machines=(main, inner)))
    assert journal.count(("stop", "line_trace", "'left'")) == 1
    assert journal.count(("start", "stop", "None")) == 1  # inner exit action, once
    exits = [e for e in result.events.of_kind("state_exit") if e.name == "main/run/inner/spin"]
    assert len(exits) == 1 and exits[0].detail == "interrupted"


def test_produced_value_is_stored_and_consumed_later() -> None:
    m = machine("m", (
        ir.State("read", do=A("read_barcode", bind="layout"), transitions=(on(Nm("done"), "plan"),)),
        ir.State("plan", do=ir.ActionRef(C("plan_route", layout=Nm("layout")), "route"),
                 transitions=(on(Nm("done"), "end"),)),
        final("end")))
    result, journal, _ = run(strategy(plan=(RUN("m"),), machines=(m,)))
    assert ("start", "plan_route", "(1, 2, 3, 0)") in journal
    assert result.values == {"layout": (1, 2, 3, 0), "route": ("route", (1, 2, 3, 0))}
    assert [e.name for e in result.events.of_kind("produce")] == ["layout", "route"]


def test_value_used_before_produced_is_a_located_error() -> None:
    m = machine("m", (ir.State("plan", do=ir.ActionRef(C("plan_route", layout=Nm("layout"))),
                               transitions=(on(Nm("done"), "read"),)),
                      ir.State("read", do=A("read_barcode", bind="layout")), final("end")))
    with pytest.raises(StrategyError, match="used before"):
        run(strategy(plan=(RUN("m"),), machines=(m,)))


def test_watchdog_reports_the_stuck_state_and_its_location() -> None:
    m = machine("m", (ir.State("forever", do=TRACE, span=SP(42),
                                transitions=(on(Nm("t_junction"), "end"),)), final("end")))
    result, journal, device = run(strategy(plan=(RUN("m"),), machines=(m,)), limit=0.5)
    assert result.end_reason == "watchdog"
    assert result.stuck == {"t_s": pytest.approx(0.5), "state": "m/forever", "where": "test.etr:42:1",
                            "section": "m"}
    assert journal[-1] == ("stop", "line_trace", "'left'")  # stopped once, at the end
    assert device.stopped == 1 and device.cmd == (0.0, 0.0, 0.0)


def test_device_end_stops_the_run() -> None:
    m = machine("m", (ir.State("forever", do=TRACE), final("end")))
    result, _, device = run(strategy(plan=(RUN("m"),), machines=(m,)), PointRobot(end_at_s=0.2))
    assert result.end_reason == "device_end"
    assert result.t_end_s == pytest.approx(0.2) or result.t_end_s == pytest.approx(0.196)
    assert device.stopped == 1


def test_condition_on_a_sensor_event() -> None:
    # the light goes black at x >= 50 mm; t_junction (fake) fires there
    device = PointRobot(light=lambda x, t: 600.0 if x >= 50.0 else 500.0)
    m = machine("m", (ir.State("a", do=TRACE, transitions=(on(Nm("t_junction"), "end"),)), final("end")))
    result, journal, device = run(strategy(plan=(RUN("m"),), machines=(m,)), device)
    assert 50.0 <= device.x_mm <= 53.0
    assert ("reset", "t_junction") in journal


def test_equal_conditions_in_a_state_share_one_detector() -> None:
    tj = C("t_junction", length=N(30, "mm"))
    m = machine("m", (ir.State("a", do=TRACE, transitions=(
        on(B("and", tj, Nm("false")), "end"), on(tj, "end"))), final("end")))
    _, journal, _ = run(strategy(plan=(RUN("m"),), machines=(m,)),
                        PointRobot(light=lambda x, t: 600.0 if x > 5 else 500.0))
    assert journal.count(("reset", "t_junction")) == 1
