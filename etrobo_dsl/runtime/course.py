"""The course runner: runs the plan in order, tick by tick, on a device.

One tick (:meth:`Program.run`): read the device port → the sensing front end
updates the tick (normalised light, odometry) → the plan steps the active item
(refresh its detectors, check its end, step its action or machine) → the front end
turns the commanded powers and steering into actuator values (battery compensation,
steering optimisation, limits) → write the port → ``sync`` (the simulator steps its
world; a robot sleeps to the deadline).

A section ends when its ``until`` holds (or, without one, when its action is done);
a ``run`` item ends when its machine reaches a final state. The run ends when the
plan is complete, when the device ends it (fall, course-out) or when the watchdog
sees the course time limit; every motor is stopped in each case.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, TypedDict

from etrobo_dsl.ir import Span
from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.runtime.engine import ActionSpec, RunContext, Running, store_result
from etrobo_dsl.runtime.evaluate import RunFailure, Slot
from etrobo_dsl.runtime.events import EventLog

if TYPE_CHECKING:
    from etrobo_dsl.devices.port import Device

#: docs/facts.md: 120 s per run (2015 rules); the watchdog's default
COURSE_TIME_LIMIT_S = 120.0


@dataclass(slots=True)
class PlanEntry:
    """A bound plan item: a section (``do`` until ``until``) or a machine run."""

    kind: str  # "section" | "run"
    name: str
    span: Span | None
    do: ActionSpec
    slots: tuple[Slot, ...]
    until: Callable[[], Any] | None  # None: until the action (or machine) is done
    budget_s: float | None
    reqs: tuple[str, ...] = ()
    goal: bool = False  # passes the goal gate (``goal`` in the plan)


@dataclass(slots=True)
class ItemResult:
    """What happened to one plan item. Times are device-clock seconds since the start."""

    name: str
    kind: str
    where: str
    reqs: tuple[str, ...]
    budget_s: float | None
    start_s: float | None = None
    end_s: float | None = None
    checkpoint_s: float | None = None  # time counted against the budget (REQ02 checkpoint)
    budget_met: bool | None = None  # None: no budget
    goal: bool = False  # the item that passes the goal gate: REQ02's target ends with it

    @property
    def time_s(self) -> float | None:
        if self.start_s is None or self.end_s is None:
            return None
        return self.end_s - self.start_s

    def to_json(self) -> dict[str, object]:
        return {"name": self.name, "kind": self.kind, "where": self.where, "reqs": list(self.reqs),
                "start_s": self.start_s, "end_s": self.end_s, "time_s": self.time_s,
                "budget_s": self.budget_s, "checkpoint_s": self.checkpoint_s,
                "budget_met": self.budget_met, "goal": self.goal}


@dataclass(slots=True)
class CalibrationSpec:
    """``black``/``white``: a raw value, or ``None`` to sample on the device."""

    black: float | None
    white: float | None
    threshold: float  # normalised 0..1 (0 = black, 1 = white)
    span: Span | None = None


class Stuck(TypedDict):
    """The watchdog's report: where the run was when the course time limit passed."""

    t_s: float
    state: str  # the active label (``section`` or ``machine/state``)
    where: str  # its ``file:line:col``, or ""
    section: str  # the plan item that was running ("" once the plan was over)


@dataclass
class RunResult:
    """The outcome of one run, as the runtime saw it (scoring is the simulator's)."""

    strategy: str
    end_reason: str  # "plan_complete" | "watchdog" | "device_end" | "run_error"
    t_end_s: float
    ticks: int
    items: list[ItemResult]
    events: EventLog
    stuck: Stuck | None = None  # the watchdog's report
    values: dict[str, Any] = field(default_factory=dict)
    calibration: dict[str, float] = field(default_factory=dict)
    #: an expression that could not be evaluated (t_s, state, where, section, message)
    error: dict[str, Any] | None = None

    @property
    def goal_s(self) -> float | None:
        """When the item marked ``goal`` ended: the run time REQ02's target covers.
        ``None`` without a ``goal`` item, or when the run never got past it."""
        return next((i.end_s for i in self.items if i.goal), None)


