"""The API the binder uses: check_strategy on IR built by hand (no loader involved)."""

from __future__ import annotations

from etrobo_dsl.ir import (ActionRef, Arg, Binary, Call, Machine, Name, Number, Param,
                           RunMachine, Section, Span, State, Strategy, Transition)
from etrobo_dsl.lint import LintConfig, check_strategy


def _span(line: int) -> Span:
    return Span("hand.etr", line, 1, line, 10)


def _strategy(distance: object) -> Strategy:
    drive = Call("drive", (Arg("left", Number(-30, "%")), Arg("right", Number(-30, "%")),
                           Arg("distance", distance)))  # type: ignore[arg-type]
    return Strategy(
        "hand", params=(Param("back_up", Number(15, "mm"), Number(0, "mm"), Number(30, "mm"),
                              span=_span(2)),),
        plan=(Section("go", ActionRef(Call("line_trace", (Arg("edge", Name("left")),))),
                      Binary(">=", Name("course_distance"), Number(1, "m")), span=_span(3)),
              RunMachine(Call("m"), span=_span(4))),
        machines=(Machine("m", "back", (
            State("back", ActionRef(drive), transitions=(Transition(Name("done"), "finish"),),
                  span=_span(6)),
            State("finish", final=True, span=_span(7))), span=_span(5)),))


def test_clean_ir_has_no_findings() -> None:
    assert check_strategy(_strategy(Name("back_up"))) == ()


def test_overrides_mapping_is_validated_like_defaults() -> None:
    found = check_strategy(_strategy(Name("back_up")), overrides={"back_up": Number(40, "mm")})
    assert [d.code for d in found] == ["E305"]
    found = check_strategy(_strategy(Name("back_up")), overrides={"back_up": Number(2, "s")})
    assert [d.code for d in found] == ["E304"]


def test_errors_and_config() -> None:
    found = check_strategy(_strategy(Number(15, None)))
    assert [d.code for d in found] == ["E303", "W110"]
    assert check_strategy(_strategy(Number(15, None)), config=LintConfig(ignore=("E303", "W1"))) == ()
    demoted = check_strategy(_strategy(Number(15, None)), config=LintConfig(
        severity={"missing-unit": "warning"}))
    assert not any(d.is_error for d in demoted)
