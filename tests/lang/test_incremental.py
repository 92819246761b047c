"""The language server's incremental .etr loading gives exactly load_text's answer."""

from __future__ import annotations

import dataclasses
import random
from pathlib import Path
from typing import Any

import pytest

from etrobo_dsl import ir
from etrobo_dsl.lang import load_text
from etrobo_dsl.lang.incremental import IncrementalLoader, chunk_starts

ROOT = Path(__file__).resolve().parents[2]
PATH = "/work/doc.etr"


def _machine(k: int, states: int = 4) -> str:
    lines = [f"machine m{k}(back = 15 mm) {{", "  initial s0", "  on wheel_stall(for=2 s) -> finish"]
    for i in range(states):
        nxt = f"s{i + 1}" if i + 1 < states else "finish"
        lines.append(f"  state s{i} {{ do turn(angle=55 deg, speed=40 %) on done or elapsed >= 3 s -> {nxt} }}")
    return "\n".join(lines + ["  final finish", "}"])


BASE = "\n".join([
    "# a comment: machine plan param",
    "strategy inc",
    "robot nxtrike",
    "target 100 s",
    'param back_up = 15 mm range 0 mm .. 30 mm "back-up {" req REQ01',
    "calibration {", "  black = sample", "  white = sample", "  threshold = 50 %", "}",
    "profile curve = pid(kp=0.8, ki=0, kd=0.05, speed=25 %)",
    "plan {",
    "  section start { do line_trace(edge=left, profile=curve) until course_distance >= 3900 mm budget 20 s }",
    "  run m0(back=back_up) budget 1 s",
    "  run m1 budget 1 s",
    "  run m2 budget 1 s",
    "}",
    _machine(0), _machine(1), "req REQ02", _machine(2),
]) + "\n"


def spans(node: Any, where: str = "") -> list[tuple[str, Any]]:
    """Every span in an IR value with where it hangs, in field order (the IR's
    equality leaves spans out)."""
    if isinstance(node, ir.Span):
        return [(where, (node.file, node.line, node.column, node.end_line, node.end_column))]
    if dataclasses.is_dataclass(node):
        return [x for f in dataclasses.fields(node)
                for x in spans(getattr(node, f.name), f"{where}.{f.name}")]
    if isinstance(node, (tuple, list)):
        return [x for i, v in enumerate(node) for x in spans(v, f"{where}[{i}]")]
    if isinstance(node, dict):
        return [x for k, v in node.items() for x in spans(v, f"{where}[{k!r}]")]
    return []


def same(loader: IncrementalLoader, text: str, path: str = PATH) -> int:
    """Load ``text`` both ways, check the answers are equal, spans too; the chunks
    re-parsed."""
    got, want = loader.load(text, path), load_text(text, path)
    assert got == want
    assert spans(got.strategy) == spans(want.strategy)
    return loader.reparsed


def test_chunks_start_at_top_level_statements_only() -> None:
    starts = chunk_starts(BASE)
    heads = [BASE[s:].split(None, 2)[:2] for s in starts]
    # not inside the comment, the string's "{", a block, and not at `req`
    assert [h[0] for h in heads] == ["#", "robot", "target", "param", "calibration", "profile",
                                     "plan", "machine", "machine", "machine"]
    # a word in column 1 inside a block is not a statement of the file
    text = "strategy t\ncalibration {\nrobot = 3\n}\nmachine m {\nparam = 1\n}\n"
    assert [text[s:].split(None, 1)[0] for s in chunk_starts(text)] == ["strategy", "calibration",
                                                                        "machine"]


def test_unchanged_and_one_machine_edited() -> None:
    loader = IncrementalLoader()
    assert same(loader, BASE) == len(chunk_starts(BASE))
    assert same(loader, BASE) == 0
    edited = BASE.replace("machine m1(back = 15 mm)", "machine m1(back = 20 mm)")
    assert same(loader, edited) == 1
    # an edit inside one machine that the loader itself reports (a second `do`)
    bad = edited.replace("state s1 { do", "state s1 { do stop do", 1)
    assert same(loader, bad) == 1
    assert [d.code for d in loader.load(bad, PATH).diagnostics] == ["E011"]


