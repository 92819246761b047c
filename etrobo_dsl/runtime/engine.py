"""The state-machine engine: runs one bound machine, tick by tick.

Per tick (:meth:`MachineRunner.step`): refresh the state's detector slots (the
machine-level ones included) → check the machine-level transitions, then the
state's, in file order, then the timeout; the first that holds (and whose guard
holds) fires → step the active action (that of the new state if one fired). At most
one transition fires per machine per tick.

Firing: the source state's action is stopped (``stop`` exactly once, also when the
action had not finished), its exit actions run, the transition's effects run, then the
target is entered: its detectors reset, its entry actions run, its ``do`` action (or
sub-machine) starts. Entering a final state finishes the machine (``done``).

A :class:`MachineRunner` has the shape of an action (``start``/``step``/``stop``/
``done``), which is what makes sub-machines work: a state whose ``do`` names a
machine runs that machine's runner as its action.
"""

from __future__ import annotations

from typing import Any, Callable, Protocol

from etrobo_dsl.ir import Span
from etrobo_dsl.mechanisms.base import Tick
from etrobo_dsl.runtime.evaluate import Slot, ValueStore
from etrobo_dsl.runtime.events import EventLog


class Running(Protocol):
    """The action shape the engine drives: a mechanism :class:`~etrobo_dsl.mechanisms.base.Action`
    (or a user primitive's, which need not subclass it) or a :class:`MachineRunner`."""

    done: bool

    def start(self, tick: Tick) -> None: ...

    def step(self, tick: Tick) -> None: ...

    def stop(self, tick: Tick) -> None: ...


def _nothing(tick: Tick) -> None:
    return None


class RunContext:
    """What every part of one run shares: the tick, the event log, produced values."""

    def __init__(self, tick: Tick, log: EventLog, values: ValueStore) -> None:
        self.tick = tick
        self.log = log
        self.values = values


class ActionSpec:
    """A bound action use. ``make()`` gives a fresh instance each time the state (or
    section) is entered, with its arguments evaluated then (produced values are only
    known during the run)."""

    __slots__ = ("name", "span", "bind", "make")

    def __init__(self, name: str, span: Span | None, bind: str | None,
                 make: Callable[[], Running]) -> None:
        self.name = name
        self.span = span
        self.bind = bind
        self.make = make


def store_result(spec: ActionSpec, action: Running, ctx: RunContext) -> None:
    """Keep the value an action produced under its ``-> name``."""
    if spec.bind is not None:
        result = getattr(action, "result", None)
        if result is not None:
            ctx.values[spec.bind] = result
            ctx.log.add(ctx.tick.t_s, "produce", spec.bind, f"{spec.name} -> {result!r}", spec.span)


def run_instant(spec: ActionSpec, ctx: RunContext) -> None:
    """Run an entry/exit/effect action within the tick: start, one step, stop."""
    tick = ctx.tick
    action = spec.make()
    action.start(tick)
    if not action.done:
        action.step(tick)
    detail = "" if action.done else "(not complete after one tick)"
    action.stop(tick)
    ctx.log.add(tick.t_s, "action", spec.name, detail, spec.span)
    store_result(spec, action, ctx)


class TransitionNode:
    """A bound transition; ``target`` is resolved once all states exist."""

    __slots__ = ("cond", "guard", "target_name", "target", "effects", "span", "kind", "text")

    def __init__(self, cond: Callable[[], Any], guard: Callable[[], Any] | None, target_name: str,
                 effects: tuple[ActionSpec, ...], span: Span | None, kind: str, text: str) -> None:
        self.cond = cond
        self.guard = guard
        self.target_name = target_name
        self.target: StateNode | None = None
        self.effects = effects
        self.span = span
        self.kind = kind  # "machine" (machine-level), "state" or "timeout"
        self.text = text  # the event as written, for the log


