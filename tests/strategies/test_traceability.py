"""The traceability matrix, on IR built by hand (independent of the parser)."""

from __future__ import annotations

import csv
import io

from etrobo_dsl.ir import (ActionRef, Arg, Binary, Call, Calibration, Machine, Name, Number,
                           Profile, RunMachine, Section, State, Strategy, Transition)
from etrobo_dsl.traceability import (build_matrix, elements_of, render_csv, render_html,
                                     render_markdown, specs_of)

REQS = {"requirements": [
    {"id": "REQ01", "text": "Conquer all six difficult sections", "groups": [
        {"name": "Conquer Figure L", "specs": [
            {"id": "REQ01-10", "text": "trace, detect the T-junction, stop"},
            {"id": "REQ01-11", "text": "back up a fixed distance"},
            {"id": "REQ01-12", "text": "turn right 55 deg"}]}]},
    {"id": "REQ03", "text": "Stable run", "groups": [
        {"name": "Calibrate", "specs": [{"id": "REQ03-01", "text": "black"}]},
        {"name": "Line-trace stably", "specs": [{"id": "REQ03-06", "text": "PID"}]}]},
]}


def _call(func: str, **kw: object) -> Call:
    args = tuple(Arg(k, v if not isinstance(v, str) else Name(v)) for k, v in kw.items())  # type: ignore[arg-type]
    return Call(func, args)


def _strategy() -> Strategy:
    sub = Machine("line_return", "search", (
        State("search", do=ActionRef(_call("search_line")),
              transitions=(Transition(Name("done"), "found"),)),
        State("found", final=True)))
    fig = Machine("figure_l", "find_t", (
        State("find_t", do=ActionRef(_call("line_trace", edge="right", profile="board")),
              transitions=(Transition(Name("t_junction"), "back", reqs=("REQ01-10",)),),
              reqs=("REQ01-10",)),
        State("back", do=ActionRef(_call("drive", left=Number(-30, "%"), right=Number(-30, "%"))),
              transitions=(Transition(Name("done"), "ret"),), reqs=("REQ01-11",)),
        State("ret", do=ActionRef(Call("line_return")),
              transitions=(Transition(Name("done"), "finish"),)),
        State("finish", final=True)), reqs=("REQ01-10", "REQ01-11"))
    return Strategy(
        "demo", reqs=("REQ03",),
        calibration=Calibration(Name("sample"), Name("sample"), Number(50, "%"), reqs=("REQ03-01",)),
        profiles=(Profile("board", _call("advanced_pid", kp=Number(1.0)), reqs=("REQ03-06",)),),
        plan=(Section("s1", ActionRef(_call("line_trace", profile="board")),
                      Binary(">=", Call("course_distance"), Number(1, "m")), reqs=("REQ03-06", "REQ09-99")),
              RunMachine(Call("figure_l"), reqs=("REQ01-12",))),
        machines=(fig, sub))


def test_specs_are_flattened_in_file_order() -> None:
    specs = specs_of(REQS)
    assert [s.id for s in specs] == ["REQ01-10", "REQ01-11", "REQ01-12", "REQ03-01", "REQ03-06"]
    assert specs[3].group == "Calibrate" and specs[3].requirement == "REQ03"


def test_elements_carry_their_ids_and_primitives() -> None:
    els = {e.path: e for e in elements_of(_strategy())}
    assert els["machine figure_l / state find_t"].primitives == ("line_trace", "t_junction", "advanced_pid")
    # a state calling a sub-machine uses the sub-machine's primitives
    fig = els["machine figure_l"]
    assert "search_line" in fig.primitives and "line_return" not in fig.primitives
    # the run item uses the machine's primitives
    assert "drive" in els["run figure_l"].primitives
    assert els["calibration"].primitives == ("calibration",)
    assert "machine line_return" not in els  # carries no ids


def test_matrix_links_specs_elements_and_mechanisms() -> None:
    m = build_matrix([_strategy()], REQS, resolve=lambda n: f"pkg.{n}.Impl" if n == "drive" else None)
    rows = {r.spec.id: r for r in m.rows}
    assert [e.path for e in rows["REQ01-11"].elements] == ["machine figure_l", "machine figure_l / state back"]
    mech = {x.primitive: x for x in rows["REQ01-11"].mechanisms}
    assert mech["drive"].technology == "running mechanism"
    assert mech["drive"].implementation == "pkg.drive.Impl"
    # the state is more specific than the machine: only its own mechanism is listed
    assert set(mech) == {"drive"}
    # REQ01-12 sits on the run item only: everything the machine and its sub-machine use
    run_mech = {x.primitive: x for x in rows["REQ01-12"].mechanisms}
    assert run_mech["search_line"].technology == "line return"
    assert run_mech["search_line"].implementation is None
    assert "done" not in run_mech  # an engine event, not a mechanism
    assert {x.technology for x in rows["REQ03-06"].mechanisms} >= {"Advanced PID", "self-position estimation"}
    assert m.uncovered == ()
    assert set(m.unknown) == {"REQ09-99"}
    assert [e.path for e in m.requirement_elements["REQ03"]] == ["strategy demo"]


def test_uncovered_specs_are_reported() -> None:
    strat = Strategy("empty")
    m = build_matrix([strat], REQS, resolve=lambda n: None)
    assert len(m.uncovered) == 5
    assert "NOT COVERED" in render_markdown(m)
    assert "0/5 specs covered" in render_markdown(m)


def test_renderers() -> None:
    m = build_matrix([_strategy()], REQS, resolve=lambda n: None)
    md = render_markdown(m)
    assert "## REQ01 Conquer all six difficult sections" in md
    assert "| Conquer Figure L | REQ01-11 |" in md
    rows = list(csv.reader(io.StringIO(render_csv(m))))
    assert rows[0][2] == "spec" and len(rows) == 6
    assert rows[1][2] == "REQ01-10"
    page = render_html(m)
    assert page.startswith("<!DOCTYPE html>") and "<td>REQ03-06</td>" in page
    assert "unknown ids: REQ09-99" in page


def test_specs_from_the_requirements_loader(tmp_path) -> None:  # type: ignore[no-untyped-def]
    import yaml

    from etrobo_dsl.requirements import load_requirements

    path = tmp_path / "reqs.yaml"
    path.write_text(yaml.safe_dump(REQS), encoding="utf-8")
    loaded = [(s.requirement, s.group, s.id) for s in specs_of(load_requirements(path))]
    raw = [(s.requirement, s.group, s.id) for s in specs_of(REQS)]
    assert loaded == raw


def test_seed_requirements_file_has_every_seed_spec() -> None:
    from pathlib import Path

    from etrobo_dsl.requirements import load_requirements

    path = Path(__file__).resolve().parents[2] / "strategies" / "requirements.yaml"
    ids = [s.id for s in specs_of(load_requirements(path))]
    expected = ([f"REQ01-{i:02d}" for i in (*range(1, 14), *range(18, 22))]
                + [f"REQ02-{i:02d}" for i in range(1, 10)] + [f"REQ03-{i:02d}" for i in range(1, 8)])
    assert ids == expected
