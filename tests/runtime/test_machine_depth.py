"""One sub-machine depth limit, one message, in the linter and in the runtime."""

from __future__ import annotations

import pytest

from etrobo_dsl.errors import StrategyError
from etrobo_dsl.lang import load_text
from etrobo_dsl.lang.limits import MAX_MACHINE_DEPTH
from etrobo_dsl.lint import lint_text
from etrobo_dsl.robot import load_robot
from etrobo_dsl.runtime.binder import bind


def _chain(depth: int) -> str:
    """The plan runs m0, each machine runs the next: ``depth`` machines one inside another."""
    lines = ["strategy deep", "robot nxtrike", "course straight", "plan { run m0() }"]
    for i in range(depth):
        body = f"do m{i + 1}()" if i < depth - 1 else "do stop()"
        lines += [f"machine m{i} {{", "  initial s", f"  state s {{ {body} on done -> finish }}",
                  "  final finish", "}"]
    return "\n".join(lines) + "\n"


def test_the_limit_is_the_same_in_lint_and_in_the_runtime() -> None:
    ok, deep = _chain(MAX_MACHINE_DEPTH), _chain(MAX_MACHINE_DEPTH + 1)
    assert lint_text(ok, "ok.etr").diagnostics == ()
    bind(load_text(ok, "ok.etr").strategy, check=False, robot=load_robot("nxtrike"))
    found = [d for d in lint_text(deep, "deep.etr").diagnostics if d.code == "E206"]
    assert len(found) == 1
    with pytest.raises(StrategyError) as info:
        bind(load_text(deep, "deep.etr").strategy, check=False, robot=load_robot("nxtrike"))
    assert info.value.message == found[0].message
    assert info.value.hint == found[0].hint
    assert f"would run {MAX_MACHINE_DEPTH + 1} machines deep" in found[0].message
    assert "run itself" not in found[0].message + (found[0].hint or "")
