"""Property: any text, in either syntax, loads cleanly or yields located diagnostics.

Never an exception; every diagnostic's line lies within the file. When a mutated
file still loads cleanly, both writers must reproduce its IR exactly.
"""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from etrobo_dsl.diagnostics import has_errors
from etrobo_dsl.lang import LoadResult, load_text, to_etr, to_yaml
from etrobo_dsl.lang.writer_yaml import name_clashes

from .conftest import DATA

SEEDS = {s: (DATA / f"full.{s}").read_text(encoding="utf-8") for s in ("etr", "yaml")}
#: characters that matter to the grammars, so mutations reach deep into the parsers
ALPHABET = st.sampled_from(list("{}()[],:=-><!#\"'&*|%.\n\t ") + ["on", "yes", "state", "req", "mm",
                                                                  "->", "..", "!!python/object", "&a", "*a",
                                                                  "- ", ": ", "1e999", "not", "final"])
SETTINGS = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def check(result: LoadResult, text: str) -> None:
    lines = max(text.count("\n") + 1, len(text.splitlines()))
    for d in result.diagnostics:
        assert d.span is not None, d
        assert 1 <= d.span.line <= lines, (d, lines)
        assert d.span.column >= 1 and d.span.end_line >= d.span.line, d
        assert d.message and d.code.startswith("E0")
    if result.strategy is not None and not has_errors(result.diagnostics):
        s = result.strategy
        assert load_text(to_etr(s), "back.etr").strategy == s
        if not name_clashes(s):  # YAML keys cannot hold a name twice (to_yaml refuses)
            assert load_text(to_yaml(s), "back.yaml").strategy == s


@st.composite
def mutated(draw: st.DrawFn, syntax: str) -> str:
    text = SEEDS[syntax]
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(text)))
        j = draw(st.integers(i, min(len(text), i + 40)))
        kind = draw(st.sampled_from(["delete", "insert", "replace", "duplicate"]))
        piece = "".join(draw(st.lists(ALPHABET, max_size=4)))
        if kind == "delete":
            text = text[:i] + text[j:]
        elif kind == "insert":
            text = text[:i] + piece + text[i:]
        elif kind == "replace":
            text = text[:i] + piece + text[j:]
        else:
            text = text[:i] + text[i:j] + text[i:]
    return text


@SETTINGS
@given(st.text(max_size=300))
def test_random_text_as_etr(text: str) -> None:
    check(load_text(text, "r.etr"), text)


@SETTINGS
@given(st.text(max_size=300))
def test_random_text_as_yaml(text: str) -> None:
    check(load_text(text, "r.yaml"), text)


@SETTINGS
@given(mutated("etr"))
def test_mutated_etr(text: str) -> None:
    check(load_text(text, "m.etr"), text)


@SETTINGS
@given(mutated("yaml"))
def test_mutated_yaml(text: str) -> None:
    check(load_text(text, "m.yaml"), text)