def test_edits_across_machines_and_lines_moved() -> None:
    loader = IncrementalLoader()
    same(loader, BASE)
    both = BASE.replace("-> s2 }", "-> s3 }")  # in every machine
    assert same(loader, both) == 3
    # a line added at the top moves every chunk below it: only the first one (which
    # grew) is parsed again, the others are moved to their new lines
    moved = "# new first line\n" + both
    assert same(loader, moved) == 1
    assert loader.moved == len(chunk_starts(moved)) - 1
    assert loader.load(moved, PATH).strategy.machines[2].span.line == \
        load_text(both, PATH).strategy.machines[2].span.line + 1
    # and removed again; then lines removed and added in the middle
    assert same(loader, both) == 1 and loader.moved == len(chunk_starts(both)) - 1
    middle = both.replace("\nmachine m1", "\n\n\n# two more lines\nmachine m1")
    assert same(loader, middle) == 1  # the plan ... m0 chunk grew; m1 and m2 moved
    assert loader.moved == 2
    assert same(loader, middle.replace("  final finish\n", "", 1)) == 1


def test_findings_that_look_across_statements() -> None:
    loader = IncrementalLoader()
    same(loader, BASE)
    second_plan = BASE + "plan {\n  run m0 budget 1 s\n}\n"  # E011 from the whole-file callback
    same(loader, second_plan)
    assert "E011" in [d.code for d in loader.load(second_plan, PATH).diagnostics]
    # the `strategy` line gone, or a second one: the whole parse reports it
    for text in (BASE.replace("strategy inc\n", ""), BASE + "strategy again\n",
                 BASE.replace("robot nxtrike", "robot nxtrike\nrobot nxtrike")):
        same(loader, text)


