"""The binder: a strategy's IR → an executable :class:`~etrobo_dsl.runtime.course.Program`.

It resolves every primitive through the catalog to its implementation (the
mechanisms registry, or a user package's registered implementation), profiles to
controllers, params (with ``--set`` overrides), machine parameters (sub-machine
arguments) and produced values, and converts quantities to canonical floats.

One source of truth: before binding, the linter checks the strategy and the binder
refuses exactly what it refuses (:class:`StrategyError` with the linter's
diagnostics). What the binder still raises by itself is a bug in that agreement,
reported with a location all the same.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

from etrobo_dsl import ir
from etrobo_dsl.catalog import USER_IMPLEMENTATIONS, Catalog, Kind, Primitive, default_catalog
from etrobo_dsl.diagnostics import Diagnostic
from etrobo_dsl.errors import StrategyError
from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.robot import RobotProfile, load_robot
from etrobo_dsl.runtime.course import CalibrationSpec, PlanEntry, Program
from etrobo_dsl.runtime.engine import (ActionSpec, MachineRunner, RunContext, StateNode,
                                       TransitionNode)
from etrobo_dsl.runtime.evaluate import (Compiled, Detectors, Scope, ValueStore, compile_expr,
                                         run_error)
from etrobo_dsl.runtime.events import EventLog
from etrobo_dsl.lang.limits import MAX_MACHINE_DEPTH, machine_depth_message

@dataclass
class Implementations:
    """Name → implementation class, per kind (constructor ``Cls(args, robot)``)."""

    actions: dict[str, Any] = field(default_factory=dict)
    detectors: dict[str, Any] = field(default_factory=dict)
    controllers: dict[str, Any] = field(default_factory=dict)

    def table(self, kind: Kind) -> dict[str, Any]:
        return {Kind.ACTION: self.actions, Kind.CONDITION: self.detectors,
                Kind.CONTROLLER: self.controllers}[kind]


def default_implementations(catalog: Catalog | None = None) -> Implementations:
    """The mechanisms registry plus primitives registered by user packages."""
    from etrobo_dsl.mechanisms import registry

    impls = Implementations(dict(registry.ACTIONS), dict(registry.DETECTORS),
                            dict(registry.CONTROLLERS))
    catalog = catalog or default_catalog()
    for name, impl in USER_IMPLEMENTATIONS.items():
        primitive = catalog.get(name)
        if primitive is not None:
            impls.table(primitive.kind)[name] = impl
    return impls


# Closures made here bind the runner of this plan item, not the loop variable's last value.
def _returns(runner: MachineRunner) -> Callable[[], MachineRunner]:
    return lambda: runner


def _runner_done(runner: MachineRunner) -> Callable[[], bool]:
    return lambda: runner.done


def robot_constants(profile: RobotProfile) -> dict[str, float]:
    from etrobo_dsl.mechanisms.sensing import robot_constants as flatten

    return flatten(profile.data)


def lint_errors(strategy: ir.Strategy, overrides: Mapping[str, ir.Expr] | None
                ) -> list[Diagnostic]:
    """The linter's error-level findings for ``strategy`` with ``overrides``."""
    from etrobo_dsl.lint import check_strategy

    diags = check_strategy(strategy, overrides=dict(overrides or {}))
    return [d for d in diags if d.is_error]


def bind(strategy: ir.Strategy, *, overrides: Mapping[str, ir.Expr] | None = None,
         robot: RobotProfile | None = None, catalog: Catalog | None = None,
         implementations: Implementations | None = None, check: bool = True,
         log: EventLog | None = None) -> Program:
    """Bind ``strategy`` into a :class:`Program` that runs once.

    ``check=False`` skips the linter (tests that build IR by hand use it); everything
    the binder cannot resolve is still a located :class:`StrategyError`.
    """
    if check:
        errors = lint_errors(strategy, overrides)
        if errors:
            raise StrategyError(f"{strategy.name}: {len(errors)} lint error(s); not run",
                                diagnostics=tuple(errors))
    catalog = catalog or default_catalog()
    robot = robot or load_robot(strategy.robot or "nxtrike")
    impls = implementations or default_implementations(catalog)
    return _Binder(strategy, catalog, robot, impls, overrides or {}, log).program()


