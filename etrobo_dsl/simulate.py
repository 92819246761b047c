"""The composition root for simulation: strategy file → lint → bind → run on the
simulator → the ``etrobo-dsl sim --json`` object.

Used by ``etrobo-dsl sim``/``score`` and by the trials engine::

    simulate("strategies/r_course.etr", seed=3, overrides=["back_up=20mm"])

The object (issue 4 item 5) holds at least ``completed``, ``run_time_s``,
``bonus_s``, ``result_time_s``, ``sections`` (plan items, ``kind: "plan"``, and the
course's difficult sections, ``kind: "difficult"``), ``failure``, ``sim_time_s``,
``wall_time_s``, ``strategy``, ``course``, ``seed``, ``overrides`` and ``events``.

Where the wall time goes: ``wall_time_s`` is the whole call; ``setup_s`` is loading,
linting and binding the strategy and preparing the course (``course_s`` of it, the
simulator's construction: mostly the course's reflectance raster, which
``raster`` says was "drawn", "drawn, cached", read from the "disk cache" or already
in "memory"); ``run_wall_s`` is the closed loop itself (run, close, score). Writing a
trace makes up the rest.
"""

from __future__ import annotations

import os
import time
from typing import TYPE_CHECKING, Any, Callable, Mapping, Sequence

from etrobo_dsl.errors import StrategyError, UsageError
from etrobo_dsl.fileio import input_problem
from etrobo_dsl.locate import strategy_course, strategy_robot
from etrobo_dsl.reasons import End, SimEvent, Timeline, run_reason, section_reasons
from etrobo_dsl.robot import load_robot, with_values
from etrobo_dsl.startpoint import parse_start, plan_from

if TYPE_CHECKING:
    from etrobo_dsl.lint import LintReport
    from etrobo_dsl.runtime import Event, RunResult
    from etrobo_dsl.tracefile import TraceRecorder


def _randomize(randomize: Sequence[str] | str) -> tuple[str, ...]:
    if isinstance(randomize, str):
        randomize = [randomize]
    out: list[str] = []
    for item in randomize:
        out += [w.strip() for w in str(item).split(",") if w.strip()]
    return tuple(out)


def load_checked(strategy: str | os.PathLike[str], overrides: Sequence[str] = (), *,
                 robot: str | None = None, course: str | None = None) -> LintReport:
    """Lint ``strategy`` with ``overrides`` (and the ``robot``/``course`` a command line
    gave); the lint report, or :class:`StrategyError` carrying every error-level finding
    (``sim`` prints them as ``lint`` does). A clean report of an unchanged file comes
    from the lint result cache (:mod:`etrobo_dsl.lintcache`), equal to a new lint's."""
    from etrobo_dsl import lintcache

    path = os.fspath(strategy)
    problem = input_problem(path)
    if problem is not None:  # "no such file", "it is a FIFO (named pipe)...", a symlink loop
        raise UsageError(f"cannot read strategy {path}: {problem}",
                         hint="give a strategy file (.etr, .yaml or .yml)")
    entry = lintcache.probe(path, list(overrides), robot=robot, course=course)
    report = entry.load() if entry is not None else None
    if report is None:
        from etrobo_dsl.lint import lint_file

        report = lint_file(path, overrides=list(overrides), robot=robot, course=course)
        if entry is not None and report.source == entry.data.decode("utf-8-sig"):
            entry.save(report)  # only what was linted: not a file changed meanwhile
    errors = tuple(d for d in report.diagnostics if d.is_error)
    if errors or report.strategy is None:
        raise StrategyError(f"{path}: {len(errors)} lint error(s); not simulated",
                            diagnostics=errors or report.diagnostics)
    return report