class PlanRunner:
    """Steps the plan's items in order and keeps their times and budgets."""

    def __init__(self, entries: list[PlanEntry], ctx: RunContext) -> None:
        self.entries = entries
        self.ctx = ctx
        self.results = [ItemResult(e.name, e.kind, str(e.span) if e.span else "", e.reqs, e.budget_s,
                                   goal=e.goal) for e in entries]
        self.index = -1
        self.item: PlanEntry | None = None
        self.action: Running | None = None
        self.checkpoint_from_s = 0.0
        self._slots: tuple[Slot, ...] = ()
        self._until: Callable[[], Any] = self._finished
        self._action_step: Callable[[Tick], None] = self._nothing

    @staticmethod
    def _finished() -> bool:
        return True

    @staticmethod
    def _nothing(tick: Tick) -> None:
        return None

    def action_done(self) -> bool:
        action = self.action
        return action is None or bool(action.done)

    def start(self, tick: Tick) -> bool:
        self.checkpoint_from_s = tick.t_s
        return self._next(tick)

    def step(self, tick: Tick) -> bool:
        """One tick of the plan; False once the last item has ended."""
        for s in self._slots:
            s.v = s.update(tick)
        if self._until():
            self._end(tick)
            if not self._next(tick):
                return False
        self._action_step(tick)
        return True

    def abort(self, tick: Tick, why: str) -> None:
        """End the run mid-item (watchdog, device end): stop the active action once."""
        if self.item is not None and self.action is not None:
            action, self.action = self.action, None
            action.stop(tick)
            self.ctx.log.add(tick.t_s, "item_end", self.item.name, why, self.item.span)
        self.item = None
        self.index = len(self.entries)
        self._slots, self._until, self._action_step = (), self._finished, self._nothing

    def _next(self, tick: Tick) -> bool:
        self.index += 1
        if self.index >= len(self.entries):
            self.item = None
            self._slots, self._until, self._action_step = (), self._finished, self._nothing
            return False
        item = self.entries[self.index]
        self.item = item
        log = self.ctx.log
        log.label = item.name
        log.where = item.span
        self.results[self.index].start_s = tick.t_s
        log.add(tick.t_s, "item_start", item.name, item.kind, item.span)
        for s in item.slots:
            s.detector.reset(tick)
        self.action = item.do.make()
        self.action.start(tick)
        # cached for the per-tick path
        self._slots = item.slots
        self._until = item.until or self.action_done
        self._action_step = self.action.step
        return True

    def _end(self, tick: Tick) -> None:
        item, action = self.item, self.action
        if item is None or action is None:  # stepped after the plan ended (or was aborted)
            return
        self.action = None
        action.stop(tick)
        store_result(item.do, action, self.ctx)
        record = self.results[self.index]
        record.end_s = tick.t_s
        log = self.ctx.log
        log.add(tick.t_s, "item_end", item.name, "", item.span)
        if item.budget_s is not None:
            record.checkpoint_s = tick.t_s - self.checkpoint_from_s
            record.budget_met = record.checkpoint_s <= item.budget_s + 1e-9
            self.checkpoint_from_s = tick.t_s
            verdict = "met" if record.budget_met else "missed"
            log.add(tick.t_s, "budget", item.name,
                    f"{record.checkpoint_s:.3f} s of {item.budget_s:g} s: {verdict}", item.span)

    def finish_budgets(self) -> None:
        """Budgeted items that never ended have missed their budget."""
        for record in self.results:
            if record.budget_s is not None and record.budget_met is None:
                record.budget_met = False


FrontEndFactory = Callable[[dict[str, float], float, float, float], Any]


def _default_frontend() -> FrontEndFactory:
    from etrobo_dsl.mechanisms.sensing import FrontEnd

    return FrontEnd