def _produced_names(strategy: ir.Strategy) -> frozenset[str]:
    refs: list[ir.ActionRef] = [item.do for item in strategy.plan if isinstance(item, ir.Section)]
    for m in strategy.machines:
        for s in m.states:
            refs += ([s.do] if s.do else []) + list(s.entry) + list(s.exit)
            refs += [e for t in s.transitions for e in t.effects]
        refs += [e for t in m.transitions for e in t.effects]
    return frozenset(r.bind for r in refs if r.bind)


class _Binder:
    def __init__(self, strategy: ir.Strategy, catalog: Catalog, robot: RobotProfile,
                 impls: Implementations, overrides: Mapping[str, ir.Expr],
                 log: EventLog | None) -> None:
        self.strategy = strategy
        self.catalog = catalog
        self.profile = robot
        self.robot = robot_constants(robot)
        self.impls = impls
        events = log if log is not None else EventLog()  # an empty log is falsy: test None
        self.ctx = RunContext(Tick(dt_s=robot.period_s), events, ValueStore())
        params: dict[str, Compiled] = {}
        self.root = Scope(catalog, params, self.ctx.values, _produced_names(strategy))
        for name, expr in overrides.items():
            if strategy.param(name) is None:
                raise run_error(f"--set {name}: no param '{name}' in {strategy.name}", None)
        for p in strategy.params:  # file order: a default may use an earlier param
            value = self._const(overrides.get(p.name, p.default), self.root, f"param {p.name}")
            params[p.name] = Compiled.constant(value)

    # ------------------------------------------------------------------ the program
    def program(self) -> Program:
        s = self.strategy
        entries: list[PlanEntry] = []
        done_ref: list[Callable[[], bool]] = []

        def plan_done() -> bool:
            return done_ref[0]()

        for item in s.plan:
            if isinstance(item, ir.Section):
                dets = Detectors(self._detector)
                spec = self._do(item.do, self.root, f"{item.name}", 0)
                until = (compile_expr(item.until, self.root, dets, plan_done).fn
                         if item.until is not None else None)
                entries.append(PlanEntry("section", item.name, item.span, spec,
                                         tuple(dets.slots), until,
                                         self._budget(item.budget), item.reqs, item.goal))
            else:
                runner = self._machine_call(item.machine, self.root, item.label, 1)
                spec = ActionSpec(item.machine.func, item.machine.span, None, _returns(runner))
                entries.append(PlanEntry("run", item.label, item.span, spec, (),
                                         _runner_done(runner), self._budget(item.budget),
                                         item.reqs, item.goal))
        program = Program(s.name, entries, self.ctx, self._calibration(), self.robot,
                          self.profile.period_s)
        done_ref.append(program.plan.action_done)
        return program

    def _budget(self, expr: ir.Expr | None) -> float | None:
        return None if expr is None else float(self._const(expr, self.root, "budget"))

    def _calibration(self) -> CalibrationSpec:
        c = self.strategy.calibration
        light = self.profile.section("light")
        if c is None:  # fixed raw values from the robot profile, threshold mid-span
            return CalibrationSpec(float(light.get("black_raw", 591)),
                                   float(light.get("white_raw", 542)), 0.5)

        def raw(e: ir.Expr) -> float | None:
            if isinstance(e, ir.Name) and e.id == "sample":
                return None
            return float(self._const(e, self.root, "calibration"))

        threshold = float(self._const(c.threshold, self.root, "threshold")) / 100.0
        return CalibrationSpec(raw(c.black), raw(c.white), threshold, c.span)

    # ------------------------------------------------------------------ machines
    def _machine_call(self, call: ir.Call, caller: Scope, label: str, depth: int) -> MachineRunner:
        machine = self.strategy.machine(call.func)
        if machine is None:
            raise run_error(f"no machine '{call.func}'", call.span)
        if depth > MAX_MACHINE_DEPTH:
            message, hint = machine_depth_message(call.func, depth)
            raise run_error(message, call.span, hint)
        locals_: dict[str, Compiled] = {}
        given = _match_args(call, [p.name for p in machine.params])
        for p in machine.params:
            if p.name in given:
                locals_[p.name] = compile_expr(given[p.name], caller)
            else:
                locals_[p.name] = compile_expr(p.default, self.root.child(locals_, machine.name))
        scope = self.root.child(locals_, machine.name)
        return self._machine(machine, scope, label, depth)

    def _machine(self, m: ir.Machine, scope: Scope, label: str, depth: int) -> MachineRunner:
        runner = MachineRunner(m.name, label, m.span, self.ctx)
        machine_dets = Detectors(self._detector)
        machine_level = [self._transition(t, scope, machine_dets, runner, "machine")
                         for t in m.transitions]
        for st in m.states:
            node = StateNode(st.name, f"{label}/{st.name}", st.span, st.final)
            runner.states[st.name] = node
            if st.final:
                continue
            dets = Detectors(self._detector)
            own = [self._transition(t, scope, dets, runner, "state") for t in st.transitions]
            if st.timeout is not None:
                own.append(self._timeout(st.timeout, scope, runner))
            node.checks = tuple(machine_level + own)
            node.slots = tuple(machine_dets.slots + dets.slots)
            node.entry = tuple(self._instant(a, scope) for a in st.entry)
            node.exit = tuple(self._instant(a, scope) for a in st.exit)
            if st.do is not None:
                node.do = self._do(st.do, scope, node.label, depth)
        for node in runner.states.values():
            for tr in node.checks:
                tr.target = runner.states.get(tr.target_name)
                if tr.target is None:
                    raise run_error(f"machine '{m.name}' has no state '{tr.target_name}'", tr.span)
        if m.initial is not None:
            runner.initial = runner.states.get(m.initial)
            if runner.initial is None:
                raise run_error(f"machine '{m.name}' has no state '{m.initial}'", m.initial_span)
        return runner

    def _transition(self, t: ir.Transition, scope: Scope, dets: Detectors,
                    runner: MachineRunner, kind: str) -> TransitionNode:
        cond = compile_expr(t.event, scope, dets, runner.action_done)
        guard = compile_expr(t.guard, scope, dets, runner.action_done) if t.guard else None
        effects = tuple(self._instant(a, scope) for a in t.effects)
        return TransitionNode(cond.fn, guard.fn if guard else None, t.target, effects, t.span,
                              kind, _text(t.event) + (f" if {_text(t.guard)}" if t.guard else ""))

    def _timeout(self, t: ir.Timeout, scope: Scope, runner: MachineRunner) -> TransitionNode:
        after = float(self._const(t.after, scope, "timeout"))
        tick = self.ctx.tick

        def expired() -> bool:
            return tick.t_s - runner.entered_s >= after

        return TransitionNode(expired, None, t.target, (), t.span, "timeout", f"timeout {after:g} s")

    # ------------------------------------------------------------------ actions
    def _do(self, ref: ir.ActionRef, scope: Scope, label: str, depth: int) -> ActionSpec:
        """A state's or section's ``do``: an action, or a machine (a sub-machine)."""
        if self.strategy.machine(ref.call.func) is not None:
            runner = self._machine_call(ref.call, scope, f"{label}/{ref.call.func}", depth + 1)
            return ActionSpec(ref.call.func, ref.call.span, None, lambda: runner)
        return self._action(ref, scope)

    def _instant(self, ref: ir.ActionRef, scope: Scope) -> ActionSpec:
        if self.strategy.machine(ref.call.func) is not None:
            raise run_error(f"machine '{ref.call.func}' cannot run as an entry, exit or effect",
                            ref.call.span, "run a machine as a state's `do`")
        return self._action(ref, scope)

    def _action(self, ref: ir.ActionRef, scope: Scope) -> ActionSpec:
        call = ref.call
        primitive = self._primitive(call, Kind.ACTION)
        cls = self._impl(primitive, call)
        consts, lazies, profiles = self._args(primitive, call, scope)
        robot = self.robot

        def make() -> Any:
            args = dict(consts)
            for name, fn in lazies:
                args[name] = fn()
            for name, build in profiles:
                args[name] = build()
            return cls(args, robot)

        return ActionSpec(call.func, call.span, ref.bind, make)

    def _detector(self, primitive: Primitive, call: ir.Call, scope: Scope) -> Any:
        cls = self._impl(primitive, call)
        consts, lazies, profiles = self._args(primitive, call, scope)
        if lazies or profiles:
            raise run_error(f"the arguments of condition '{call.func}' must be known before the run",
                            call.span, "use params, machine parameters or literals")
        return cls(consts, self.robot)

    def _controller(self, name: str, span: ir.Span | None) -> Callable[[], Any]:
        profile = self.strategy.profile(name)
        if profile is None:
            raise run_error(f"no profile '{name}'", span)
        call = profile.controller
        primitive = self._primitive(call, Kind.CONTROLLER)
        cls = self._impl(primitive, call)
        consts, lazies, _ = self._args(primitive, call, self.root)
        if lazies:
            raise run_error(f"profile '{name}' must be known before the run", call.span)
        robot = self.robot
        return lambda: cls(dict(consts), robot)

    def _args(self, primitive: Primitive, call: ir.Call, scope: Scope
              ) -> tuple[dict[str, Any], list[tuple[str, Callable[[], Any]]],
                         list[tuple[str, Callable[[], Any]]]]:
        """Every catalog parameter → a constant, a value read at start, or a profile."""
        given = _match_args(call, [p.name for p in primitive.params])
        consts: dict[str, Any] = {}
        lazies: list[tuple[str, Callable[[], Any]]] = []
        profiles: list[tuple[str, Callable[[], Any]]] = []
        for spec in primitive.params:
            expr = given.get(spec.name)
            if expr is None:
                consts[spec.name] = spec.default
                continue
            value = compile_expr(expr, scope)
            if spec.kind == "profile":
                if not value.const:
                    raise run_error(f"'{spec.name}' must name a profile", _span(expr))
                profiles.append((spec.name, self._controller(str(value.value), _span(expr))))
            elif value.const:
                consts[spec.name] = value.value
            else:
                lazies.append((spec.name, value.fn))
        return consts, lazies, profiles

    # ------------------------------------------------------------------ helpers
    def _primitive(self, call: ir.Call, kind: Kind) -> Primitive:
        primitive = self.catalog.get(call.func)
        if primitive is None or primitive.kind is not kind:
            raise run_error(f"'{call.func}' is not a known {kind.value}", call.span,
                            "see `etrobo-dsl primitives`")
        return primitive

    def _impl(self, primitive: Primitive, call: ir.Call) -> Any:
        cls = self.impls.table(primitive.kind).get(primitive.name)
        if cls is None:
            raise run_error(f"primitive '{primitive.name}' has no implementation", call.span,
                            "a user primitive needs an implementation in its entry point")
        return cls

    def _const(self, expr: ir.Expr, scope: Scope, what: str) -> Any:
        value = compile_expr(expr, scope)
        if not value.const:
            raise run_error(f"{what} must be known before the run", _span(expr))
        return value.value


