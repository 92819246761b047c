"""The typing pass: every argument, condition, param, override and timeout, checked once.

Arguments are checked against their catalog :class:`ParamSpec`; a declared param, a
``--set`` override and a calibration value are checked against a spec derived from
the declaration, through the very same :meth:`Analysis.check_value` — so an override
is validated exactly like the file's own default.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from etrobo_dsl.catalog import ParamSpec
from etrobo_dsl.ir import Call, Expr, Machine, Name, Number, Param, String
from etrobo_dsl.lint.types import Problem, Ty, Typer, expected_text, expr_text, name_span
from etrobo_dsl.lint.util import suggestion
from etrobo_dsl.units import Dim, format_quantity, from_canonical

if TYPE_CHECKING:
    from etrobo_dsl.lint.context import LintContext, Signature

TIMEOUT_SPEC = ParamSpec("timeout", Dim.TIME, min=0.0, doc="time in the state before leaving")
THRESHOLD_SPEC = ParamSpec("threshold", Dim.PERCENT, min=0.0, max=100.0)


class Analysis(Typer):
    """Runs the typing pass on construction; :meth:`problems` gives one rule's share."""

    def __init__(self, ctx: LintContext) -> None:
        self._all: list[Problem] = []
        super().__init__(ctx, self._all)
        self.typer: Typer = self
        ctx.__dict__["analysis"] = self  # param_spec_of() may ask for it while we run
        self._run()
        self._by_kind: dict[str, list[Problem]] = {}
        for p in self._all:
            self._by_kind.setdefault(p.kind, []).append(p)

    def problems(self, kind: str) -> list[Problem]:
        return self._by_kind.get(kind, [])

    def time_of(self, expr: Expr) -> float | None:
        """Seconds of a budget or the target, or ``None`` if it is no known time."""
        ty, value = self.times.get(id(expr), (None, None))
        if ty is None or ty.kind != "quantity" or ty.dim is not Dim.TIME:
            return None
        return value

    # ------------------------------------------------------------------ the pass
    def _run(self) -> None:
        ctx = self.ctx
        for p in ctx.strategy.params:
            self._check_param(p, None)
        for m in ctx.strategy.machines:
            for p in m.params:
                self._check_param(p, m)
        self._check_overrides()
        self._check_calibration()
        for call, role, machine, site_role in ctx.all_calls():
            self._check_call_site(call, role, machine, site_role)
        for site in ctx.action_sites:
            sig = ctx.signature(site.ref.call.func)
            if site.ref.bind and sig is not None and sig.primitive is not None \
                    and sig.primitive.produces is None:
                self.report("wrong-type", f"{sig.name}() produces no value to bind to "
                            f"'{site.ref.bind}'", site.ref.span,
                            "only actions that produce a value (read_barcode, plan_route) "
                            "take `-> name`")
        for cond in ctx.cond_sites:
            self.in_condition = True
            ty = self.infer(cond.expr, cond.machine)
            self.in_condition = False
            what = {"until": "`until`", "guard": "a guard"}.get(cond.role, "an `on` event")
            self.want_bool(ty, cond.expr, f"{what} must be a condition")
        self.times: dict[int, tuple[Ty, float | None]] = {}
        timed = [ctx.strategy.target] + [item.budget for item in ctx.strategy.plan]
        for expr in timed:
            if expr is not None:  # budgets and the target: E4xx rules read these
                self.times[id(expr)] = (self.infer(expr, None), self.const(expr, None))
        for m in ctx.strategy.machines:
            for s in m.states:
                if s.timeout is not None:
                    self.check_value(s.timeout.after, TIMEOUT_SPEC, m, "timeout")

    def _check_call_site(self, call: Call, role: str, machine: Machine | None,
                         site_role: str = "") -> None:
        sig = self.ctx.signature(call.func)
        want = _WANT[role]
        if sig is None or sig.kind not in want:
            kind = "plan-undefined-machine" if role == "run" else "unknown-primitive"
            noun = {"action": "action or machine", "controller": "controller",
                    "run": "machine"}[role]
            what = f"unknown {noun} '{call.func}'" if sig is None else \
                f"'{call.func}' is {_a(sig.kind)} {sig.kind}, not {_a(noun)} {noun}"
            span = name_span(call.span, call.func)
            hint, fixes = suggestion(call.func, self.ctx.call_candidates(role), span)
            self.report(kind, what, span, hint, fixes)
            return
        if sig.kind == "machine" and site_role in ("entry", "exit", "effect"):
            self.report("unknown-primitive", f"'{call.func}' is a machine; a machine can run "
                        f"only as a state's or section's `do`, not as {site_role} action",
                        name_span(call.span, call.func),
                        f"give it a state of its own: `state run_{call.func} "
                        f"{{ do {call.func}() on done -> NEXT }}`")
            return
        self.check_args(call, sig, machine)

    def _check_param(self, p: Param, owner: Machine | None) -> None:
        """A declaration's own default and range are checked like any value."""
        ty = self.infer(p.default, None)
        meant = self._range_dim(p)
        if meant is not None and ty.kind == "quantity" and not ty.bare and ty.dim is not meant:
            # the range says what the param is: blame the default alone, and type the param
            # as meant so that its uses are not reported again
            example = format_quantity(p.default.value, _unit_of(meant)) \
                if isinstance(p.default, Number) else f"a value in {_unit_of(meant)}"
            self.report("wrong-dimension", f"the default of '{p.name}' is {ty.describe()}, "
                        f"but its range is {Ty('quantity', meant).describe()}", p.default.span,
                        f"write the default in the range's unit, e.g. {example}, or fix the "
                        "range")
            self._param_ty[(id(owner), p.name)] = Ty("quantity", meant)
            return
        for bound in (p.low, p.high):
            if bound is not None and ty.kind == "quantity":
                self.check_value(bound, ParamSpec(p.name, ty.dim), None, f"range of '{p.name}'")
        if p.low is not None or p.high is not None:
            from etrobo_dsl.lint.types import param_spec_of

            spec = param_spec_of(self.ctx, p, owner)
            if owner is None and p.name in self.ctx.overrides:
                return  # the override replaces the default; it is checked instead
            self._range(p.default, spec, None, f"'{p.name}'")

    def _range_dim(self, p: Param) -> Dim | None:
        """The dimension both bounds of ``p``'s range agree on, if they have units."""
        bounds = [b for b in (p.low, p.high) if b is not None]
        if not bounds:
            return None
        silent = Typer(self.ctx, [])
        dims = {(t.dim, t.bare) for t in (silent.infer(b, None) for b in bounds)
                if t.kind == "quantity"}
        if len(dims) != 1:
            return None
        dim, bare = next(iter(dims))
        return None if bare or dim in (None, Dim.NUMBER) else dim

    def _check_overrides(self) -> None:
        from etrobo_dsl.lint.types import param_spec_of

        for name, expr in self.ctx.overrides.items():
            p = self.ctx.params.get(name)
            if p is None:
                hint, _fixes = suggestion(name, self.ctx.params, None, "params")
                self.report("unknown-override", f"--set {name}: the strategy has no param "
                            f"'{name}'", getattr(expr, "span", None),
                            hint or "the strategy declares no params")
                continue
            if self._override_refers_ahead(name, expr):
                continue
            self.check_value(expr, param_spec_of(self.ctx, p, None), None, f"--set {name}")

    def _override_refers_ahead(self, name: str, expr: Expr) -> bool:
        """An override may use the params declared before its own (the run binds them
        in file order), not its own param or a later one."""
        from etrobo_dsl.lint.util import names_in

        order = [p.name for p in self.ctx.strategy.params]
        for used in names_in(expr):
            if used.id in order and order.index(used.id) >= order.index(name):
                what = "the param it replaces" if used.id == name else f"a param declared after '{name}'"
                self.report("unknown-override", f"--set {name}: the value uses '{used.id}', {what}",
                            used.span, "give a value such as 20 mm; a --set value may use only the "
                            "params declared before its own")
                return True
        return False

    def _check_calibration(self) -> None:
        cal = self.ctx.strategy.calibration
        if cal is None:
            return
        for key, expr in (("black", cal.black), ("white", cal.white)):
            ok = (isinstance(expr, Name) and expr.id == "sample") or \
                (isinstance(expr, Number) and expr.unit is None)
            if not ok:
                self.report("wrong-type", f"calibration {key} must be `sample` or a raw light "
                            f"value (a plain number); got '{expr_text(expr)}'", expr.span,
                            f"{key} = sample")
        self.check_value(cal.threshold, THRESHOLD_SPEC, None, "calibration threshold")

    # ------------------------------------------------------------------ arguments
    def check_args(self, call: Call, sig: Signature | None, machine: Machine | None) -> None:
        if sig is None:
            return
        outer, self.in_condition = self.in_condition, False  # arguments are values
        try:
            self._check_args(call, sig, machine)
        finally:
            self.in_condition = outer

    def _check_args(self, call: Call, sig: Signature, machine: Machine | None) -> None:
        seen: set[str] = set()
        meant: set[str] = set()  # what misspelt argument names were meant to be
        for index, arg in enumerate(call.args):
            if arg.name is None:
                if index >= len(sig.params):
                    self.report("unknown-argument", f"{sig.name}() takes at most "
                                f"{len(sig.params)} argument(s); this is number {index + 1}",
                                arg.span)
                    continue
                spec = sig.params[index]
            else:
                found = sig.param(arg.name)
                if found is None:
                    names = [p.name for p in sig.params]
                    span = name_span(arg.span, arg.name)
                    hint, fixes = suggestion(arg.name, names, span, "arguments")
                    self.report("unknown-argument", f"{sig.name}() has no argument '{arg.name}'",
                                span, hint or f"{sig.name}() takes no arguments", fixes)
                    meant.update(f.replacement for f in fixes)
                    continue
                spec = found
            if spec.name in seen:
                self.report("unknown-argument", f"argument '{spec.name}' given twice", arg.span)
                continue
            seen.add(spec.name)
            self.check_value(arg.value, spec, machine, f"{sig.name}({spec.name}=...)")
        for spec in sig.params:
            if spec.required and spec.name not in seen and spec.name not in meant:
                unit = "" if spec.dim in (None, Dim.NUMBER) else f", {expected_text(spec.dim)}"
                self.report("missing-argument", f"{sig.name}() needs '{spec.name}'{unit}",
                            name_span(call.span, call.func), f"add {spec.name}=... ({spec.doc})"
                            if spec.doc else f"add {spec.name}=...")

    def check_value(self, expr: Expr, spec: ParamSpec, machine: Machine | None,
                    where: str) -> None:
        """Check one value against what ``spec`` expects; problems go to the sink."""
        kind = spec.kind
        if kind == "enum":
            self._enum(expr, spec, where)
        elif kind == "profile":
            self._profile(expr, where)
        elif kind == "value":
            self._value(expr, machine, where)
        elif kind == "string":
            if not isinstance(expr, String):
                self.report("wrong-type", f"{where} expects a string in quotes", expr.span)
        elif kind == "bool":
            self.want_bool(self.infer(expr, machine), expr, f"{where} expects true or false")
        elif kind == "quantity":
            self._quantity(expr, spec, machine, where)
        else:  # "any": a machine parameter with a non-quantity default
            self.infer(expr, machine)

    def _quantity(self, expr: Expr, spec: ParamSpec, machine: Machine | None, where: str) -> None:
        ty = self.infer(expr, machine)
        if ty.kind == "unknown":
            return
        want = spec.dim or Dim.NUMBER
        if ty.kind != "quantity":
            self.report("wrong-type", f"{where} expects {expected_text(want)}, got "
                        f"{ty.describe()}", expr.span)
            return
        if want is Dim.NUMBER:
            if ty.dim is not Dim.NUMBER:
                self.report("wrong-dimension", f"{where} expects a plain number, got "
                            f"{ty.describe()}", expr.span, "drop the unit")
                return
        elif ty.bare:
            sample = format_quantity(expr.value, _unit_of(want)) if isinstance(expr, Number) \
                else f"{expr_text(expr)} {_unit_of(want)}"
            self.report("missing-unit", f"{where} expects {expected_text(want)}; "
                        f"'{expr_text(expr)}' has no unit", expr.span,
                        f"write the unit you mean, e.g. {sample}")
            return
        elif ty.dim is not want:
            self.report("wrong-dimension", f"{where} expects {expected_text(want)}, got "
                        f"{ty.describe()}", expr.span)
            return
        self._range(expr, spec, machine, where)

    def _range(self, expr: Expr, spec: ParamSpec, machine: Machine | None, where: str) -> None:
        value = self.const(expr, machine)
        if value is None:
            return
        low, high = self.ctx.bound(spec.min), self.ctx.bound(spec.max)
        if (low is None or value >= low) and (high is None or value <= high):
            return
        unit = _unit_of(spec.dim or Dim.NUMBER)
        shown = format_quantity(from_canonical(value, unit or None), unit or None)
        lo = "" if low is None else format_quantity(low, unit or None)
        hi = "" if high is None else format_quantity(high, unit or None)
        limit = f"{lo} .. {hi}".strip() if low is not None and high is not None else \
            (f"at least {lo}" if low is not None else f"at most {hi}")
        robot = any(hasattr(b, "key") for b in (spec.min, spec.max))
        source = f" (robot {self.ctx.robot_name})" if robot else ""
        self.report("out-of-range", f"{where}: {shown} is out of range {limit}{source}",
                    expr.span, f"{spec.name}: {spec.doc}" if spec.doc else None)

    def _enum(self, expr: Expr, spec: ParamSpec, where: str) -> None:
        word = expr.id if isinstance(expr, Name) else None
        if word is not None and word not in spec.choices:
            found = self.declared(word, None)
            if found is not None and isinstance(found[0].default, Name):
                word = found[0].default.id  # a param holding an enum word
        if word in spec.choices:
            return
        choices = ", ".join(spec.choices)
        if word is None:
            self.report("wrong-type", f"{where} expects one of {choices}; got "
                        f"'{expr_text(expr)}'", expr.span)
            return
        hint, fixes = suggestion(word, spec.choices, expr.span)
        self.report("wrong-type", f"{where} expects one of {choices}; '{word}' is not one",
                    expr.span, hint or f"{spec.name}: {spec.doc or 'one of ' + choices}", fixes)

    def _profile(self, expr: Expr, where: str) -> None:
        if isinstance(expr, Name):
            if expr.id in self.ctx.profiles:
                return
            ty = self.resolve(expr.id, None)
            if ty is None:
                hint, fixes = suggestion(expr.id, self.ctx.profiles, expr.span)
                self.report("unknown-profile", f"unknown profile '{expr.id}'", expr.span,
                            hint or _declare_profile(self.ctx), fixes)
                return
            self.report("wrong-type", f"{where} expects a profile name, got {ty.describe()}",
                        expr.span, _declare_profile(self.ctx))
            return
        self.report("wrong-type", f"{where} expects a profile name, got '{expr_text(expr)}'",
                    expr.span, _declare_profile(self.ctx))

    def _value(self, expr: Expr, machine: Machine | None, where: str) -> None:
        if isinstance(expr, Name):
            if expr.id in self.ctx.produced:
                return
            found = self.declared(expr.id, machine)
            if found is not None and found[1] is not None:
                return  # a machine parameter passes a value through
            if self.resolve(expr.id, machine) is None:
                hint, fixes = suggestion(expr.id, self.ctx.produced, expr.span)
                self.report("value-never-produced", f"no action produces '{expr.id}'",
                            expr.span, hint or "bind it where it is made: "
                            "`read_barcode() -> layout`", fixes)
                return
        ty = self.infer(expr, machine)
        self.report("wrong-type", f"{where} expects a value produced by an action, got "
                    f"{ty.describe() if isinstance(ty, Ty) else expr_text(expr)}", expr.span,
                    "bind it where it is made: `read_barcode() -> layout`")


#: the kinds of signature a call in each role may name
_WANT = {"action": ("action", "machine"), "controller": ("controller",), "run": ("machine",)}


def _a(noun: str) -> str:
    return "an" if noun[:1] in "aeiou" else "a"


def _unit_of(dim: Dim) -> str:
    from etrobo_dsl.units import CANONICAL

    return CANONICAL[dim]


def _declare_profile(ctx: LintContext) -> str:
    if ctx.profiles:
        return "profiles: " + ", ".join(ctx.profiles)
    return "declare one: `profile curve = pid(kp=1.0)`"


__all__ = ["Analysis"]
