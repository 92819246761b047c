"""What a rule sees: the strategy IR plus the catalog, robot, courses, overrides and
requirements, with indexes built once so every rule stays linear in the file size."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from typing import TYPE_CHECKING, Iterable, Iterator, Mapping, Protocol, TypeVar

from etrobo_dsl.catalog import Catalog, Kind, ParamSpec, Primitive, RobotLimit, default_catalog
from etrobo_dsl.errors import EtroboError
from etrobo_dsl.ir import (ActionRef, Binary, Call, Expr, Machine, Name, Param, Profile, Section,
                           Span, State, Strategy, Transition, Unary)
from etrobo_dsl.locate import course_file_time_limit, is_path, strategy_course, strategy_robot
from etrobo_dsl.robot import RobotProfile, load_robot

if TYPE_CHECKING:
    from importlib.resources.abc import Traversable

    from etrobo_dsl.lint.flow import Flow
    from etrobo_dsl.lint.values import Analysis
    from etrobo_dsl.requirements import Requirements

#: the robot whose limits apply when a strategy names none (the seed's robot)
DEFAULT_ROBOT = "nxtrike"

#: bare words that are always valid enum values
BUILTIN_WORDS = frozenset({"true", "false", "sample"})


@dataclass(frozen=True)
class Signature:
    """Something a strategy can call: a catalog primitive or a machine (sub-machine)."""

    name: str
    kind: str  # "action" | "condition" | "controller" | "machine"
    params: tuple[ParamSpec, ...]
    primitive: Primitive | None = None
    machine: Machine | None = None

    def param(self, name: str) -> ParamSpec | None:
        for p in self.params:
            if p.name == name:
                return p
        return None


@dataclass(frozen=True)
class ActionSite:
    """An action use: a state's do/entry/exit, a transition effect or a section's do."""

    ref: ActionRef
    role: str  # "do" | "entry" | "exit" | "effect" | "section"
    machine: Machine | None = None
    state: State | None = None
    section: Section | None = None


@dataclass(frozen=True)
class CondSite:
    """A condition: a transition's event or guard, or a section's ``until``."""

    expr: Expr
    role: str  # "event" | "guard" | "until"
    machine: Machine | None = None
    state: State | None = None  # None for a machine-level transition or a section
    transition: Transition | None = None


class LintContext:
    """Everything the rules need, computed lazily and at most once."""

    def __init__(self, strategy: Strategy, *, catalog: Catalog | None = None,
                 overrides: Mapping[str, Expr] | None = None,
                 requirements: Requirements | None = None, source: str = "",
                 path: str = "", robot: str | None = None, course: str | None = None) -> None:
        self.strategy = strategy
        #: ``--robot``/``--course`` (a name or a path from the working directory)
        self.robot_override = robot
        self.course_override = course
        self.catalog = catalog if catalog is not None else default_catalog()
        self.overrides: Mapping[str, Expr] = dict(overrides or {})
        self.requirements = requirements
        self.source = source
        self.path = path

    # ------------------------------------------------------------------ indexes
    @cached_property
    def machines(self) -> dict[str, Machine]:
        """Machines by name; the first definition wins (duplicates are a finding)."""
        return _by_name(self.strategy.machines)

    @cached_property
    def profiles(self) -> dict[str, Profile]:
        return _by_name(self.strategy.profiles)

    @cached_property
    def params(self) -> dict[str, Param]:
        return _by_name(self.strategy.params)

    @cached_property
    def _states(self) -> dict[int, dict[str, State]]:
        return {id(m): _by_name(m.states) for m in self.strategy.machines}

    def states(self, machine: Machine) -> dict[str, State]:
        """States of ``machine`` by name (first definition wins)."""
        return self._states[id(machine)]

    def each_state(self) -> Iterator[tuple[Machine, State]]:
        """Every state with its machine, in file order."""
        for m in self.strategy.machines:
            for s in m.states:
                yield m, s

    @staticmethod
    def machine_params(machine: Machine | None) -> dict[str, Param]:
        return {p.name: p for p in machine.params} if machine is not None else {}

    @cached_property
    def action_sites(self) -> list[ActionSite]:
        sites: list[ActionSite] = []
        for item in self.strategy.plan:
            if isinstance(item, Section):
                sites.append(ActionSite(item.do, "section", section=item))
        for m in self.strategy.machines:
            for t in m.transitions:
                sites.extend(ActionSite(e, "effect", m) for e in t.effects)
            for s in m.states:
                sites.extend(ActionSite(e, "entry", m, s) for e in s.entry)
                if s.do is not None:
                    sites.append(ActionSite(s.do, "do", m, s))
                sites.extend(ActionSite(e, "exit", m, s) for e in s.exit)
                for t in s.transitions:
                    sites.extend(ActionSite(e, "effect", m, s) for e in t.effects)
        return sites

    @cached_property
    def cond_sites(self) -> list[CondSite]:
        sites: list[CondSite] = []
        for item in self.strategy.plan:
            if isinstance(item, Section) and item.until is not None:
                sites.append(CondSite(item.until, "until"))
        for m in self.strategy.machines:
            for t in m.transitions:
                sites.append(CondSite(t.event, "event", m, None, t))
                if t.guard is not None:
                    sites.append(CondSite(t.guard, "guard", m, None, t))
            for s in m.states:
                for t in s.transitions:
                    sites.append(CondSite(t.event, "event", m, s, t))
                    if t.guard is not None:
                        sites.append(CondSite(t.guard, "guard", m, s, t))
        return sites

    @cached_property
    def produced(self) -> dict[str, list[ActionSite]]:
        """Value name -> the action sites that bind it (``read_barcode() -> layout``)."""
        out: dict[str, list[ActionSite]] = {}
        for site in self.action_sites:
            if site.ref.bind:
                out.setdefault(site.ref.bind, []).append(site)
        return out

    # ------------------------------------------------------------------ resolution
    @cached_property
    def enum_words(self) -> frozenset[str]:
        words = set(BUILTIN_WORDS)
        for prim in self.catalog:
            for spec in prim.params:
                words.update(spec.choices)
        return frozenset(words)

    def signature(self, func: str) -> Signature | None:
        """The primitive or machine ``func`` names (a catalog primitive wins)."""
        cache = self._signatures
        if func not in cache:
            cache[func] = self._signature(func)
        return cache[func]

    @cached_property
    def _signatures(self) -> dict[str, Signature | None]:
        return {}

    def _signature(self, func: str) -> Signature | None:
        prim = self.catalog.get(func)
        if prim is not None:
            return Signature(prim.name, prim.kind.value, prim.params, primitive=prim)
        machine = self.machines.get(func)
        if machine is not None:
            return self._machine_signatures[machine.name]
        return None

    @cached_property
    def _machine_signatures(self) -> dict[str, Signature]:
        from etrobo_dsl.lint.types import param_spec_of

        return {name: Signature(name, "machine",
                                tuple(param_spec_of(self, p, m) for p in m.params), machine=m)
                for name, m in self.machines.items()}

    def names_in_scope(self, machine: Machine | None) -> list[str]:
        """Every name an expression may use here (for "did you mean")."""
        names = list(self.machine_params(machine)) + list(self.params) + list(self.produced)
        names += self.catalog.names(Kind.CONDITION)
        return names

    def call_candidates(self, role: str) -> list[str]:
        """Names a call in ``role`` may use (for "did you mean")."""
        if role == "condition":
            return self.catalog.names(Kind.CONDITION)
        if role == "controller":
            return self.catalog.names(Kind.CONTROLLER)
        if role == "run":
            return list(self.machines)
        return self.catalog.names(Kind.ACTION) + list(self.machines)

    # ------------------------------------------------------------------ source text
    @cached_property
    def lines(self) -> list[str]:
        return self.source.splitlines()

    def word_span(self, span: Span | None, word: str, *, last: bool = False) -> Span | None:
        """Where ``word`` is written inside ``span`` (for fixes); ``None`` if not found."""
        if span is None or not self.lines:
            return None
        if not word:
            return None
        # str.find, not a compiled pattern per word: many findings with distinct words
        # would recompile (and evict re's cache) once each
        found: Span | None = None
        for line_no in range(span.line, min(span.end_line, len(self.lines)) + 1):
            text = self.lines[line_no - 1]
            start = span.column - 1 if line_no == span.line else 0
            stop = max(start, span.end_column - 1 if line_no == span.end_line else len(text))
            at = text.find(word, start, stop)
            while at >= 0:
                end = at + len(word)
                if not (at > 0 and _word_char(text[at - 1])) and \
                        not (end < stop and _word_char(text[end])):
                    found = Span(span.file, line_no, at + 1, line_no, end + 1)
                    if not last:
                        return found
                at = text.find(word, at + 1, stop)
        return found

    # ------------------------------------------------------------------ robot, courses
    @cached_property
    def robot_name(self) -> str:
        """The robot as written (``--robot``, the strategy's ``robot``, or the default)."""
        return self.robot_override or self.strategy.robot or DEFAULT_ROBOT

    @cached_property
    def robot_ref(self) -> str:
        """What :func:`load_robot` is given: a shipped name or a resolved path."""
        return strategy_robot(self.strategy, self.path, self.robot_override, DEFAULT_ROBOT)

    @cached_property
    def robot_error(self) -> EtroboError | None:
        """Why the robot profile cannot be loaded (``None`` when it can)."""
        try:
            load_robot(self.robot_ref)
        except EtroboError as exc:
            return exc
        return None

    @cached_property
    def robot(self) -> RobotProfile | None:
        """The robot profile, or ``None`` if it cannot be loaded (a finding of its own)."""
        return None if self.robot_error is not None else load_robot(self.robot_ref)

    def bound(self, bound: float | RobotLimit | None) -> float | None:
        """A parameter bound in canonical units; robot limits come from the profile."""
        if bound is None or not isinstance(bound, RobotLimit):
            return None if bound is None else float(bound)
        limits = self._limits
        if bound.key not in limits:
            return None
        value = limits[bound.key]
        return -value if bound.negate else value

    @cached_property
    def _limits(self) -> dict[str, float]:
        return self.robot.limits if self.robot is not None else {}

    @cached_property
    def course_names(self) -> list[str]:
        return shipped_course_names()

    @cached_property
    def course_ref(self) -> str | None:
        """The course as loaded: ``--course``, or the strategy's own (a path resolved
        against the strategy file)."""
        return strategy_course(self.strategy, self.path, self.course_override)

    def course_time_limit(self) -> float | None:
        """``time_limit_s`` of the strategy's course file, if it has one."""
        ref = self.course_ref
        if ref and is_path(ref):
            return course_file_time_limit(ref)
        if not ref or ref not in self.course_names:
            return None
        return course_time_limit(ref)

    def release(self) -> None:
        """Drop what the rules computed. The typing pass and the flow refer back to this
        context; without this only the cyclic collector frees them (tens of thousands
        of objects for a big file, a pause of its own after every lint)."""
        analysis = self.__dict__.get("analysis")
        if analysis is not None:
            analysis.__dict__.pop("typer", None)  # the typing pass is its own typer
        for name, attr in vars(LintContext).items():
            if isinstance(attr, cached_property):
                self.__dict__.pop(name, None)

    # ------------------------------------------------------------------ analysis
    @cached_property
    def analysis(self) -> Analysis:
        """The shared typing pass (arguments, conditions, params, overrides)."""
        from etrobo_dsl.lint.values import Analysis

        return Analysis(self)

    @cached_property
    def flow(self) -> Flow:
        """State graphs, the machine call graph and the run's timeline."""
        from etrobo_dsl.lint.flow import Flow

        return Flow(self)

    def all_calls(self) -> Iterator[tuple[Call, str, Machine | None, str]]:
        """Every call that names a primitive or machine: (call, role, scope, site role)
        with role action/controller/run and site role do/entry/exit/effect/section."""
        for site in self.action_sites:
            yield site.ref.call, "action", site.machine, site.role
        for p in self.strategy.profiles:
            yield p.controller, "controller", None, "profile"
        for item in self.strategy.plan:
            if not isinstance(item, Section):
                yield item.machine, "run", None, "run"


    def all_exprs(self) -> Iterator[tuple[Expr, Machine | None]]:
        """Every top-level expression in the file with the machine it is in."""
        st = self.strategy
        if st.target is not None:
            yield st.target, None
        for p in st.params:
            yield from ((e, None) for e in (p.default, p.low, p.high) if e is not None)
        if st.calibration is not None:
            cal = st.calibration
            yield from ((e, None) for e in (cal.black, cal.white, cal.threshold))
        for call, _role, machine, _span in self.all_calls():
            yield call, machine
        for cond in self.cond_sites:
            yield cond.expr, cond.machine
        for item in st.plan:
            if item.budget is not None:
                yield item.budget, None
        for m in st.machines:
            for p in m.params:
                yield from ((e, None) for e in (p.default, p.low, p.high) if e is not None)
            for s in m.states:
                if s.timeout is not None:
                    yield s.timeout.after, m

    @cached_property
    def expr_nodes(self) -> list[tuple[Expr, Machine | None]]:
        """Every node of every expression of :meth:`all_exprs`, each expression depth
        first (as :func:`~etrobo_dsl.lint.util.walk_expr`), with its machine: walked
        once for all the rules that look at every node."""
        out: list[tuple[Expr, Machine | None]] = []
        append = out.append
        for expr, machine in self.all_exprs():
            if expr is None:
                continue
            stack: list[Expr] = [expr]
            pop, push = stack.pop, stack.append
            while stack:
                node = pop()
                append((node, machine))
                if isinstance(node, Binary):
                    push(node.right)
                    push(node.left)
                elif isinstance(node, Unary):
                    push(node.operand)
                elif isinstance(node, Call) and node.args:
                    stack.extend([a.value for a in reversed(node.args)])
        return out

    @cached_property
    def primitive_nodes(self) -> list[tuple[Expr, Primitive, Machine | None]]:
        """Each use of a catalog primitive in :attr:`expr_nodes`: a call of any
        primitive, or a bare name of a condition (``done``, ``sonar``)."""
        get = self.catalog.get
        out: list[tuple[Expr, Primitive, Machine | None]] = []
        for node, machine in self.expr_nodes:
            if isinstance(node, Call):
                prim = get(node.func)
            elif isinstance(node, Name):
                prim = get(node.id)
                if prim is not None and prim.kind is not Kind.CONDITION:
                    prim = None
            else:
                continue
            if prim is not None:
                out.append((node, prim, machine))
        return out


class _Named(Protocol):
    @property
    def name(self) -> str: ...


_N = TypeVar("_N", bound=_Named)


def _by_name(items: Iterable[_N]) -> dict[str, _N]:
    """Items by name; the first definition wins (a second one is duplicate-name's finding)."""
    out: dict[str, _N] = {}
    for item in items:
        out.setdefault(item.name, item)
    return out


def _courses_root() -> Traversable:
    return resources.files("etrobo_dsl") / "data" / "courses"


def shipped_course_names() -> list[str]:
    """Names of the course files shipped in ``etrobo_dsl/data/courses``."""
    try:
        return sorted(p.name.rsplit(".", 1)[0] for p in _courses_root().iterdir()
                      if p.name.endswith((".yaml", ".yml")))
    except OSError:
        return []


_TIME_LIMITS: dict[str, float | None] = {}


def course_time_limit(name: str) -> float | None:
    """The course file's top-level ``time_limit_s`` (cached; ``None`` if absent)."""
    if name not in _TIME_LIMITS:
        import yaml

        value: float | None = None
        for suffix in (".yaml", ".yml"):
            res = _courses_root() / f"{name}{suffix}"
            if res.is_file():
                try:
                    data = yaml.load(res.read_text(encoding="utf-8"),
                                     Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
                except (yaml.YAMLError, OSError):
                    data = None
                raw = data.get("time_limit_s") if isinstance(data, dict) else None
                if isinstance(raw, (int, float)) and not isinstance(raw, bool):
                    value = float(raw)
                break
        _TIME_LIMITS[name] = value
    return _TIME_LIMITS[name]


def _word_char(ch: str) -> bool:
    """What the old ``\\w`` boundary meant: letters, digits, underscore."""
    return ch.isalnum() or ch == "_"
