"""One scanner finds the ``# etrobo: ...`` comments of both the linter and the
robustness report (etrobo_dsl.lang.directives)."""

from __future__ import annotations

from etrobo_dsl.lang.narrow import find_explanations
from etrobo_dsl.lint.suppress import find_suppressions

SOURCE = """\
strategy s  # etrobo: ignore-file[W110]
param a = 10 mm  # etrobo: narrow[a] the crossbar is 15 mm
plan { run m() }  # etrobo: ignore[E303] # etrobo: ignore[W210, unused-param]
# etrobo: narrow[] no name
# a line about etrobo: nothing here
"""


def test_every_comment_on_every_line_with_its_place() -> None:
    found = [(s.line, s.column, s.codes, s.whole_file) for s in find_suppressions(SOURCE)]
    assert found == [(1, 13, ("W110",), True), (3, 19, ("E303",), False),
                     (3, 42, ("W210", "unused-param"), False)]
    explained, bad = find_explanations(SOURCE, "s.etr")
    assert [(e.line, e.names, e.reason) for e in explained] == [(2, ("a",), "the crossbar is 15 mm")]
    assert bad == ["s.etr:4: '# etrobo: narrow' without the literal's NAME (expected '# etrobo: narrow[NAME] REASON')"]


def test_a_source_without_the_mark_has_none() -> None:
    text = SOURCE.replace("etrobo:", "etrobo -")
    assert find_suppressions(text) == [] and find_explanations(text) == ([], [])
