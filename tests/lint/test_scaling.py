"""Lint work grows linearly with the file, and the size limit is enforced at its edge.

Not timed (the machine is shared): the tests count the work that used to grow as
findings x names, and lint a file of exactly the limit. Timings are in
benchmarks/bench_lint_size.py.
"""

from __future__ import annotations

import difflib
from pathlib import Path
from typing import Iterable

import pytest

from etrobo_dsl.lang.limits import MAX_INPUT_BYTES
from etrobo_dsl.lint import lint_file, lint_text
from etrobo_dsl.lint.util import MAX_LISTED, SUGGEST_BUDGET, suggestion


def _wrong_targets(states: int) -> str:
    """One machine of ``states`` states, each naming a target that does not exist."""
    lines = ["strategy big", "plan { run m() }", "machine m {", "  initial s0"]
    lines += [f"  state s{i} {{ do turn(angle=55 deg, speed=40 %) on done -> s{i + 1}x }}"
              for i in range(states)]
    lines += ["  final finish", "}"]
    return "\n".join(lines) + "\n"


def _count_comparisons(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    seen = [0]
    real = difflib.get_close_matches

    def counting(word: str, pool: list[str], n: int = 3, cutoff: float = 0.6) -> list[str]:
        seen[0] += len(pool)
        return real(word, pool, n=n, cutoff=cutoff)

    monkeypatch.setattr(difflib, "get_close_matches", counting)  # util calls it as difflib.*
    return seen


@pytest.mark.parametrize("states", [100, 400])
def test_did_you_mean_work_is_bounded_per_file(monkeypatch: pytest.MonkeyPatch,
                                               states: int) -> None:
    seen = _count_comparisons(monkeypatch)
    report = lint_text(_wrong_targets(states), "big.etr")
    e104 = [d for d in report.diagnostics if d.code == "E104"]
    assert len(e104) == states  # every wrong name is still reported
    assert e104[0].hint == "did you mean 's1'?"  # and the first ones keep their hints
    # unbounded, this is states x states comparisons (160,000 at 400 states)
    assert 0 < seen[0] <= SUGGEST_BUDGET


def test_the_budget_is_per_file(monkeypatch: pytest.MonkeyPatch) -> None:
    big = lint_text(_wrong_targets(400), "big.etr")
    hints = [d.hint or "" for d in big.diagnostics if d.code == "E104"]
    assert not hints[-1].startswith("did you mean")  # spent: the listing fallback
    assert hints[-1].startswith("states: s0, s1,") and hints[-1].endswith("more)")
    small = lint_text(_wrong_targets(3), "small.etr")  # s1x, s2x and s3x (no s3)
    assert [d.hint for d in small.diagnostics if d.code == "E104"][:2] == [
        "did you mean 's1'?", "did you mean 's2'?"]


def test_a_listing_hint_is_capped() -> None:
    names: Iterable[str] = [f"state_{i}" for i in range(100)]
    hint, fixes = suggestion("zzz", names, None, "states")
    assert hint is not None and fixes == ()
    assert hint.count(",") == MAX_LISTED - 1 and hint.endswith(f"({100 - MAX_LISTED} more)")


def _padded(size: int) -> str:
    """A clean strategy padded with comment lines to exactly ``size`` characters."""
    head = ("strategy padded\nplan { run m() }\nmachine m {\n  initial a\n"
            "  state a { do turn(angle=55 deg, speed=40 %) on done -> finish }\n"
            "  final finish\n}\n")
    line = "# " + "x" * 77 + "\n"
    body = line * ((size - len(head)) // len(line))
    tail = size - len(head) - len(body)
    return head + body + ("#" * (tail - 1) + "\n" if tail else "")


def test_a_file_at_the_limit_lints_and_one_byte_more_is_refused(tmp_path: Path) -> None:
    at = tmp_path / "at.etr"
    at.write_text(_padded(MAX_INPUT_BYTES), encoding="utf-8")
    assert at.stat().st_size == MAX_INPUT_BYTES
    assert lint_file(str(at)).diagnostics == ()
    over = tmp_path / "over.etr"
    over.write_text(_padded(MAX_INPUT_BYTES + 1), encoding="utf-8")
    found = lint_file(str(over)).diagnostics
    assert [d.code for d in found] == ["E008"]
    assert f"{MAX_INPUT_BYTES:,} bytes" in found[0].message
