"""Parse-tree callbacks: one method per grammar rule, each returning one IR node.

The parser runs these callbacks while it reduces (lark's internal transformer), so no
parse tree is built and nothing here recurses: deeply nested input cannot overflow
the Python stack. The grammar is built with ``keep_all_tokens``, so every method
sees its keyword and punctuation tokens and computes its own :class:`Span` from its
first and last child.

Helper rules (``reqs``, ``guard``, ``state_do`` ...) return an :class:`Item`; the
enclosing statement sorts its items by kind. Problems a grammar cannot express
(a setting given twice, a calibration key that does not exist) are collected in
``self.diagnostics`` instead of stopping the parse.
"""

from __future__ import annotations

from typing import Any

from etrobo_dsl import ir
from etrobo_dsl.diagnostics import Diagnostic, Fix
from etrobo_dsl.lang import fastnew
from etrobo_dsl.lang.codes import diag, did_you_mean
from etrobo_dsl.lang.items import ExprTooDeep, Item, unescape
from etrobo_dsl.lang.lexer import Tok
from etrobo_dsl.lang.limits import MAX_EXPR_DEPTH
from etrobo_dsl.units import number_message, number_problem

CALIBRATION_KEYS = ("black", "white", "threshold")

#: token classes: ours, plus lark's when a test runs lark's own parser
#: (registered by :func:`etrobo_dsl.lang.parser.lark_parser`; lark is not imported here)
TOKEN_CLASSES: set[type] = {Tok}


def is_token(x: Any) -> bool:
    return x.__class__ in TOKEN_CLASSES


def _recording(spans: list[ir.Span]) -> Any:
    """``fastnew.span`` that also appends each span it makes to ``spans``."""
    new, add = fastnew.span, spans.append

    def span(path: str, line: int, column: int, end_line: int, end_column: int) -> ir.Span:
        s = new(path, line, column, end_line, end_column)
        add(s)
        return s
    return span