def simulate(strategy: str | os.PathLike[str], *, course: str | None = None, seed: int = 0,
             overrides: Sequence[str] = (), randomize: Sequence[str] | str = (),
             trace_path: str | None = None, robot: str | None = None,
             events: bool = False, start: str | None = None,
             from_item: str | None = None,
             robot_values: Mapping[str, float] | None = None,
             checked: LintReport | None = None) -> dict[str, Any]:
    """Simulate one run of ``strategy``; the ``sim --json`` object.

    ``course`` defaults to the strategy's ``course``; ``robot`` to its ``robot``.
    ``events=True`` puts the event log itself (not its length) in the object.
    ``start`` (``"s=14250mm"`` or ``"1200mm,800mm,90deg"``) starts the robot there
    instead of at the course's start; ``from_item`` starts the plan at that item
    (:mod:`etrobo_dsl.startpoint`). ``robot_values`` moves numbers of the simulated
    robot's profile (``{"motor.time_constant_s": 0.08}``): the robot on the mat differs
    from the profile the program was written with, which the program keeps.
    ``checked`` is the strategy's lint report with these overrides, robot and course
    (:func:`load_checked`'s), when the caller has it already: a trials worker lints
    its strategy once for all its trials.
    Raises :class:`StrategyError` for lint errors, :class:`UsageError`/``CourseError``
    for an unknown course or robot.
    """
    wall0 = time.perf_counter()
    path = os.fspath(strategy)
    start_at = parse_start(start) if start else None  # a bad --start costs no lint or course
    if int(seed) < 0:  # numpy's generator refuses it deep inside the simulator otherwise
        raise UsageError(f"seed must be 0 or more, got {seed}")
    if trace_path:  # a trace that cannot be written is refused before the run, not after it
        from etrobo_dsl.fileio import check_output_path

        check_output_path(trace_path, "trace")
    # a course or robot the command line names is checked first: its error is a usage
    # error (exit 2), not a finding in a strategy that does not name it
    if robot:
        load_robot(robot)
    if course:
        from etrobo_dsl.sim import load_course

        load_course(course)
    report = checked if checked is not None else load_checked(path, overrides, robot=robot, course=course)
    from etrobo_dsl.runtime import EventLog, bind
    from etrobo_dsl.sim import Simulator

    ir_strategy = report.strategy
    assert ir_strategy is not None  # load_checked refuses a report without a strategy
    course_name = strategy_course(ir_strategy, path, course)
    if not course_name:
        raise UsageError(f"{path}: no course to run on",
                         hint="give --course R|L, or `course R` in the strategy")
    profile = load_robot(strategy_robot(ir_strategy, path, robot))
    if from_item:
        ir_strategy = plan_from(ir_strategy, from_item)
    rand = _randomize(randomize)
    course0 = time.perf_counter()
    from etrobo_dsl.sim.geometry import Pose

    sim = Simulator(course=course_name, robot=with_values(profile, robot_values or {}), seed=seed, randomize=rand,
                    start=Pose(*start_at) if isinstance(start_at, tuple) else start_at)
    course_s = time.perf_counter() - course0
    log = EventLog()
    recorder = sim.record() if trace_path else None
    if recorder is not None:
        log.listener = _trace_listener(recorder)
    parsed: Mapping[str, Any] = {}
    if overrides:  # the parser is imported only for them
        from etrobo_dsl.lang import parse_overrides

        parsed = parse_overrides(list(overrides))[0]  # already linted: no errors here
    program = bind(ir_strategy, overrides=parsed, robot=profile, check=False, log=log)
    run0 = time.perf_counter()
    try:
        result = program.run(sim, time_limit_s=float(sim.course.time_limit_s),
                             start_distance_mm=sim.start_s_mm)
    finally:
        sim.close()
    score = sim.score()
    run_wall_s = time.perf_counter() - run0
    out = assemble(result, score, strategy_path=path, course=course_name, seed=seed,
                   overrides=overrides, randomize=rand, events=events,
                   sim_events=sim.events, end=_end_of(sim, program))
    if start:
        out["start"] = start
    if from_item:
        out["from_item"] = from_item
    saved = None
    if recorder is not None and trace_path:  # a recorder exactly when there is a trace path
        recorder.meta.update({"strategy": ir_strategy.name, "strategy_path": path,
                              "overrides": list(overrides), "result": _trace_result(out)})
        saved = str(recorder.save(trace_path))
    out["wall_time_s"] = time.perf_counter() - wall0
    out["setup_s"] = run0 - wall0
    out["course_s"] = course_s
    out["run_wall_s"] = run_wall_s
    out["raster"] = str(getattr(sim.raster, "origin", "drawn"))
    if saved:
        out["trace"] = saved
    return out


def _trace_result(out: Mapping[str, Any]) -> dict[str, Any]:
    """The outcome a trace keeps (``replay`` highlights failed runs with it)."""
    keep = ("completed", "run_time_s", "bonus_s", "result_time_s", "failure", "end_reason")
    return {**{k: out.get(k) for k in keep},
            "sections": [{"name": s.get("name"), "cleared": bool(s.get("cleared")), "why": s.get("why", "")}
                         for s in out.get("sections", ()) if s.get("kind") == "difficult"]}


#: runtime event kinds under the names the trace format uses for them
TRACE_KINDS = {"state_enter": "state", "item_start": "section"}


def _trace_listener(recorder: TraceRecorder) -> Callable[[Event], None]:
    """Copy runtime events into the trace, and label its rows with the active state."""

    def listen(event: Event) -> None:
        kind = TRACE_KINDS.get(event.kind, event.kind)
        recorder.mark(event.t_s, kind, f"{event.name} {event.detail}".strip(), event.where)
        if event.kind in ("state_enter", "item_start"):
            recorder.set_label(event.name)

    return listen


