"""The expression grammar (shared by both syntaxes): precedence, units, calls, spans."""

from __future__ import annotations

import pytest

from etrobo_dsl.ir import Arg, Binary, Call, Name, Number, String, Unary
from etrobo_dsl.lang import LangSyntaxError, parse_expr
from etrobo_dsl.lang.writer_etr import expr as expr_text

CASES = [
    ("15 mm", Number(15, "mm")),
    ("15mm", Number(15, "mm")),
    ("0.8", Number(0.8)),
    ("2e3 ms", Number(2000, "ms")),
    ("-30 %", Number(-30, "%")),
    ("- 30 %", Number(-30, "%")),
    ("120 mm/s", Number(120, "mm/s")),
    ("1.5rad/s", Number(1.5, "rad/s")),
    ("3 m/s", Number(3, "m/s")),
    ("90 deg/s", Number(90, "deg/s")),
    ("t_junction", Name("t_junction")),
    ('"a \\"b\\""', String('a "b"')),
    ("-back_up", Unary("-", Name("back_up"))),
    ("wheel_stall(for=200 ms)", Call("wheel_stall", (Arg("for", Number(200, "ms")),))),
    ("f(exit=1, until=2, state=3, on=4)", Call("f", tuple(Arg(n, Number(v)) for n, v in
                                                        (("exit", 1), ("until", 2), ("state", 3), ("on", 4))))),
    ("pid(0.6, ki=0)", Call("pid", (Arg(None, Number(0.6)), Arg("ki", Number(0))))),
    ("f()", Call("f")),
    ("f(a,)", Call("f", (Arg(None, Name("a")),))),
    ("distance >= 300 mm", Binary(">=", Name("distance"), Number(300, "mm"))),
    ("a or b and c", Binary("or", Name("a"), Binary("and", Name("b"), Name("c")))),
    ("(a or b) and c", Binary("and", Binary("or", Name("a"), Name("b")), Name("c"))),
    ("not a and b", Binary("and", Unary("not", Name("a")), Name("b"))),
    ("not a > 3", Unary("not", Binary(">", Name("a"), Number(3)))),
    ("a - b - c", Binary("-", Binary("-", Name("a"), Name("b")), Name("c"))),
    ("a - (b - c)", Binary("-", Name("a"), Binary("-", Name("b"), Name("c")))),
    ("a + b * c", Binary("+", Name("a"), Binary("*", Name("b"), Name("c")))),
    ("a / 2 s", Binary("/", Name("a"), Number(2, "s"))),
    ("a / s", Binary("/", Name("a"), Name("s"))),
    ("x != 1 or y == 2", Binary("or", Binary("!=", Name("x"), Number(1)), Binary("==", Name("y"), Number(2)))),
    ("a < b", Binary("<", Name("a"), Name("b"))),
    ("a <= -b", Binary("<=", Name("a"), Unary("-", Name("b")))),
    ("a - -3", Binary("-", Name("a"), Number(-3))),
    ("sonar < 30 cm and not line_lost", Binary("and", Binary("<", Name("sonar"), Number(30, "cm")),
                                               Unary("not", Name("line_lost")))),
    ("x # a comment", Name("x")),
]


@pytest.mark.parametrize("text, expected", CASES, ids=[c[0] for c in CASES])
def test_expression_parses_to(text: str, expected: object) -> None:
    assert parse_expr(text) == expected


@pytest.mark.parametrize("text, _", CASES, ids=[c[0] for c in CASES])
def test_expression_text_reads_back_equal(text: str, _: object) -> None:
    node = parse_expr(text)
    assert parse_expr(expr_text(node)) == node


def test_writer_parenthesises_by_precedence() -> None:
    tree = Binary("*", Binary("+", Name("a"), Name("b")), Unary("not", Binary("or", Name("c"), Name("d"))))
    assert expr_text(tree) == "(a + b) * (not (c or d))"
    assert parse_expr(expr_text(tree)) == tree


BAD = [
    ("a < b < c", "expected"),
    ("15 km", "'km' is not a unit"),
    ("f(a b)", "found 'b'"),
    ("(a", "expected"),
    ("a ==", "expected an expression"),
    ("a = 3", "expected"),
    ("'x'", "unexpected character"),
    ('"open', "unexpected character"),
    ("", "expected an expression"),
    ("3 @ 4", "unexpected character '@'"),
]


@pytest.mark.parametrize("text, message", BAD, ids=[b[0] or "empty" for b in BAD])
def test_bad_expression_raises_with_diagnostic(text: str, message: str) -> None:
    with pytest.raises(LangSyntaxError) as info:
        parse_expr(text)
    d = info.value.diagnostic
    assert d.code == "E001" and d.name == "syntax-error"
    assert message in d.message
    assert d.span is not None and d.span.line == 1 and 1 <= d.span.column <= len(text) + 1


def test_spans_are_offset_to_the_given_position() -> None:
    node = parse_expr("a >= 30 cm", path="f.yaml", line=7, column=11)
    assert isinstance(node, Binary)
    assert (node.span.file, node.span.line, node.span.column, node.span.end_column) == ("f.yaml", 7, 11, 21)
    assert (node.right.span.column, node.right.span.end_column) == (16, 21)


def test_unknown_unit_points_at_the_unit() -> None:
    with pytest.raises(LangSyntaxError) as info:
        parse_expr("sonar < 30 xm", line=3, column=9)
    span = info.value.diagnostic.span
    assert (span.line, span.column, span.end_column) == (3, 20, 22)
    assert "units are mm" in (info.value.diagnostic.hint or "")


def test_keyword_like_names_work_as_names() -> None:
    assert parse_expr("until + exit") == Binary("+", Name("until"), Name("exit"))