def test_breaking_the_parse_and_mending_it() -> None:
    loader = IncrementalLoader()
    same(loader, BASE)
    steps = [
        BASE.replace("  initial s0\n", "  initial s0\n  state broken {\n", 1),  # unclosed block
        BASE.replace("-> s1 }", "-> }", 1),  # a missing target
        BASE.replace("machine m2", "machin m2"),  # a misspelt keyword: one chunk less
        BASE.replace('"back-up {"', '"back-up {'),  # an unterminated string
        BASE.replace("plan {", "plan {{"),
        BASE[: len(BASE) // 2],  # cut in the middle
        BASE,  # mended
    ]
    for text in steps:
        same(loader, text)
    assert load_text(BASE, PATH).diagnostics == ()
    # the broken versions went through the whole parse and left the chunks of the last
    # version that loaded: mending the file parses nothing again
    assert loader.reparsed == 0
    # a clean version between broken ones is the one kept
    edited = BASE.replace("angle=55 deg", "angle=56 deg", 1)
    for text in (edited, steps[0], edited.replace("-> s1 }", "-> }", 1), edited):
        same(loader, text)
    assert loader.reparsed == 0


@pytest.mark.parametrize("name", ["r_course.etr", "l_course.etr"])
def test_shipped_strategies(name: str) -> None:
    text = (ROOT / "strategies" / name).read_text(encoding="utf-8")
    loader = IncrementalLoader()
    assert same(loader, text, str(ROOT / "strategies" / name)) > 1
    assert same(loader, text, str(ROOT / "strategies" / name)) == 0


def test_random_edits_give_the_whole_parse() -> None:
    """Typing, deleting and pasting the characters that matter for the cutting."""
    rng = random.Random(14)
    loader = IncrementalLoader()
    text = BASE
    pieces = ["{", "}", '"', "#", "\n", "machine ", "\nplan ", "\nparam x = 1 mm\n", " ", "x",
              "\nstrategy s\n", "req R1 ", "(", ")"]
    for _ in range(150):
        pos = rng.randrange(len(text) + 1)
        if rng.random() < 0.4 and text:
            text = text[:pos] + text[pos + rng.randint(1, 3):]
        else:
            text = text[:pos] + rng.choice(pieces) + text[pos:]
        if rng.random() < 0.1:
            text = BASE  # back to a clean file now and then
        same(loader, text)


def test_random_line_edits_most_of_them_incremental() -> None:
    """Edits that mostly keep the file valid, so that the chunk path answers them."""
    rng = random.Random(41)
    loader = IncrementalLoader()
    lines = BASE.splitlines()
    incremental = 0
    for _ in range(120):
        n = rng.randrange(len(lines))
        kind = rng.randrange(5)
        if kind == 0:
            lines.insert(n, "# a comment line")
        elif kind == 1:
            lines.insert(n, "")
        elif kind == 2:
            lines[n] = lines[n].replace("3 s", f"{rng.randint(1, 9)} s")
        elif kind == 3 and lines[n].startswith(("param ", "profile ", "robot ", "target ")):
            lines.insert(n, lines[n])  # a statement twice
        elif kind == 4 and lines[n].startswith("  state "):
            del lines[n]
        text = "\n".join(lines) + "\n"
        same(loader, text)
        incremental += loader.reparsed < len(chunk_starts(text))
    assert incremental > 60  # the comparisons above were mostly of the incremental path


def test_a_chunk_with_findings_is_parsed_again_when_it_moves() -> None:
    """The builder's message quotes a line number: a moved chunk with findings is
    parsed at its new line; identical chunks each keep their own spans."""
    loader = IncrementalLoader()
    twice = BASE.replace("  state s1 { do", "  state s1 { timeout 1 s -> s2 timeout 2 s -> s2 do", 1)
    twice += "param dup = 1 mm\nparam other = 2 mm\nparam dup = 1 mm\n"
    at = next(n for n, line in enumerate(twice.splitlines(), 1) if "timeout 1 s" in line)
    same(loader, twice)
    (finding,) = loader.load(twice, PATH).diagnostics
    assert f"the first is on line {at}" in finding.message
    assert same(loader, "\n\n" + twice) == 2  # the first chunk and the one with the finding
    (finding,) = loader.load("\n\n" + twice, PATH).diagnostics
    assert f"the first is on line {at + 2}" in finding.message
    last = twice.count("\n") + 2  # the last line of the moved text
    assert [p.span.line for p in loader.load("\n\n" + twice, PATH).strategy.params] == \
        [5 + 2, last - 2, last - 1, last]


def test_random_line_moves_give_the_whole_parse() -> None:
    """Lines added and removed at the top, between statements and inside them: most
    chunks move rather than parse, and every span is where the whole parse puts it."""
    rng = random.Random(1414)
    loader = IncrementalLoader()
    lines = (BASE + _machine(3).replace("m3", "m2") + "\n").splitlines()  # m2 twice
    moved = 0
    for _ in range(80):
        kind = rng.randrange(6)
        n = rng.randrange(len(lines))
        if kind == 0:
            lines.insert(0, "# on top")
        elif kind == 1 and lines[0] in ("# on top", ""):
            del lines[0]
        elif kind == 2 and lines[n].startswith("machine "):
            lines.insert(n, rng.choice(["", "# between", "req REQ03"]))
        elif kind == 3 and lines[n].startswith("  state "):
            lines.insert(n, rng.choice(["", "  # inside", "  state extra { do stop }"]))
        elif kind == 4 and lines[n] in ("", "# between", "  # inside", "# on top"):
            del lines[n]
        elif kind == 5:
            lines.insert(n, "")
        text = "\n".join(lines) + "\n"
        same(loader, text)
        moved += loader.moved
    assert moved > 300  # most steps moved some chunks (about 5 a step)


def test_yaml_and_other_paths_load_whole() -> None:
    loader = IncrementalLoader()
    assert loader.load("strategy: t\n", "/w/t.yaml") == load_text("strategy: t\n", "/w/t.yaml")
    assert loader.reparsed == 0
