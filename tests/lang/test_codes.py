"""The code table others build on; the fast paths of the parser agree with it."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from etrobo_dsl.lang import SYNTAX_CODES
from etrobo_dsl.lang.parser import parse, parse_full

TESTS = Path(__file__).parent


def test_every_code_has_a_name_and_a_description() -> None:
    names = [name for name, _ in SYNTAX_CODES.values()]
    assert len(set(names)) == len(names)
    for code, (name, text) in SYNTAX_CODES.items():
        assert code.startswith("E0") and name == name.lower() and "-" in name and text


@pytest.mark.parametrize("code", sorted(SYNTAX_CODES))
def test_every_code_is_emitted_somewhere_and_tested(code: str) -> None:
    source = "".join(p.read_text(encoding="utf-8") for p in (TESTS.parents[1] / "etrobo_dsl" / "lang").glob("*.py")
                     if p.name != "codes.py")
    assert f'"{code}"' in source
    tests = "".join(p.read_text(encoding="utf-8") for p in TESTS.glob("test_*.py") if p.name != "test_codes.py")
    assert f'"{code}"' in tests


def _walk(node: object) -> list[tuple[str, object]]:
    out: list[tuple[str, object]] = []
    if dataclasses.is_dataclass(node):
        out.append((type(node).__name__, getattr(node, "span", None)))
        for f in dataclasses.fields(node):
            out += _walk(getattr(node, f.name))
    elif isinstance(node, tuple):
        for x in node:
            out += _walk(x)
    return out


@pytest.mark.parametrize("text, start", [
    ("done", "expr_start"), ("8 s", "expr_start"), ("-30 %", "expr_start"), ("3.5mm/s", "expr_start"),
    ("12", "expr_start"), ("stop()", "action_start"), ("escape", "action_start"),
    ("line_trace(edge=left, speed=-50 %)", "action_start"), ("read() -> v", "action_start"),
    ("a >= 3 mm and not (b or -c)", "expr_start"), ('f("x", y=1)', "expr_start"),
])
def test_shortcuts_and_memo_give_what_the_parser_gives(text: str, start: str) -> None:
    parse(text, start, "warm.yaml")  # fill the memo
    fast, fast_diags = parse(text, start, "f.yaml", 4, 7)
    full, full_diags = parse_full(text, start, "f.yaml", 4, 7)
    assert fast_diags == full_diags == []
    assert _walk(fast) == _walk(full)


def test_cached_tables_start_without_lark(tmp_path: Path) -> None:
    """The first run analyses the grammar with lark and caches the tables; the next
    run parses without importing lark (or yaml) at all."""
    import os
    import subprocess
    import sys

    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path))
    env.pop("ETROBO_DSL_NO_CACHE", None)
    code = ("import sys; from etrobo_dsl.lang import load_text; "
            "r = load_text('strategy x\\nmachine m { state a { on done -> a } }', 'a.etr'); "
            "print(r.ok, 'lark' in sys.modules, 'yaml' in sys.modules)")
    first = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert first.stdout.split() == ["True", "True", "False"]
    assert list((tmp_path / "etrobo-dsl").glob("etr-tables-*.json"))
    second = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert second.stdout.split() == ["True", "False", "False"]


def test_a_damaged_cache_is_rebuilt(tmp_path: Path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    from etrobo_dsl.lang import tables

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    folder = tmp_path / "etrobo-dsl"
    folder.mkdir()
    (folder / f"etr-tables-{tables.grammar_hash('g')}.json").write_text("{not json")
    assert tables.load_cached("g") is None