class Program:
    """An executable strategy (what the binder gives): run it once on a device."""

    def __init__(self, name: str, plan: list[PlanEntry], ctx: RunContext,
                 calibration: CalibrationSpec, robot: dict[str, float], period_s: float) -> None:
        self.name = name
        self.ctx = ctx
        self.plan = PlanRunner(plan, ctx)
        self.calibration = calibration
        self.robot = robot
        self.period_s = period_s
        self._ran = False

    def calibrate(self, device: Device) -> tuple[float, float]:
        """REQ03-01/02: black and white raw values, sampled on the device or fixed."""
        c = self.calibration
        black = c.black if c.black is not None else float(device.calibration_sample("black"))
        white = c.white if c.white is not None else float(device.calibration_sample("white"))
        return black, white

    def run(self, device: Device, *, time_limit_s: float = COURSE_TIME_LIMIT_S,
            frontend: FrontEndFactory | None = None, start_distance_mm: float = 0.0) -> RunResult:
        """Run the plan on ``device`` until it completes, the device ends it or the
        watchdog fires. The device's motors are stopped in every case.

        ``start_distance_mm``: the course distance the robot starts at (a run started
        mid-course), where its odometry's ``course_distance`` begins."""
        if self._ran:
            raise RuntimeError("a Program runs once; bind the strategy again")
        self._ran = True
        ctx, tick, log, plan = self.ctx, self.ctx.tick, self.ctx.log, self.plan
        tick.dt_s = self.period_s
        tick.robot = self.robot
        black, white = self.calibrate(device)
        fe = (frontend or _default_frontend())(self.robot, black, white, self.calibration.threshold)
        tick.threshold = self.calibration.threshold
        read, write, sync = device.read, device.write, device.sync
        update, output, step = fe.update, fe.output, plan.step
        reason, ticks = "plan_complete", 0
        stuck: Stuck | None = None
        error: dict[str, Any] | None = None
        tick.odo.distance_mm = float(start_distance_mm)
        try:
            update(read(), tick)
            log.add(tick.t_s, "calibration", "light",
                    f"black={black:g} white={white:g} threshold={self.calibration.threshold:g}",
                    self.calibration.span)
            log.add(tick.t_s, "run_start", self.name)
            try:
                if plan.start(tick):
                    while True:
                        if not step(tick):
                            break
                        left, right, steer = output(tick)
                        write(left, right, steer)
                        ticks += 1
                        if not sync():
                            # a device that stops at the time limit itself (the simulator
                            # does) is the watchdog firing too: report where it was stuck
                            late = tick.t_s + tick.dt_s >= time_limit_s - 1e-9
                            reason = "watchdog" if late else "device_end"
                            break
                        update(read(), tick)
                        if tick.t_s >= time_limit_s:
                            reason = "watchdog"
                            break
            except RunFailure as exc:  # an expression that cannot be evaluated: a located failure
                reason = "run_error"
                error = {"t_s": tick.t_s, "state": log.label, "where": str(exc.span) if exc.span else "",
                         "section": plan.item.name if plan.item else "", "message": exc.message}
                log.add(tick.t_s, "run_error", log.label, exc.message, exc.span)
            if reason == "watchdog":
                t_s = max(tick.t_s, time_limit_s)
                stuck = {"t_s": t_s, "state": log.label, "where": str(log.where) if log.where else "",
                         "section": plan.item.name if plan.item else ""}
                log.add(t_s, "watchdog", log.label, f"course time limit {time_limit_s:g} s", log.where)
            elif reason == "device_end":
                log.add(tick.t_s, "device_end", log.label, "the device ended the run", log.where)
            plan.abort(tick, reason)
        finally:
            device.stop_all()
        plan.finish_budgets()
        log.add(tick.t_s, "run_end", self.name, reason)
        return RunResult(self.name, reason, tick.t_s, ticks, plan.results, log, stuck,
                         dict(ctx.values), {"black": black, "white": white,
                                            "threshold": self.calibration.threshold}, error)
