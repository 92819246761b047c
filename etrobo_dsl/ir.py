"""The typed, immutable intermediate representation (IR) of a strategy.

Both syntaxes (YAML and ``.etr`` text) load into these frozen dataclasses. Every node
carries a :class:`Span`; spans are excluded from equality and hashing, so the YAML and
text forms of one strategy give *equal* IR.

Conventions (stated once, used everywhere):

* Lengths in the IR keep the unit the user wrote (``Number(15, "mm")``); the binder
  converts to canonical units (:mod:`etrobo_dsl.units`).
* Steering angle: positive = right. Motor power: positive = forward, in % (-100..100).
* Ordered collections are tuples, in file order.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union


@dataclass(frozen=True, slots=True)
class Span:
    """A source range. Lines and columns are 1-based; ``end_column`` is exclusive."""

    file: str
    line: int
    column: int
    end_line: int
    end_column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


def _span() -> Span | None:
    return field(default=None, compare=False, hash=False, repr=False)


# --------------------------------------------------------------------------- expressions


@dataclass(frozen=True, slots=True)
class Number:
    """A numeric literal with an optional unit symbol (``15 mm``, ``0.6``, ``-30 %``)."""

    value: float
    unit: str | None = None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Name:
    """An identifier: a param, a produced value, a detector, or an enum word (``left``)."""

    id: str
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class String:
    value: str
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Arg:
    """A call argument. ``name`` is ``None`` for a positional argument."""

    name: str | None
    value: Expr
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Call:
    """``func(arg, name=value, ...)``: an action, a condition or a controller."""

    func: str
    args: tuple[Arg, ...] = ()
    span: Span | None = _span()

    def arg(self, name: str) -> Arg | None:
        for a in self.args:
            if a.name == name:
                return a
        return None


@dataclass(frozen=True, slots=True)
class Unary:
    """``-x`` (op ``"-"``) or ``not x`` (op ``"not"``)."""

    op: str
    operand: Expr
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Binary:
    """``+ - * /``, comparisons ``< <= > >= == !=``, and logic ``and or``."""

    op: str
    left: Expr
    right: Expr
    span: Span | None = _span()


Expr = Union[Number, Name, String, Call, Unary, Binary]

COMPARISONS = ("<", "<=", ">", ">=", "==", "!=")
ARITHMETIC = ("+", "-", "*", "/")
LOGIC = ("and", "or")


# --------------------------------------------------------------------------- declarations


@dataclass(frozen=True, slots=True)
class Param:
    """``param back_up = 15 mm range 0 mm .. 30 mm "doc" req REQ01-11``."""

    name: str
    default: Expr
    low: Expr | None = None
    high: Expr | None = None
    doc: str | None = None
    reqs: tuple[str, ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Calibration:
    """How black/white are obtained and where the threshold sits (REQ03-01..04).

    ``black``/``white`` are ``Name("sample")`` (sample on the device/simulator) or a
    raw light value (``Number``). ``threshold`` is a percentage of the normalised
    white-black span (0 % = black, 100 % = white).
    """

    black: Expr
    white: Expr
    threshold: Expr
    reqs: tuple[str, ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Profile:
    """A named controller: ``profile curve = advanced_pid(kp=..., max=80 %, ...)``."""

    name: str
    controller: Call
    reqs: tuple[str, ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class ActionRef:
    """An action use: ``read_barcode() -> layout`` binds the produced value to a name."""

    call: Call
    bind: str | None = None
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Transition:
    """``on EVENT [if GUARD] -> TARGET [/ effect, effect]``.

    ``event`` and ``guard`` are condition expressions. The guard is checked only when
    the event holds. Effects are instantaneous actions run after the source's exit and
    before the target's entry.
    """

    event: Expr
    target: str
    guard: Expr | None = None
    effects: tuple[ActionRef, ...] = ()
    reqs: tuple[str, ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Timeout:
    """``timeout 8 s -> recover``: leave the state after that long in it."""

    after: Expr
    target: str
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class State:
    """A state. A final state has ``final=True`` and nothing else.

    ``do`` is an action, or a call to another machine (a sub-machine: the state's
    ``done`` event fires when that machine reaches a final state).
    """

    name: str
    do: ActionRef | None = None
    entry: tuple[ActionRef, ...] = ()
    exit: tuple[ActionRef, ...] = ()
    transitions: tuple[Transition, ...] = ()
    timeout: Timeout | None = None
    final: bool = False
    reqs: tuple[str, ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True, slots=True)
class Machine:
    """A state machine. ``transitions`` are machine-level: checked first, in any state."""

    name: str
    initial: str | None
    states: tuple[State, ...] = ()
    transitions: tuple[Transition, ...] = ()
    params: tuple[Param, ...] = ()
    reqs: tuple[str, ...] = ()
    initial_span: Span | None = _span()
    span: Span | None = _span()

    def state(self, name: str) -> State | None:
        for s in self.states:
            if s.name == name:
                return s
        return None


# --------------------------------------------------------------------------- the plan


@dataclass(frozen=True, slots=True)
class Section:
    """``section NAME { do ACTION; until CONDITION; budget 20 s; req ... }``.

    A budget is a REQ02-style checkpoint: the time from the end of the previous
    budgeted plan item (or the start) to the end of this one.
    """

    name: str
    do: ActionRef
    until: Expr | None
    budget: Expr | None = None
    reqs: tuple[str, ...] = ()
    span: Span | None = _span()
    #: this item passes the goal gate: REQ02's ``target`` counts the budgets up to here
    goal: bool = False


@dataclass(frozen=True, slots=True)
class RunMachine:
    """``run figure_l(back=20 mm) as figure_l_run budget 30 s req ...`` in the plan."""

    machine: Call
    name: str | None = None
    budget: Expr | None = None
    reqs: tuple[str, ...] = ()
    span: Span | None = _span()
    #: this item passes the goal gate (see :class:`Section`)
    goal: bool = False

    @property
    def label(self) -> str:
        return self.name or self.machine.func


PlanItem = Union[Section, RunMachine]


@dataclass(frozen=True, slots=True)
class Strategy:
    name: str
    robot: str | None = None
    course: str | None = None
    target: Expr | None = None
    params: tuple[Param, ...] = ()
    calibration: Calibration | None = None
    profiles: tuple[Profile, ...] = ()
    plan: tuple[PlanItem, ...] = ()
    machines: tuple[Machine, ...] = ()
    reqs: tuple[str, ...] = ()
    span: Span | None = _span()

    def machine(self, name: str) -> Machine | None:
        for m in self.machines:
            if m.name == name:
                return m
        return None

    def profile(self, name: str) -> Profile | None:
        for p in self.profiles:
            if p.name == name:
                return p
        return None

    def param(self, name: str) -> Param | None:
        for p in self.params:
            if p.name == name:
                return p
        return None


Node = Union[Strategy, Param, Calibration, Profile, Section, RunMachine, Machine, State,
             Transition, Timeout, ActionRef, Arg, Number, Name, String, Call, Unary, Binary]