class IRBuilder:
    """Callbacks for lark. Set :attr:`path` and the offsets before each parse."""

    def __init__(self) -> None:
        self.reset("<string>")

    def reset(self, path: str, line: int = 1, column: int = 1,
              spans: list[ir.Span] | None = None) -> None:
        """Before a parse of text that starts at ``line``/``column`` of ``path``;
        every :class:`~etrobo_dsl.ir.Span` the parse makes is appended to ``spans``."""
        self.path = path
        self._new_span = fastnew.span if spans is None else _recording(spans)
        self.line_offset = line - 1
        self.col_offset = column - 1
        self.diagnostics: list[Diagnostic] = []
        self._depth: dict[int, int] = {}
        self.statements = 0  # statement-level reductions; error recovery watches it

    # ------------------------------------------------------------------ spans
    def _pos(self, line: int, column: int) -> tuple[int, int]:
        if line == 1:
            return line + self.line_offset, column + self.col_offset
        return line + self.line_offset, column

    def span_at(self, line: int, column: int, end_line: int, end_column: int) -> ir.Span:
        a, b = self._pos(line, column)
        c, d = self._pos(end_line, end_column)
        return self._new_span(self.path, a, b, c, d)

    def tok_span(self, tok: Tok) -> ir.Span:
        line, col, end_line, end_col = tok.line or 1, tok.column or 1, tok.end_line or 1, tok.end_column or 1
        lo, co = self.line_offset, self.col_offset
        return self._new_span(self.path, line + lo, col + (co if line == 1 else 0),
                            end_line + lo, end_col + (co if end_line == 1 else 0))

    def _span(self, children: list[Any]) -> ir.Span:
        """From the start of the first child to the end of the last (tokens or nodes).

        Token positions are relative to the parsed text; node spans are already final.
        """
        lo, co = self.line_offset, self.col_offset
        line = col = end_line = end_col = 1
        for x in children:
            if x is None:
                continue
            if x.__class__ in TOKEN_CLASSES:
                line, col = x.line + lo, x.column + (co if x.line == 1 else 0)
            else:
                line, col = x.span.line, x.span.column
            break
        for i in range(len(children) - 1, -1, -1):
            x = children[i]
            if x is None:
                continue
            if x.__class__ in TOKEN_CLASSES:
                end_line, end_col = x.end_line + lo, x.end_column + (co if x.end_line == 1 else 0)
            else:
                end_line, end_col = x.span.end_line, x.span.end_column
            break
        return self._new_span(self.path, line, col, end_line, end_col)

    # ------------------------------------------------------------------ expressions
    def _nest(self, node: Any, span: ir.Span, *parts: Any) -> Any:
        pop = self._depth.pop
        depth = 1
        for p in parts:
            d = pop(id(p), 1)
            if d >= depth:
                depth = d + 1
        if depth > MAX_EXPR_DEPTH:
            raise ExprTooDeep(span)
        self._depth[id(node)] = depth
        return node

    def number(self, c: list[Any]) -> ir.Number:
        tok = c[0]
        value = float(tok.value)
        span = self._span(c)
        unit = c[1].value if c[1] is not None else None
        problem = number_problem(tok.value, value, unit)
        if problem is not None:
            self.diagnostics.append(diag("E001", number_message(tok.value, unit, problem), span,
                                         "write it with another unit or a value nearer 1"))
            value = 0.0
        return fastnew.number(value, unit, span)

    def unit(self, c: list[Any]) -> Tok:
        return c[0]

    def name(self, c: list[Any]) -> ir.Name:
        return fastnew.name(c[0].value, self.tok_span(c[0]))

    def string(self, c: list[Any]) -> ir.String:
        return fastnew.string(unescape(c[0].value), self.tok_span(c[0]))

    def atom(self, c: list[Any]) -> Any:  # "(" expr ")"
        return self._nest(c[1], self._span(c), c[1])

    def neg(self, c: list[Any]) -> ir.Expr:
        operand, span = c[1], self._span(c)
        if isinstance(operand, ir.Number):  # -30 % is the literal -30 %, as in YAML
            return self._nest(ir.Number(-operand.value, operand.unit, span), span, operand)
        return self._nest(ir.Unary("-", operand, span), span, operand)

    def not_op(self, c: list[Any]) -> ir.Unary:
        span = self._span(c)
        return self._nest(ir.Unary("not", c[1], span), span, c[1])

    def compare(self, c: list[Any]) -> ir.Binary:
        span = self._span(c)
        return self._nest(fastnew.binary(c[1].value, c[0], c[2], span), span, c[0], c[2])

    def _fold(self, c: list[Any]) -> ir.Binary:
        left = c[0]
        for i in range(1, len(c), 2):
            right = c[i + 1]
            span = self._span([left, right])
            left = self._nest(fastnew.binary(str(c[i].value), left, right, span), span, left, right)
        return left

    or_expr = and_expr = sum = term = _fold

    def call(self, c: list[Any]) -> ir.Call:
        args = tuple(x for x in c[2:] if isinstance(x, ir.Arg))
        span = self._span(c)
        return self._nest(fastnew.call(c[0].value, args, span), span, *(a.value for a in args))

    # an argument leaves its value's depth in self._depth for the enclosing call
    def named_arg(self, c: list[Any]) -> ir.Arg:
        return fastnew.arg(c[0].value, c[2], self._span(c))

    def positional_arg(self, c: list[Any]) -> ir.Arg:
        return fastnew.arg(None, c[0], self._span(c))

    def expr_start(self, c: list[Any]) -> ir.Expr:
        return c[0]

    def action_start(self, c: list[Any]) -> ir.ActionRef:
        return c[0]

    def items_start(self, c: list[Any]) -> list[Any]:
        """Top-level statements, not yet a strategy (:mod:`etrobo_dsl.lang.incremental`
        hands them all to :meth:`start`)."""
        return c

    # ------------------------------------------------------------------ small pieces
    def action_ref(self, c: list[Any]) -> ir.ActionRef:
        head = c[0]
        call = head if isinstance(head, ir.Call) else fastnew.call(head.value, (), self.tok_span(head))
        bind = c[1].value if c[1] is not None else None
        return fastnew.action_ref(call, bind, self._span(c))

    def bind(self, c: list[Any]) -> Item:
        return Item("bind", c[1].value, self._span(c))

    def reqs(self, c: list[Any]) -> Item:
        ids = tuple(t.value for t in c if is_token(t) and t.type == "REQ_ID")
        return Item("req", ids, self._span(c))

    def guard(self, c: list[Any]) -> Item:
        return Item("guard", c[1], self._span(c))

    def effects(self, c: list[Any]) -> Item:
        return Item("effects", tuple(x for x in c if isinstance(x, ir.ActionRef)), self._span(c))

    def _keyword_item(kind: str) -> Any:  # type: ignore[misc]
        def method(self: "IRBuilder", c: list[Any]) -> Item:
            self.statements += 1
            return Item(kind, c[1], self._span(c))
        method.__name__ = kind
        return method

    def _ref_item(kind: str) -> Any:  # type: ignore[misc]
        """``robot``/``course``: a name or a quoted path, as the text it stands for."""
        def method(self: "IRBuilder", c: list[Any]) -> Item:
            self.statements += 1
            tok = c[1]
            if tok.type == "STRING":
                tok = Tok(tok.type, unescape(tok.value), tok.line, tok.column, tok.end_column)
            return Item(kind, tok, self._span(c))
        method.__name__ = kind
        return method

    strategy_decl = _keyword_item("strategy")
    robot_decl = _ref_item("robot")
    course_decl = _ref_item("course")
    target_decl = _keyword_item("target")
    initial = _keyword_item("initial")
    section_do = state_do = _keyword_item("do")
    section_until = _keyword_item("until")
    section_budget = run_budget = _keyword_item("budget")
    del _keyword_item, _ref_item

    def section_goal(self, c: list[Any]) -> Item:
        self.statements += 1
        return Item("goal", True, self._span(c))

    run_goal = section_goal

    def state_entry(self, c: list[Any]) -> Item:
        self.statements += 1
        return Item("entry", tuple(x for x in c if isinstance(x, ir.ActionRef)), self._span(c))

    def state_exit(self, c: list[Any]) -> Item:
        self.statements += 1
        return Item("exit", tuple(x for x in c if isinstance(x, ir.ActionRef)), self._span(c))

    def param_range(self, c: list[Any]) -> Item:
        return Item("range", (c[1], c[3]), self._span(c))

    def calib_entry(self, c: list[Any]) -> Item:
        self.statements += 1
        return Item("entry", (c[0].value, c[2], self.tok_span(c[0])), self._span(c))

    # ------------------------------------------------------------------ declarations
    def _reqs_of(self, c: list[Any]) -> tuple[str, ...]:
        out: list[str] = []
        for x in c:
            if isinstance(x, Item) and x.kind == "req":
                out.extend(x.value)
        return tuple(out)

    def _single(self, items: list[Item], kind: str, where: str) -> Item | None:
        """The one item of ``kind``; a second one is reported (E011)."""
        found = [i for i in items if i.kind == kind]
        for extra in found[1:]:
            self.diagnostics.append(diag(
                "E011", f"{where} has a second '{kind}' (the first is on line {found[0].span.line})",
                extra.span, f"keep one '{kind}' statement"))
        return found[0] if found else None

    def param_decl(self, c: list[Any]) -> ir.Param:
        self.statements += 1
        rng = next((x.value for x in c if isinstance(x, Item) and x.kind == "range"), (None, None))
        doc = next((unescape(x.value) for x in c[4:] if is_token(x) and x.type == "STRING"), None)
        return ir.Param(c[1].value, c[3], rng[0], rng[1], doc, self._reqs_of(c), self._span(c))

    def machine_param(self, c: list[Any]) -> ir.Param:
        return ir.Param(c[0].value, c[2], span=self._span(c))

    def machine_params(self, c: list[Any]) -> Item:
        return Item("params", tuple(x for x in c if isinstance(x, ir.Param)), self._span(c))

    def calibration(self, c: list[Any]) -> ir.Calibration:
        self.statements += 1
        span = self._span(c)
        entries: dict[str, ir.Expr] = {}
        first_line: dict[str, int] = {}
        guessed: set[str] = set()  # settings read from a misspelling of them (E005)
        for item in c:
            if not (isinstance(item, Item) and item.kind == "entry"):
                continue
            key, value, key_span = item.value
            if key not in CALIBRATION_KEYS:
                close = did_you_mean(key, CALIBRATION_KEYS)
                hint = f"did you mean '{close}'?" if close else "calibration sets black, white and threshold"
                fixes = (Fix(key_span, close),) if close and key_span is not None else ()
                self.diagnostics.append(diag("E005", f"calibration has no setting '{key}'",
                                             key_span, hint, fixes))
                if close and close not in entries:  # surely meant: not reported missing too
                    entries[close], first_line[close] = value, item.span.line
                    guessed.add(close)
            elif key in entries and key not in guessed:
                self.diagnostics.append(diag(
                    "E011", f"calibration sets '{key}' twice (first on line {first_line[key]})",
                    item.span, f"keep one '{key} = ...'"))
            else:
                entries[key], first_line[key] = value, item.span.line
                guessed.discard(key)
        missing = [k for k in CALIBRATION_KEYS if k not in entries]
        if missing:
            self.diagnostics.append(diag(
                "E009", f"calibration does not set {', '.join(missing)}", span,
                "write e.g. 'black = sample', 'white = sample', 'threshold = 50 %'"))
        placeholder = ir.Name("sample", span)
        return ir.Calibration(entries.get("black", placeholder), entries.get("white", placeholder),
                              entries.get("threshold", ir.Number(50.0, "%", span)),
                              self._reqs_of(c), span)

    def profile_decl(self, c: list[Any]) -> ir.Profile:
        self.statements += 1
        return ir.Profile(c[1].value, c[3], self._reqs_of(c), self._span(c))

    def section(self, c: list[Any]) -> ir.Section:
        self.statements += 1
        span = self._span(c)
        items = [x for x in c if isinstance(x, Item)]
        where = f"section '{c[1].value}'"
        do, until = self._single(items, "do", where), self._single(items, "until", where)
        budget = self._single(items, "budget", where)
        goal = self._single(items, "goal", where)
        if do is None:
            self.diagnostics.append(diag("E009", f"{where} has no 'do' action", span,
                                         "add e.g. 'do line_trace(edge=left, profile=straight)'"))
        action = do.value if do else ir.ActionRef(ir.Call("stop", (), span), None, span)
        return ir.Section(c[1].value, action, until.value if until else None,
                          budget.value if budget else None, self._reqs_of(c), span,
                          goal=goal is not None)

    def run_item(self, c: list[Any]) -> ir.RunMachine:
        self.statements += 1
        head = c[1]
        machine = head if isinstance(head, ir.Call) else fastnew.call(head.value, (), self.tok_span(head))
        name = c[3].value if is_token(c[3]) else None
        budget = next((x.value for x in c if isinstance(x, Item) and x.kind == "budget"), None)
        goal = any(isinstance(x, Item) and x.kind == "goal" for x in c)
        return ir.RunMachine(machine, name, budget, self._reqs_of(c), self._span(c), goal=goal)

    def plan(self, c: list[Any]) -> Item:
        self.statements += 1
        items = tuple(x for x in c if isinstance(x, (ir.Section, ir.RunMachine)))
        return Item("plan", items, self._span(c))

    # ------------------------------------------------------------------ machines
    def transition(self, c: list[Any]) -> ir.Transition:
        self.statements += 1
        items = {x.kind: x.value for x in c if isinstance(x, Item) and x.kind != "req"}
        target = next(t for t in c[2:] if is_token(t) and t.type == "NAME")
        return ir.Transition(c[1], target.value, items.get("guard"), items.get("effects", ()),
                             self._reqs_of(c), self._span(c))

    def timeout(self, c: list[Any]) -> Item:
        self.statements += 1
        span = self._span(c)
        return Item("timeout", ir.Timeout(c[1], c[3].value, span), span)

    def state(self, c: list[Any]) -> ir.State:
        self.statements += 1
        items = [x for x in c if isinstance(x, Item)]
        where = f"state '{c[1].value}'"
        do = self._single(items, "do", where)
        timeout = self._single(items, "timeout", where)
        entry = tuple(a for i in items if i.kind == "entry" for a in i.value)
        exit_ = tuple(a for i in items if i.kind == "exit" for a in i.value)
        transitions = tuple(x for x in c if isinstance(x, ir.Transition))
        return ir.State(c[1].value, do.value if do else None, entry, exit_, transitions,
                        timeout.value if timeout else None, False, self._reqs_of(c), self._span(c))

    def final_state(self, c: list[Any]) -> ir.State:
        self.statements += 1
        return ir.State(c[1].value, final=True, reqs=self._reqs_of(c), span=self._span(c))

    def machine(self, c: list[Any]) -> ir.Machine:
        self.statements += 1
        items = [x for x in c if isinstance(x, Item)]
        initial = self._single(items, "initial", f"machine '{c[1].value}'")
        params = next((x.value for x in items if x.kind == "params"), ())
        return ir.Machine(
            c[1].value, initial.value.value if initial else None,
            tuple(x for x in c if isinstance(x, ir.State)),
            tuple(x for x in c if isinstance(x, ir.Transition)),
            params, self._reqs_of(c), self.tok_span(initial.value) if initial else None,
            self._span(c))

    # ------------------------------------------------------------------ the file
    def start(self, c: list[Any]) -> ir.Strategy:
        items = [x for x in c if isinstance(x, Item)]
        where = "the strategy"
        header = {k: self._single(items, k, where) for k in ("robot", "course", "target")}
        plan = self._single(items, "plan", where)
        calibs = [x for x in c if isinstance(x, ir.Calibration)]
        for extra in calibs[1:]:
            self.diagnostics.append(diag(
                "E011", f"a second 'calibration' block (the first is on line {calibs[0].span.line})",  # type: ignore[union-attr]
                extra.span, "merge the two blocks into one"))
        robot, course, target = header["robot"], header["course"], header["target"]
        return ir.Strategy(
            c[0].value.value,
            robot.value.value if robot else None,
            course.value.value if course else None,
            target.value if target else None,
            tuple(x for x in c if isinstance(x, ir.Param)),
            calibs[0] if calibs else None,
            tuple(x for x in c if isinstance(x, ir.Profile)),
            plan.value if plan else (),
            tuple(x for x in c if isinstance(x, ir.Machine)),
            self._reqs_of(c),
            self._span(c),
        )
