"""One source of truth: the binder refuses exactly what the linter refuses."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.errors import StrategyError
from etrobo_dsl.lang import load_file, load_text
from etrobo_dsl.lint import check_strategy
from etrobo_dsl.runtime import bind

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted([*ROOT.glob("strategies/*.etr"), *ROOT.glob("strategies/*.yaml"),
                  *ROOT.glob("examples/*.etr"), *ROOT.glob("examples/*.yaml")])
SHIPPED = [p for p in SHIPPED if p.name != "requirements.yaml"]

HEAD = "strategy t\nrobot nxtrike\ncourse oval\n"
BROKEN = {
    "enum and units": "plan { section s { do line_trace(edge=middle, speed=50) until distance >= 10 } }",
    "unknown machine": "plan { run nothere() }",
    "unknown primitive": "plan { section s { do fly() until distance >= 10 mm } }",
    "unknown state": "plan { run m() }\nmachine m { initial a state a { do stop() on done -> b } final f }",
    "no initial": "plan { run m() }\nmachine m { state a { do stop() on done -> f } final f }",
    "unknown argument": "plan { section s { do drive(left=30 %, right=30 %, far=3 mm) until done } }",
    "value never produced": ("plan { run m() }\nmachine m { initial a\n"
                             "  state a { do plan_route(layout=layout) on done -> f } final f }"),
    "param out of range": ("param b = 90 mm range 0 mm .. 40 mm\n"
                           "plan { section s { do drive(left=30 %, right=30 %, distance=b) until done } }"),
}


#: what the binder refuses by itself; the linter must refuse each too
BINDER_REFUSES = {
    "machine cycle": "plan { run m() }\nmachine m { initial a state a { do m() on done -> f } final f }",
    "condition argument from a value": (
        "plan { run m() }\nmachine m { initial a state a { do read_barcode() -> lay on done -> b }\n"
        "  state b { do stop() on t_junction(length=lay) -> f } final f }"),
    "profile that is a length": ("param p = 3 mm\n"
                                 "plan { section s { do line_trace(profile=p) until distance >= 1 mm } }"),
    "condition in a budget": "plan { section s { do stop() until done budget distance } }",
    "machine as a condition": "plan { section s { do stop() until m() } }\nmachine m { initial x final x }",
    "machine as an effect": ("plan { run m() }\nmachine m { initial a state a { do stop() on done -> f / n() }"
                             " final f }\nmachine n { initial x final x }"),
    "machine as an entry action": ("plan { run m() }\nmachine m { initial a state a { entry n() do stop()"
                                   " on done -> f } final f }\nmachine n { initial x final x }"),
    "done as a param default": "param p = done\nplan { section s { do stop() until done } }",
    "machines 17 deep": "plan { run m0() }\n" + "".join(
        f"machine m{i} {{ initial s state s {{ do m{i + 1}() on done -> f }} final f }}\n" for i in range(16))
        + "machine m16 { initial s state s { do stop() on done -> f } final f }",
    "division by zero in a param": ("param p = 10 mm / 0\n"
                                    "plan { section s { do drive(left=30 %, right=30 %, distance=p) until done } }"),
}
#: refused by the binder, not yet by the linter: each one a strict xfail until the
#: linter's owner adds the rule (then it moves up into BINDER_REFUSES)
LINT_GAPS: dict[str, str] = {}


@pytest.mark.parametrize("name", list(BINDER_REFUSES) + [
    pytest.param(n, marks=pytest.mark.xfail(strict=True, reason="no lint rule yet")) for n in LINT_GAPS])
def test_the_binder_refuses_only_what_the_linter_refuses(name: str) -> None:
    loaded = load_text(HEAD + {**BINDER_REFUSES, **LINT_GAPS}[name], "t.etr")
    assert loaded.strategy is not None, loaded.diagnostics
    with pytest.raises(StrategyError):
        bind(loaded.strategy, check=False)
    assert _errors(loaded.strategy)


def _errors(strategy) -> list:  # type: ignore[no-untyped-def]
    return [d for d in check_strategy(strategy) if d.is_error]


@pytest.mark.parametrize("name", list(BROKEN))
def test_binder_refuses_with_the_linters_errors(name: str) -> None:
    loaded = load_text(HEAD + BROKEN[name], "t.etr")
    assert loaded.strategy is not None, loaded.diagnostics
    errors = _errors(loaded.strategy)
    assert errors, f"the linter accepts {name!r}; pick a case it refuses"
    with pytest.raises(StrategyError) as err:
        bind(loaded.strategy)
    assert list(err.value.diagnostics) == errors


#: the broken cases the binder refuses without the linter's check (it cannot build
#: them); it binds the others, which only the linter's check keeps from running
BINDER_ALONE_REFUSES = {"unknown machine", "unknown primitive", "unknown state", "unknown argument"}


@pytest.mark.parametrize("name", list(BROKEN))
def test_what_the_binder_finds_alone_the_linter_finds_too(name: str) -> None:
    loaded = load_text(HEAD + BROKEN[name], "t.etr")
    assert loaded.strategy is not None, loaded.diagnostics
    assert _errors(loaded.strategy), f"the linter accepts {name!r}"
    if name in BINDER_ALONE_REFUSES:
        with pytest.raises(StrategyError):
            bind(loaded.strategy, check=False)
    else:
        bind(loaded.strategy, check=False)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_lint_clean_shipped_strategies_bind(path: Path) -> None:
    loaded = load_file(path)
    assert loaded.strategy is not None
    if _errors(loaded.strategy):
        pytest.skip(f"{path.name} has lint errors (its owner's work in progress)")
    bind(loaded.strategy)
    bind(loaded.strategy, check=False)
