"""Property: whatever the document holds, every editor feature answers without an
exception, at every position. The same generators as the loader's property tests
(random text, and the full example strategies of both syntaxes mutated)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from etrobo_dsl.lsp import analysis as an
from tests.lang.test_property import SEEDS, mutated

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def exercise(text: str, syntax: str) -> None:
    path = f"fuzz.{syntax}"
    good = an.analyse(path, SEEDS[syntax])
    a = an.analyse(path, text, good)  # the stale index of the good version stays usable
    lines = text.split("\n")
    an.outline(a)
    for line_no in range(1, min(len(lines), 40) + 1):
        line = lines[line_no - 1]
        for col in sorted({1, len(line) // 2 + 1, len(line) + 1}):
            an.hover(a, line_no, col)
            an.complete(a, line_no, col)
            if a.index is not None:
                occ = a.index.at(line_no, col)
                if occ is not None:
                    a.index.references(occ)
                    a.index.definition(occ)
    an.complete(a, len(lines) + 5, 1)  # beyond the end
    an.hover(a, 0, 0)


@SETTINGS
@given(st.text(max_size=300), st.sampled_from(["etr", "yaml"]))
def test_random_text(text: str, syntax: str) -> None:
    exercise(text, syntax)


@SETTINGS
@given(st.data(), st.sampled_from(["etr", "yaml"]))
def test_mutated_strategies(data: st.DataObject, syntax: str) -> None:
    exercise(data.draw(mutated(syntax)), syntax)


@pytest.mark.parametrize("name", ["r_course.etr", "r_course.yaml"])
def test_the_seed_strategies_at_every_position(name: str) -> None:
    text = (Path(__file__).resolve().parents[2] / "strategies" / name).read_text()
    a = an.analyse(name, text)
    assert a.index is not None and not a.diagnostics
    for line_no, line in enumerate(text.split("\n"), 1):
        for col in range(1, len(line) + 2):
            an.hover(a, line_no, col)
            occ = a.index.at(line_no, col)
            if occ is not None:
                assert a.index.references(occ)
