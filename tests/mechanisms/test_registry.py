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


#: actions that complete on their first tick from catalog-shaped args (the others need
#: travel, time or a sensor event the still test tick does not give)
INSTANT = {"stop", "reanchor", "plan_route"}
#: (left %, right %, steer deg) after three ticks, for the actions whose command does
#: not depend on a sensor: the catalog defaults reach the mechanism
FIXED = {"drive": (30.0, 30.0, 0.0), "straight": (50.0, 50.0, 0.0), "escape": (100.0, 100.0, 0.0),
         "stop": (0.0, 0.0, 0.0), "wait": (0.0, 0.0, 0.0), "read_barcode": (25.0, 25.0, 0.0)}


@pytest.mark.parametrize("prim", [p for p in BUILTIN if p.kind is Kind.ACTION], ids=lambda p: p.name)
def test_actions_build_start_and_step(prim: Primitive) -> None:
    args = catalog_args(prim)
    if prim.name == "follow_route":
        args["route"] = ACTIONS["plan_route"]({"layout": (0, 1, 2, 3), "exit_side": "right"}, ROBOT)
    action = ACTIONS[prim.name](args, ROBOT)
    assert isinstance(action, Action)
    tick = Tick(robot=ROBOT)
    tick.steer_deg_cmd = 33.0  # what a previous action left: every action sets its own
    if prim.name == "follow_route":
        planner = args["route"]
        planner.start(tick)  # type: ignore[attr-defined]
        args["route"] = planner.result  # type: ignore[attr-defined]
    action.start(tick)
    for _ in range(3):
        action.step(tick)
        tick.t_s += 0.004
    assert action.done is (prim.name in INSTANT)
    power, steer = ROBOT.get("power_limit_pct", 100.0), ROBOT.get("steer_limit_deg", 80.0)
    assert abs(tick.left_pct) <= power and abs(tick.right_pct) <= power
    assert abs(tick.steer_deg_cmd) <= steer
    if prim.name in FIXED:
        assert (tick.left_pct, tick.right_pct, tick.steer_deg_cmd) == pytest.approx(FIXED[prim.name], abs=1e-6)
    if prim.produces == "route":
        assert isinstance(action.result, Route)


def test_value_args_may_be_produced_later() -> None:
    holder: dict[str, object] = {}
    act = ACTIONS["plan_route"]({"layout": lambda: holder.get("layout"), "exit_side": "left"}, ROBOT)
    holder["layout"] = (1, 1, 1, 1)
    act.start(Tick())
    assert act.result.layout == (1, 1, 1, 1) and not act.result.corrected


#: each condition on a robot standing at the start (the default tick: white under the
#: sensor, nothing in sonar range), and after the tick changes (readings in canonical units)
AT_REST: dict[str, float | bool] = {
    "distance": 0.0, "course_distance": 0.0, "elapsed": 0.0, "run_time": 0.0, "heading": 0.0,
    "left_encoder": 0.0, "right_encoder": 0.0, "sonar": 2550.0, "light": 100.0,
    "wheel_stall": False, "t_junction": False, "line_lost": False, "line_found": False,
    "grey_marker": False, "train_passed": False, "touched": False, "steering": 0.0}
CHANGED: dict[str, tuple[dict[str, object], float]] = {
    "elapsed": ({"t_s": 1.5}, 1.5), "run_time": ({"t_s": 1.5}, 1.5),
    "left_encoder": ({"enc_left_deg": 455.0}, 455.0), "right_encoder": ({"enc_right_deg": 100.0}, 100.0),
    "sonar": ({"sonar_cm": 30.0}, 300.0), "light": ({"light": 0.25}, 25.0),
    "heading": ({"heading_deg": 30.0}, 30.0),
    "distance": ({"left_mm": 100.0, "right_mm": 140.0}, 120.0),  # the mean of the wheels
    "course_distance": ({"distance_mm": 120.0}, 120.0), "touched": ({"touch": True}, True),
    "steering": ({"steer_deg": 25.0}, 25.0)}


def test_every_condition_is_pinned() -> None:
    assert set(AT_REST) == {p.name for p in BUILTIN if p.kind is Kind.CONDITION} - {"done"}


@pytest.mark.parametrize("prim", [p for p in BUILTIN if p.kind is Kind.CONDITION and p.name != "done"],
                         ids=lambda p: p.name)
def test_detectors_build_reset_and_update(prim: Primitive) -> None:
    det = DETECTORS[prim.name](catalog_args(prim), ROBOT)
    assert isinstance(det, Detector)
    tick = Tick()
    det.reset(tick)
    value = det.update(tick)
    assert type(value) is (bool if prim.value == "bool" else float)
    assert value == AT_REST[prim.name]
    if prim.name in CHANGED:
        change, want = CHANGED[prim.name]
        for key, v in change.items():
            setattr(tick.odo if hasattr(tick.odo, key) else tick, key, v)
        assert det.update(tick) == pytest.approx(want)


@pytest.mark.parametrize("name", ["pid", "advanced_pid"])
def test_controllers_follow_the_protocol(name: str) -> None:
    prim = next(p for p in BUILTIN if p.name == name)
    ctl = CONTROLLERS[name](catalog_args(prim), ROBOT)
    ctl.reset()
    assert isinstance(ctl.step(10.0, 0.004), float)
    left, right = ctl.wheels(Tick(light=0.2), 1.0, 0.5, None)
    assert right > left  # left edge, on black: turn left
