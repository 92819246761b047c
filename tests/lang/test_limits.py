"""Hostile input ends in a clear diagnostic, fast, never in an exception."""

from __future__ import annotations

import gc
import math
import time

import pytest

from etrobo_dsl.lang import load_file, load_text

BILLION_LAUGHS = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join(['*' + chr(97 + i)] * 10)}]\n" for i in range(8))


def test_alias_bomb_is_refused() -> None:
    r = load_text("strategy: t\n" + BILLION_LAUGHS, "bomb.yaml")
    assert [d.code for d in r.diagnostics] == ["E008"] and r.strategy is None
    assert "expands to more than" in r.diagnostics[0].message


def test_harmless_aliases_work() -> None:
    r = load_text("strategy: t\nrobot: &r nxtrike\ncourse: *r\n", "a.yaml")
    assert r.diagnostics == () and r.strategy.course == "nxtrike"


def test_recursive_alias_is_refused() -> None:
    r = load_text("strategy: t\nplan: &p [*p]\n", "r.yaml")
    assert [d.code for d in r.diagnostics] == ["E002"]


@pytest.mark.parametrize("text", ["[" * 200_000, "{a: " * 100_000, "- " * 200_000 + "x",
                                  "strategy: t\nplan:" + "\n" + "".join("  " * i + "- \n" for i in range(300))])
def test_deep_yaml_nesting_is_refused(text: str) -> None:
    r = load_text(text, "deep.yaml")
    assert [d.code for d in r.diagnostics] == ["E008"]
    assert "nested more than" in r.diagnostics[0].message


@pytest.mark.parametrize("text", ["strategy t\ntarget " + "(" * 100_000 + "1" + ")" * 100_000,
                                  "strategy t\ntarget " + "-" * 100_000 + "x",
                                  "strategy t\ntarget " + "f(" * 50_000 + ")" * 50_000])
def test_deep_expression_nesting_is_refused(text: str) -> None:
    r = load_text(text, "deep.etr")
    assert [d.code for d in r.diagnostics] == ["E008"]


def test_deep_expression_in_yaml_is_refused() -> None:
    r = load_text("strategy: t\ntarget: " + "(" * 5000 + "1" + ")" * 5000 + "\n", "deep.yaml")
    assert [d.code for d in r.diagnostics] == ["E008"]


@pytest.mark.parametrize("suffix", [".etr", ".yaml"])
def test_ten_megabyte_file_is_refused_before_parsing(tmp_path, suffix: str) -> None:  # type: ignore[no-untyped-def]
    f = tmp_path / f"big{suffix}"
    f.write_text("# padding\n" * 1_048_576)  # 10 MiB
    r = load_file(f)
    assert [d.code for d in r.diagnostics] == ["E008"] and r.strategy is None
    assert "MB" in r.diagnostics[0].message


def test_ten_megabyte_text_is_refused() -> None:
    r = load_text("x" * 10_000_000, "big.etr")
    assert [d.code for d in r.diagnostics] == ["E008"]


def test_not_utf8_is_a_diagnostic(tmp_path) -> None:  # type: ignore[no-untyped-def]
    f = tmp_path / "latin.etr"
    f.write_bytes(b"strategy t\nparam a = 1 \"caf\xe9\"\n")
    r = load_file(f)
    assert [d.code for d in r.diagnostics] == ["E001"]
    assert (r.diagnostics[0].span.line, r.diagnostics[0].span.column) == (2, 17)


def test_many_syntax_errors_are_capped() -> None:
    r = load_text("strategy t\n" + "state x {}\n" * 200, "many.etr")
    assert 1 <= len(r.diagnostics) <= 20


def test_a_device_behind_a_strategy_name_is_refused_by_name(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from etrobo_dsl.errors import UsageError

    link = tmp_path / "zero.etr"
    link.symlink_to("/dev/zero")
    with pytest.raises(UsageError, match="zero.etr: it is a character device, not a regular file"):
        load_file(link)  # never read: /dev/zero would be endless, a FIFO would hang


def test_a_long_flat_chain_says_what_the_limit_is() -> None:
    r = load_text("strategy t\ntarget " + " + ".join(["1 s"] * 101), "flat.etr")
    assert [d.code for d in r.diagnostics] == ["E008"]
    message = r.diagnostics[0].message
    assert "nested" not in message  # a flat sum is not nested
    assert "more than 100 levels deep: each operator adds a level (a + b + c has two)" in message


def _parse_seconds(terms: int) -> float:
    from etrobo_dsl.lang.parser import parse_full

    text = " or ".join(["x > 1"] * terms)
    best = math.inf
    for _ in range(3):  # the best of three: the machine is shared
        gc.collect()
        gc.disable()  # a full collection in the big parse is not the parser's cost
        try:
            t0 = time.process_time()
            parse_full(text, "expr_start", "chain.etr")
            best = min(best, time.process_time() - t0)
        finally:
            gc.enable()
    return best


def test_parse_time_is_linear_in_a_flat_chain() -> None:
    # the repetition used to copy the growing child list at every item: 4x the terms
    # took 16-22x the time; linear is 4x (allow for a loaded machine, not for the square)
    ratio = _parse_seconds(16_000) / _parse_seconds(4_000)
    assert ratio < 10, ratio
