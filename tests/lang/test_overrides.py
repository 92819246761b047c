"""``--set name=value`` items."""

from __future__ import annotations

import pytest

from etrobo_dsl.ir import Name, Number, Unary
from etrobo_dsl.lang import parse_overrides


@pytest.mark.parametrize("item, name, value", [
    ("back_up=20mm", "back_up", Number(20, "mm")),
    ("back_up = 20 mm", "back_up", Number(20, "mm")),
    ("gain=0.8", "gain", Number(0.8)),
    ("edge=left", "edge", Name("left")),
    ("swing=-back", "swing", Unary("-", Name("back"))),
])
def test_good_items(item: str, name: str, value: object) -> None:
    values, diags = parse_overrides([item])
    assert diags == () and values == {name: value}


@pytest.mark.parametrize("item, word", [
    ("back_up", "expected NAME=VALUE"),
    ("=3", "expected NAME=VALUE"),
    ("a=", "no value"),
    ("a=3 km", "'km' is not a unit"),
    ("a=(3", "expected"),
])
def test_bad_items_are_e010_with_the_item_shown(item: str, word: str) -> None:
    values, diags = parse_overrides(["ok=1", item])
    assert values.get("ok") == Number(1)
    assert [d.code for d in diags] == ["E010"] and diags[0].name == "bad-override"
    assert word in diags[0].message and repr(item) in diags[0].message
    assert diags[0].span.line == 2  # the second item


def test_value_span_points_into_the_item() -> None:
    values, _ = parse_overrides(["back_up=20mm"])
    span = values["back_up"].span
    assert (span.file, span.line, span.column, span.end_column) == ("--set", 1, 9, 13)


def test_a_name_set_twice_is_reported() -> None:
    _, diags = parse_overrides(["a=1", "a=2"])
    assert [d.code for d in diags] == ["E010"] and "twice" in diags[0].message