def _end_of(sim: Any, program: Any) -> End:
    """Where the simulated run ended, for the reasons (etrobo_dsl.reasons)."""
    goal = next(((g.name, float(g.s_mm)) for g in sim.course.gates if g.goal), None)
    return End(sim.t, sim.x, sim.y, sim.course_distance_mm(), float(program.ctx.tick.odo.distance_mm),
               goal, float(sim.course.time_limit_s), sim.start_s_mm)


def assemble(result: RunResult, score: Mapping[str, Any], *, strategy_path: str, course: str, seed: int,
             overrides: Sequence[str], randomize: Sequence[str], events: bool,
             sim_events: Sequence[SimEvent] = (), end: End | None = None) -> dict[str, Any]:
    """Merge the runtime's view (plan items, events, stuck state) with the simulator's
    score (run time, bonus, difficult sections, fall/course-out) and its events; with
    ``end``, say why the run and each uncleared section ended as they did."""
    plan = [{**item.to_json(), "kind": "plan", "cleared": item.end_s is not None, "bonus_s": 0.0}
            for item in result.items]
    difficult = []
    for sec in score.get("sections", ()):
        entry = {k: v for k, v in sec.items() if k != "kind"}
        entry.update({"name": sec.get("name"), "kind": "difficult", "type": sec.get("kind"),
                      "cleared": bool(sec.get("cleared")),
                      "bonus_s": float(sec.get("bonus_s") or 0.0),
                      "time_s": sec.get("time_s"), "budget_s": None, "budget_met": None,
                      "why": sec.get("why", "")})
        difficult.append(entry)
    failure = _failure(result, score)
    run_time = float(score.get("run_time_s", 120.0))
    bonus = float(score.get("bonus_s", sum(d["bonus_s"] for d in difficult)))
    timeline = Timeline((e.to_json() for e in result.events), sim_events)
    log = timeline.events()
    out = {
        "strategy": result.strategy,
        "path": strategy_path,
        "course": course,
        "seed": seed,
        "overrides": list(overrides),
        "randomize": list(randomize),
        "completed": bool(score.get("completed", False)),
        "run_time_s": run_time,
        "bonus_s": bonus,
        "result_time_s": float(score.get("result_time_s", run_time - bonus)),
        "sections": plan + difficult,
        "budgets": {"met": sum(1 for p in plan if p["budget_met"] is True),
                    "missed": sum(1 for p in plan if p["budget_met"] is False)},
        "failure": failure,
        "end_reason": result.end_reason,
        "sim_time_s": result.t_end_s,
        "ticks": result.ticks,
        "events": log if events else len(log),
    }
    if end is not None:
        for name, why in section_reasons(difficult, timeline, end).items():
            next(d for d in difficult if d["name"] == name)["reason"] = why
        out["reason"], out["reason_key"] = run_reason(out, timeline, end)
    return out


def _failure(result: RunResult, score: Mapping[str, Any]) -> dict[str, Any] | None:
    """The simulator's failure (fall, course-out, train contact), or the watchdog's."""
    sim_failure = score.get("failure")
    if sim_failure:
        failure = dict(sim_failure)
        failure.setdefault("state", result.events.label)
        failure.setdefault("section", result.stuck["section"] if result.stuck else _active(result))
        failure.setdefault("source", str(result.events.where) if result.events.where else "")
        return failure
    if result.error is not None:
        e = result.error
        return {"kind": "run_error", "t_s": e["t_s"], "state": e["state"], "section": e["section"],
                "where": e["where"], "source": e["where"], "detail": e["message"]}
    if result.stuck is not None:
        return {"kind": "stuck", **result.stuck, "source": result.stuck["where"]}
    return None


def _active(result: RunResult) -> str:
    """The plan item that was running when the run ended ("" once the plan completed)."""
    for item in result.items:
        if item.start_s is not None and item.end_s is None:
            return str(item.name)
    return ""


def combine(runs: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The team result of several runs (the L and R courses): sums of run time, bonus
    and result time (docs/facts.md: the team result is L + R)."""
    return {
        "courses": [r.get("course") for r in runs],
        "strategies": [r.get("strategy") for r in runs],
        "completed": all(bool(r.get("completed")) for r in runs),
        "run_time_s": sum(float(r["run_time_s"]) for r in runs),
        "bonus_s": sum(float(r["bonus_s"]) for r in runs),
        "result_time_s": sum(float(r["result_time_s"]) for r in runs),
        "sections_cleared": sum(1 for r in runs for s in r["sections"]
                                if s.get("kind") == "difficult" and s.get("cleared")),
        "sections_total": sum(1 for r in runs for s in r["sections"] if s.get("kind") == "difficult"),
        "budgets_met": sum(int(r.get("budgets", {}).get("met", 0)) for r in runs),
        "budgets_missed": sum(int(r.get("budgets", {}).get("missed", 0)) for r in runs),
    }
