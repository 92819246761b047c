"""The server's incremental loading gives the findings a whole `lint` gives, edit by edit."""

from __future__ import annotations

from pathlib import Path

from etrobo_dsl.lint import lint_text
from etrobo_dsl.lsp.analysis import analyse

ROOT = Path(__file__).resolve().parents[2]


def test_each_version_gets_the_whole_lint_findings(tmp_path: Path) -> None:
    path = str(tmp_path / "r_course.etr")
    text = (ROOT / "strategies" / "r_course.etr").read_text(encoding="utf-8")
    steps = [
        text.replace("on done -> climb", "on done -> clmb", 1),  # inside one machine
        # across machines: a state target and a parameter in two of them
        text.replace("on done -> climb", "on done -> clmb", 1)
            .replace("do circle_turn(angle=-120 deg", "do circle_turn(angle=-120 mm", 1),
        "# a line added on top moves every statement\n" + text,
        text.replace("state square {", "state square ", 1),  # does not parse
        text.replace("state square {", "state squar {", 1),  # mended, another finding
        text.replace("# etrobo: ignore[W211]", "# etrobo: ignore[W212]", 1),  # a suppression
        text,
    ]
    a = analyse(path, text)
    assert a.diagnostics == lint_text(text, path).diagnostics == ()
    for k, new in enumerate(steps):
        a = analyse(path, new, a)
        want = lint_text(new, path)
        assert a.diagnostics == want.diagnostics, k
        assert a.strategy == want.strategy, k
        assert bool(a.diagnostics) == (k not in (2, 6)), k  # the edits were seen
    assert a.loader.reparsed == 1  # only the statement whose comment changed back
