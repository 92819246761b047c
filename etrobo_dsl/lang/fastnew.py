"""Fast constructors for the hottest IR classes (spans and expression nodes).

The IR's frozen dataclasses set each field through ``object.__setattr__`` in their
generated ``__init__``; that costs about a microsecond per object, and a 2,000-state
strategy builds over 100,000 of them while loading (most of them :class:`Span`).
For a ``slots=True`` class the slot descriptors set a field directly, which is about
twice as fast. The objects made here are exactly the ones ``Cls(...)`` makes: same
class, same field values, so same equality and hash (``tests/lang/test_fastnew.py``).

Only positional, all-fields calls: ``span(path, line, col, end_line, end_col)``.
"""

from __future__ import annotations

from dataclasses import fields
from typing import Any, Callable

from etrobo_dsl import ir


def _maker(cls: type) -> Callable[..., Any]:
    """A function taking every field of ``cls`` positionally, in field order."""
    names = [f.name for f in fields(cls)]
    setters = [cls.__dict__[n].__set__ for n in names]  # slot member descriptors
    new = object.__new__
    if len(setters) == 2:
        s0, s1 = setters

        def make2(a: Any, b: Any) -> Any:
            o = new(cls)
            s0(o, a)
            s1(o, b)
            return o
        return make2
    if len(setters) == 3:
        s0, s1, s2 = setters

        def make3(a: Any, b: Any, c: Any) -> Any:
            o = new(cls)
            s0(o, a)
            s1(o, b)
            s2(o, c)
            return o
        return make3
    if len(setters) == 4:
        s0, s1, s2, s3 = setters

        def make4(a: Any, b: Any, c: Any, d: Any) -> Any:
            o = new(cls)
            s0(o, a)
            s1(o, b)
            s2(o, c)
            s3(o, d)
            return o
        return make4
    if len(setters) == 5:
        s0, s1, s2, s3, s4 = setters

        def make5(a: Any, b: Any, c: Any, d: Any, e: Any) -> Any:
            o = new(cls)
            s0(o, a)
            s1(o, b)
            s2(o, c)
            s3(o, d)
            s4(o, e)
            return o
        return make5
    return cls  # other sizes: the ordinary constructor


span: Callable[[str, int, int, int, int], ir.Span] = _maker(ir.Span)
name: Callable[[str, Any], ir.Name] = _maker(ir.Name)
number: Callable[[float, Any, Any], ir.Number] = _maker(ir.Number)
string: Callable[[str, Any], ir.String] = _maker(ir.String)
arg: Callable[[Any, Any, Any], ir.Arg] = _maker(ir.Arg)
call: Callable[[str, tuple, Any], ir.Call] = _maker(ir.Call)
binary: Callable[[str, Any, Any, Any], ir.Binary] = _maker(ir.Binary)
unary: Callable[[str, Any, Any], ir.Unary] = _maker(ir.Unary)
action_ref: Callable[[Any, Any, Any], ir.ActionRef] = _maker(ir.ActionRef)
