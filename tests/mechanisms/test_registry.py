"""Every catalog entry has an implementation, and each builds from catalog-shaped args."""

from __future__ import annotations

import pytest

from etrobo_dsl.catalog.builtin import BUILTIN
from etrobo_dsl.catalog.spec import Kind, Primitive
from etrobo_dsl.mechanisms.base import Action, Detector, Tick
from etrobo_dsl.mechanisms.registry import ACTIONS, CONTROLLERS, DETECTORS, RUNTIME_CONDITIONS
from etrobo_dsl.mechanisms.running.route import Route
from tests.mechanisms.plant import ROBOT

#: values for required parameters that have no default (canonical units)
REQUIRED = {"left": 30.0, "right": 30.0, "distance": 100.0, "angle": 45.0, "radius": 300.0,
            "time": 0.5, "course_distance": 1000.0, "kp": 1.0, "max": 80.0, "high": 80.0,
            "low": 32.0, "layout": (0, 1, 2, 3)}


def catalog_args(prim: Primitive) -> dict[str, object]:
    """What the binder passes: every parameter, defaults filled in, optional ones None."""
    args: dict[str, object] = {}
    for p in prim.params:
        args[p.name] = p.default if p.default is not None else REQUIRED.get(p.name) if p.required else None
    return args


def test_every_catalog_entry_is_implemented_under_its_own_name() -> None:
    for prim in BUILTIN:
        table = {Kind.ACTION: ACTIONS, Kind.CONDITION: DETECTORS, Kind.CONTROLLER: CONTROLLERS}[prim.kind]
        assert prim.name in table or prim.name in RUNTIME_CONDITIONS, prim.name
    names = {p.name for p in BUILTIN}
    assert set(ACTIONS) | set(DETECTORS) | set(CONTROLLERS) <= names
    assert RUNTIME_CONDITIONS == {"done"}


@pytest.mark.parametrize("prim", [p for p in BUILTIN if p.kind is Kind.ACTION], ids=lambda p: p.name)
def test_actions_build_start_and_step(prim: Primitive) -> None:
    args = catalog_args(prim)
    if prim.name == "follow_route":
        args["route"] = ACTIONS["plan_route"]({"layout": (0, 1, 2, 3), "exit_side": "right"}, ROBOT)
    action = ACTIONS[prim.name](args, ROBOT)
    assert isinstance(action, Action)
    tick = Tick(robot=ROBOT)
    if prim.name == "follow_route":
        planner = args["route"]
        planner.start(tick)  # type: ignore[attr-defined]
        args["route"] = planner.result  # type: ignore[attr-defined]
    action.start(tick)
    for _ in range(3):
        action.step(tick)
        tick.t_s += 0.004
    assert action.done in (True, False)
    if prim.completes and prim.name in ("stop", "reanchor", "plan_route"):
        assert action.done
    if prim.produces == "route":
        assert isinstance(action.result, Route)


def test_value_args_may_be_produced_later() -> None:
    holder: dict[str, object] = {}
    act = ACTIONS["plan_route"]({"layout": lambda: holder.get("layout"), "exit_side": "left"}, ROBOT)
    holder["layout"] = (1, 1, 1, 1)
    act.start(Tick())
    assert act.result.layout == (1, 1, 1, 1) and not act.result.corrected


@pytest.mark.parametrize("prim", [p for p in BUILTIN if p.kind is Kind.CONDITION and p.name != "done"],
                         ids=lambda p: p.name)
def test_detectors_build_reset_and_update(prim: Primitive) -> None:
    det = DETECTORS[prim.name](catalog_args(prim), ROBOT)
    assert isinstance(det, Detector)
    tick = Tick()
    det.reset(tick)
    value = det.update(tick)
    if prim.value == "bool":
        assert isinstance(value, bool)
    else:
        assert isinstance(value, float)


@pytest.mark.parametrize("name", ["pid", "advanced_pid"])
def test_controllers_follow_the_protocol(name: str) -> None:
    prim = next(p for p in BUILTIN if p.name == name)
    ctl = CONTROLLERS[name](catalog_args(prim), ROBOT)
    ctl.reset()
    assert isinstance(ctl.step(10.0, 0.004), float)
    left, right = ctl.wheels(Tick(light=0.2), 1.0, 0.5, None)
    assert right > left  # left edge, on black: turn left
