"""The fast constructors make exactly the objects the dataclass constructors make."""

from __future__ import annotations

import dataclasses

import pytest

from etrobo_dsl import ir
from etrobo_dsl.lang import fastnew

SP = ir.Span("f.etr", 3, 4, 3, 9)
CASES = [
    (fastnew.span, ir.Span, ("f.etr", 3, 4, 5, 6)),
    (fastnew.name, ir.Name, ("left", SP)),
    (fastnew.number, ir.Number, (15.0, "mm", SP)),
    (fastnew.string, ir.String, ("hi", SP)),
    (fastnew.arg, ir.Arg, ("edge", ir.Name("left"), SP)),
    (fastnew.call, ir.Call, ("stop", (), SP)),
    (fastnew.binary, ir.Binary, (">=", ir.Name("distance"), ir.Number(1.0, "mm"), SP)),
    (fastnew.unary, ir.Unary, ("not", ir.Name("done"), SP)),
    (fastnew.action_ref, ir.ActionRef, (ir.Call("read_barcode"), "layout", SP)),
]


@pytest.mark.parametrize("make,cls,args", CASES, ids=lambda v: getattr(v, "__name__", ""))
def test_same_object_as_the_constructor(make, cls, args) -> None:  # type: ignore[no-untyped-def]
    fast, slow = make(*args), cls(*args)
    assert type(fast) is cls
    assert fast == slow and hash(fast) == hash(slow)
    names = [f.name for f in dataclasses.fields(cls)]
    assert [getattr(fast, n) for n in names] == [getattr(slow, n) for n in names]
    assert repr(fast) == repr(slow)
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(fast, names[0], None)