class StateNode:
    """A bound state. ``checks`` = machine-level transitions, the state's own, timeout."""

    __slots__ = ("name", "label", "span", "final", "entry", "exit", "do", "slots", "checks")

    def __init__(self, name: str, label: str, span: Span | None, final: bool) -> None:
        self.name = name
        self.label = label
        self.span = span
        self.final = final
        self.entry: tuple[ActionSpec, ...] = ()
        self.exit: tuple[ActionSpec, ...] = ()
        self.do: ActionSpec | None = None
        self.slots: tuple[Slot, ...] = ()
        self.checks: tuple[TransitionNode, ...] = ()


class MachineRunner:
    """One instance of a machine (one per use site: a plan `run`, a sub-machine state)."""

    def __init__(self, name: str, label: str, span: Span | None, ctx: RunContext) -> None:
        self.name = name
        self.label = label
        self.span = span
        self.ctx = ctx
        self.states: dict[str, StateNode] = {}
        self.initial: StateNode | None = None
        self.current: StateNode | None = None
        self.action: Running | None = None
        self.entered_s = 0.0
        self.done = False
        self.result: Any = None  # the action shape; a machine produces no value
        self._idle()

    # ------------------------------------------------------------------ action shape
    def start(self, tick: Tick) -> None:
        self.done = False
        self.ctx.log.add(tick.t_s, "machine_start", self.label, "", self.span)
        if self.initial is None:  # the linter refuses this; never reached from a file
            self.done = True
            return
        self._enter(self.initial, tick)

    def step(self, tick: Tick) -> None:
        # the active state's slots, checks and action step are cached at entry
        for s in self._slots:
            s.v = s.update(tick)
        for tr in self._checks:
            if tr.cond() and (tr.guard is None or tr.guard()):
                self._fire(tr, tick)
                break
        self._action_step(tick)

    def stop(self, tick: Tick) -> None:
        """Cut the machine short (its parent left the state running it)."""
        state = self.current
        if state is not None and not state.final:
            self._exit(state, tick, "interrupted")
        self.current = None
        self._idle()

    def _idle(self) -> None:
        self._slots: tuple[Slot, ...] = ()
        self._checks: tuple[TransitionNode, ...] = ()
        self._action_step: Callable[[Tick], None] = _nothing

    # ------------------------------------------------------------------ internals
    def action_done(self) -> bool:
        """The ``done`` condition: the active action completed (no action: at once)."""
        action = self.action
        return action is None or bool(action.done)

    def _fire(self, tr: TransitionNode, tick: Tick) -> None:
        source = self.current
        target = tr.target
        assert source is not None and target is not None  # internal invariant
        log = self.ctx.log
        log.add(tick.t_s, "timeout" if tr.kind == "timeout" else "transition",
                f"{source.label} -> {target.name}", tr.text, tr.span)
        self._exit(source, tick, "")
        for effect in tr.effects:
            run_instant(effect, self.ctx)
        self._enter(target, tick)

    def _exit(self, state: StateNode, tick: Tick, why: str) -> None:
        action, self.action = self.action, None
        if action is not None:
            action.stop(tick)
            if state.do is not None:
                store_result(state.do, action, self.ctx)
        for spec in state.exit:
            run_instant(spec, self.ctx)
        self.ctx.log.add(tick.t_s, "state_exit", state.label, why, state.span)

    def _enter(self, state: StateNode, tick: Tick) -> None:
        ctx = self.ctx
        self.current = state
        self._idle()
        self.entered_s = tick.t_s
        ctx.log.label = state.label
        ctx.log.where = state.span
        ctx.log.add(tick.t_s, "state_enter", state.label, "final" if state.final else "", state.span)
        for s in state.slots:
            s.detector.reset(tick)
        for spec in state.entry:
            run_instant(spec, ctx)
        if state.final:
            self.done = True
            ctx.log.add(tick.t_s, "machine_done", self.label, state.name, state.span)
            return
        if state.do is not None:
            action = state.do.make()
            self.action = action
            action.start(tick)
            self._action_step = action.step
        self._slots = state.slots
        self._checks = state.checks
