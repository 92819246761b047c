"""Both syntaxes give one IR; converting there and back keeps it; fmt is idempotent."""

from __future__ import annotations

import pytest

from etrobo_dsl.lang import format_source, load_text, to_etr, to_yaml
from etrobo_dsl.lang.writer_yaml import scalar

from .conftest import DATA


def test_yaml_and_etr_forms_give_equal_ir(full_etr, full_yaml) -> None:  # type: ignore[no-untyped-def]
    assert full_etr.diagnostics == () and full_yaml.diagnostics == ()
    assert full_etr.strategy == full_yaml.strategy
    assert full_etr.strategy.span != full_yaml.strategy.span  # spans differ, IR is equal


def test_etr_to_yaml_to_etr(full_etr) -> None:  # type: ignore[no-untyped-def]
    yaml_text = to_yaml(full_etr.strategy)
    via_yaml = load_text(yaml_text, "x.yaml")
    assert via_yaml.diagnostics == ()
    assert via_yaml.strategy == full_etr.strategy
    back = load_text(to_etr(via_yaml.strategy), "x.etr")
    assert back.diagnostics == () and back.strategy == full_etr.strategy


def test_yaml_to_etr_to_yaml(full_yaml) -> None:  # type: ignore[no-untyped-def]
    etr_text = to_etr(full_yaml.strategy)
    via_etr = load_text(etr_text, "x.etr")
    assert via_etr.diagnostics == () and via_etr.strategy == full_yaml.strategy
    again = to_yaml(via_etr.strategy)
    assert again == to_yaml(full_yaml.strategy)  # canonical YAML is stable
    assert load_text(again, "x.yaml").strategy == full_yaml.strategy


def test_canonical_forms_are_fixed_points(full_etr) -> None:  # type: ignore[no-untyped-def]
    etr_text = to_etr(full_etr.strategy)
    assert to_etr(load_text(etr_text, "a.etr").strategy) == etr_text
    yaml_text = to_yaml(full_etr.strategy)
    assert to_yaml(load_text(yaml_text, "a.yaml").strategy) == yaml_text


@pytest.mark.parametrize("text", ["on", "yes", "No", "null", "~", "", " x", "a: b", "a #b", '"q"', "-x",
                                  "[a]", "{a}", "*a", "&a", "!a", "%a", "@a", "`a", "x\ny", "15 mm", "é", "\x7f"])
def test_yaml_scalars_read_back_as_written(text: str) -> None:
    loaded = load_text(f"strategy: t\nparams:\n  p:\n    value: 1\n    doc: {scalar(text)}\n", "s.yaml")
    assert loaded.diagnostics == ()
    assert loaded.strategy.param("p").doc == text


def test_names_that_yaml_would_misread_round_trip() -> None:
    r = load_text("strategy t\nmachine on {\n initial yes\n state yes { on done -> no }\n final no\n}\n", "a.etr")
    assert r.diagnostics == ()
    back = load_text(to_yaml(r.strategy), "a.yaml")
    assert back.diagnostics == () and back.strategy == r.strategy


# --------------------------------------------------------------------------- fmt
COMMENTED = """\
# header comment
strategy   demo   # the name
robot nxtrike
req REQ02        # strategy reqs

# params
param a = 15mm   # trailing
param b=3

machine m {
  # before initial
  initial s    # the first state
  state s { do line_trace(edge=left) on done -> f }   # one line
  state t {
    do stop()
    # before the timeout
    timeout 2 s -> f
    # last in the block
  }
  final f
}
# the end
"""


def test_fmt_keeps_every_comment_and_is_idempotent() -> None:
    once = format_source(COMMENTED, "c.etr")
    comments = [line.split("#", 1)[1] for line in COMMENTED.splitlines() if "#" in line]
    for c in comments:
        assert c.strip() in once, c
    assert format_source(once, "c.etr") == once
    assert load_text(once, "c.etr").strategy == load_text(COMMENTED, "c.etr").strategy


def test_fmt_puts_comments_next_to_their_statements() -> None:
    once = format_source(COMMENTED, "c.etr").splitlines()
    assert once[0] == "# header comment"
    assert once[1] == "strategy demo  # the name"
    assert "param a = 15 mm  # trailing" in once
    assert once[once.index("  initial s  # the first state") - 1] == "  # before initial"
    assert once[once.index("    timeout 2 s -> f") - 1] == "    # before the timeout"
    assert once[once.index("    # last in the block") + 1] == "  }"
    assert once[-1] == "# the end"
    assert once[once.index("  }  # one line") - 1] == "    on done -> f"


def test_fmt_of_the_fixture_is_idempotent_and_keeps_comments(full_etr) -> None:  # type: ignore[no-untyped-def]
    text = (DATA / "full.etr").read_text(encoding="utf-8")
    once = format_source(text, "full.etr")
    assert format_source(once, "full.etr") == once
    assert once.count("#") == text.count("#")
    assert load_text(once, "full.etr").strategy == full_etr.strategy


def test_fmt_does_not_mistake_a_hash_in_a_string() -> None:
    text = 'strategy t\nparam a = 1 "see #3"   # real\n'
    assert format_source(text, "t.etr") == 'strategy t\n\nparam a = 1 "see #3"  # real\n'


def test_yaml_refuses_a_name_given_twice() -> None:
    from etrobo_dsl.errors import StrategyError

    s = load_text("strategy t\nparam a = 1\nparam a = 2\n", "d.etr").strategy
    with pytest.raises(StrategyError, match="two of the params are named 'a'"):
        to_yaml(s)
    s = load_text("strategy t\nmachine m { final x final x }\n", "d.etr").strategy
    with pytest.raises(StrategyError, match="'x' is the name of two of the states of machine 'm'"):
        to_yaml(s)