def _match_args(call: ir.Call, names: list[str]) -> dict[str, ir.Expr]:
    """Named and positional arguments of ``call`` by parameter name."""
    out: dict[str, ir.Expr] = {}
    position = 0
    for a in call.args:
        if a.name is None:
            if position >= len(names):
                raise run_error(f"'{call.func}' takes {len(names)} argument(s)", a.span)
            out[names[position]] = a.value
            position += 1
        elif a.name in names:
            out[a.name] = a.value
        else:
            raise run_error(f"'{call.func}' has no argument '{a.name}'", a.span)
    return out


def _span(expr: ir.Expr) -> ir.Span | None:
    return getattr(expr, "span", None)


def _text(expr: ir.Expr | None) -> str:
    """A compact source-like rendering of an expression, for the event log."""
    if expr is None:
        return ""
    if isinstance(expr, ir.Number):
        v = f"{expr.value:g}"
        return f"{v} {expr.unit}" if expr.unit else v
    if isinstance(expr, ir.Name):
        return expr.id
    if isinstance(expr, ir.String):
        return repr(expr.value)
    if isinstance(expr, ir.Call):
        args = ", ".join((f"{a.name}=" if a.name else "") + _text(a.value) for a in expr.args)
        return f"{expr.func}({args})"
    if isinstance(expr, ir.Unary):
        return f"-{_text(expr.operand)}" if expr.op == "-" else f"not {_text(expr.operand)}"
    return f"{_text(expr.left)} {expr.op} {_text(expr.right)}"
