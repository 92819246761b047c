"""``etrobo-dsl convert`` carries comments across syntaxes (lang/convert_comments.py)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.lang import convert_source, format_source, load_text
from etrobo_dsl.lang.comments import scan
from etrobo_dsl.lang.convert_comments import scan_yaml
from etrobo_dsl.lint import lint_file, lint_text

ROOT = Path(__file__).resolve().parents[2]

ETR = """\
# header: why this strategy exists
# second header line
strategy c
target 45 s

# the back-up distance (seed experiment)
param back = 15 mm range 0 mm .. 30 mm  # tuned on the board

calibration {
  black = 591  # a raw light value
  white = sample
  threshold = 50 %
}

plan {
  # the first straight
  section go { do line_trace(edge=left) until course_distance >= 1000 mm }  # to the curve
  run m as inner
}

machine m {
  initial a  # start here
  # a waits for the sensor
  state a {
    do stop()
    on done -> b  # then finish
    timeout 2 s -> b
  }
  final b
}
# the end of the file
"""

YAML = """\
# header: why this strategy exists
strategy: c
target: 45 s
params:
  # the back-up distance
  back:
    value: 15 mm  # tuned on the board
    range: [0 mm, 30 mm]
    doc: "not # a comment"
calibration:
  black: 591  # a raw light value
  white: sample#1
  threshold: 50 %
plan:
  # the first straight
  - section: go
    do: line_trace(edge=left)
    until: course_distance >= 1000 mm  # to the curve
  - run: m
    as: inner
machines:
  m:
    initial: a  # start here
    states:
      # a waits for the sensor
      a:
        do: stop()
        transitions:
          - when: done
            goto: b  # then finish
        timeout:
          after: 2 s
          goto: b
      b: final
# the end of the file
"""


def texts(source: str, syntax: str) -> list[str]:
    comments, _code = scan_yaml(source) if syntax == "yaml" else scan(source)
    return [c.text for c in comments]


def convert(source: str, syntax: str, target: str) -> str:
    result = load_text(source, f"s.{syntax}")
    assert result.ok, result.diagnostics
    return convert_source(result.strategy, source, syntax, target, f"<{target}>")  # type: ignore[arg-type]


def line_of(text: str, needle: str) -> int:
    """0-based number of the first line of ``text`` containing ``needle``."""
    return next(i for i, line in enumerate(text.splitlines()) if needle in line)


def test_etr_to_yaml_places_every_comment() -> None:
    out = convert(ETR, "etr", "yaml")
    rows = out.splitlines()
    assert rows[:3] == ["# header: why this strategy exists", "# second header line", "strategy: c"]
    assert rows[line_of(out, "the back-up distance") + 1].startswith("  back:")
    assert rows[line_of(out, "the first straight") + 1] == "  - section: go"
    assert rows[line_of(out, "a waits for the sensor") + 1] == "      a:"
    # trailing comments: the last statement starting before the comment on its line
    assert "  back:  # tuned on the board" in rows
    assert "  black: 591  # a raw light value" in rows
    assert "    until: course_distance >= 1000 mm  # to the curve" in rows
    assert "    initial: a  # start here" in rows
    assert "          - when: done  # then finish" in rows
    assert rows[-1] == "# the end of the file"
    assert sorted(texts(out, "yaml")) == sorted(texts(ETR, "etr"))


def test_yaml_to_etr_places_every_comment() -> None:
    out = convert(YAML, "yaml", "etr")
    rows = out.splitlines()
    assert rows[:2] == ["# header: why this strategy exists", "strategy c"]
    assert rows[line_of(out, "the back-up distance") + 1].startswith("param back = 15 mm")
    # `value:` has no line of its own in .etr: the comment goes with the param
    assert rows[line_of(out, "param back")].endswith("  # tuned on the board")
    assert 'doc: "not # a comment"' not in out and '"not # a comment"' in out  # a string, not a comment
    assert "  black = 591  # a raw light value" in rows
    assert rows[line_of(out, "the first straight") + 1] == "  section go {"
    assert "    until course_distance >= 1000 mm  # to the curve" in rows
    assert "  initial a  # start here" in rows
    assert rows[line_of(out, "a waits for the sensor") + 1] == "  state a {"
    # `goto: b` is part of the transition's one .etr line
    assert "    on done -> b  # then finish" in rows
    assert rows[-1] == "# the end of the file"
    assert sorted(texts(out, "etr")) == sorted(texts(YAML, "yaml"))


def test_round_trip_keeps_comments_and_meaning() -> None:
    there = convert(ETR, "etr", "yaml")
    back = convert(there, "yaml", "etr")
    assert load_text(back, "b.etr").strategy == load_text(ETR, "a.etr").strategy
    formatted = format_source(ETR, "a.etr")
    # the same as formatting the original, but for one place: fmt keeps a comment after
    # a one-line block after its `}`, convert after the node it follows (here `until`)
    assert back.replace("  # to the curve\n  }", "\n  }  # to the curve") == formatted
    assert convert(back, "etr", "yaml") == there


def test_yaml_scanner_ignores_hashes_inside_scalars() -> None:
    text = ('a: "x # y"  # one\nb: c#d\nc: \'# no\'\nd: |  # two\n  # not a comment\n'
            'e: >-\n  also # not\n# three\n')
    assert texts(text, "yaml") == ["# one", "# two", "# three"]


def test_a_comment_yaml_cannot_hold_is_made_safe() -> None:
    out = convert("strategy c  # bell \x07 here\n", "etr", "yaml")
    assert out == "strategy: c  # bell ? here\n"


def _lint_same(original: Path, converted: Path) -> None:
    before, after = lint_file(str(original)), lint_file(str(converted))
    assert [(d.code, d.message) for d in after.diagnostics] == [
        (d.code, d.message) for d in before.diagnostics]


def _suppressed_r_course(tmp_path: Path) -> Path:
    """A copy of the shipped R strategy (others edit strategies/) whose goal mark is
    replaced by an `ignore[E401]` suppression on the Figure L run: a clean file whose
    cleanness depends on a suppression staying on its element."""
    for f in ("r_course.etr", "requirements.yaml"):
        shutil.copy(ROOT / "strategies" / f, tmp_path / f)
    path = tmp_path / "r_course.etr"
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    lines = [ln for ln in lines if ln.strip().split("#")[0].strip() != "goal"]
    run = next(i for i, ln in enumerate(lines) if ln.lstrip().startswith("run figure_l("))
    lines[run] = lines[run].rstrip("\n") + "  # etrobo: ignore[E401]\n"
    path.write_text("".join(lines), encoding="utf-8")
    assert lint_file(str(path)).diagnostics == ()
    return path


@pytest.mark.parametrize("name, target", [("r_course.etr", "yaml"), ("r_course.yaml", "etr")])
def test_suppressions_lint_the_same_after_conversion(tmp_path: Path, name: str, target: str) -> None:
    """A suppression stays on the element it suppresses, so the converted file lints
    exactly as its source, in both directions."""
    etr = _suppressed_r_course(tmp_path)
    if name.endswith(".yaml"):
        assert main(["convert", str(etr), "--to", "yaml", "-o", str(tmp_path / name)]) == 0
    source = tmp_path / name
    out = tmp_path / f"converted.{target}"
    assert main(["convert", str(source), "--to", target, "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    assert "# etrobo: ignore[E401]" in text
    _lint_same(source, out)
    # and the suppression is what keeps it clean: without it the finding is back
    bare = tmp_path / f"bare.{target}"
    bare.write_text(text.replace("# etrobo: ignore[E401]", "#"), encoding="utf-8")
    assert "E401" in [d.code for d in lint_file(str(bare)).diagnostics]
    assert sorted(texts(text, target)) == sorted(texts(source.read_text(encoding="utf-8"), name[-4:].strip(".")))


SUPPRESSED_ETR = """\
strategy s
plan {
  section go { do line_trace(edge=left) until course_distance >= 1000 }  # etrobo: ignore[E303]
}
"""


def test_a_suppression_on_a_one_line_section_goes_to_the_line_it_suppresses() -> None:
    """In YAML the unitless `until` has a line of its own: the comment must go there."""
    assert "E303" in [d.code for d in lint_text(SUPPRESSED_ETR.replace("# etrobo: ignore[E303]", ""),
                                                "s.etr").diagnostics]
    yaml_text = convert(SUPPRESSED_ETR, "etr", "yaml")
    assert "    until: course_distance >= 1000  # etrobo: ignore[E303]" in yaml_text.splitlines()
    codes = [d.code for d in lint_text(SUPPRESSED_ETR, "s.etr").diagnostics]
    assert [d.code for d in lint_text(yaml_text, "s.yaml").diagnostics] == codes
    back = convert(yaml_text, "yaml", "etr")
    assert [d.code for d in lint_text(back, "s.etr").diagnostics] == codes


MOVED_ETR = """\
strategy s
target 10 s
plan {
  section a { do line_trace(edge=left) until course_distance >= 1000 mm budget 8 s }
  section go { do line_trace(edge=left) budget 5 s until course_distance >= 1000 mm }  # etrobo: ignore[E401] why
}
"""


def test_convert_moves_a_suppression_to_the_line_of_its_finding(tmp_path: Path) -> None:
    """By node the comment would follow `until` (the last node before it on the line),
    but E401 is reported at `budget`: convert asks the linter and moves it there."""
    by_node = convert(MOVED_ETR, "etr", "yaml")
    assert "    until: course_distance >= 1000 mm  # etrobo: ignore[E401] why" in by_node.splitlines()
    assert "E401" in [d.code for d in lint_text(by_node, "s.yaml").diagnostics]
    source, out = tmp_path / "s.etr", tmp_path / "s.yaml"
    source.write_text(MOVED_ETR, encoding="utf-8")
    assert main(["convert", str(source), "--to", "yaml", "-o", str(out)]) == 0
    rows = out.read_text(encoding="utf-8").splitlines()
    assert "    budget: 5 s  # etrobo: ignore[E401] why" in rows
    assert "    until: course_distance >= 1000 mm" in rows
    _lint_same(source, out)
    assert load_text("\n".join(rows), "s.yaml").strategy == load_text(MOVED_ETR, "s.etr").strategy


SHUFFLED = """\
# header
machines:
  # machine m does the thing
  m:
    states:
      b: final
      a:
        timeout: {after: 2 s, goto: b}   # flow mapping
        do: stop()  # wait
    initial: a
plan:
  - run: m
req:
  - REQ01  # why this req
  - REQ02
strategy: c   # the name
"""


def test_yaml_keys_in_any_order_keep_their_comments() -> None:
    """YAML keys may come in any order: a comment follows its key, not its place."""
    out = convert(SHUFFLED, "yaml", "etr").splitlines()
    assert out[:3] == ["# header", "strategy c  # the name", "req REQ01, REQ02  # why this req"]
    assert out[out.index("machine m {") - 1] == "# machine m does the thing"
    assert "    do stop()  # wait" in out and "    timeout 2 s -> b  # flow mapping" in out


@pytest.mark.parametrize("name", ["full.etr", "full.yaml"])
@pytest.mark.parametrize("target", ["etr", "yaml"])
def test_every_comment_of_the_full_fixture_is_carried(name: str, target: str) -> None:
    from .conftest import DATA

    source = (DATA / name).read_text(encoding="utf-8")
    syntax = name.split(".")[1]
    out = convert(source, syntax, target)
    assert sorted(texts(out, target)) == sorted(texts(source, syntax))


END_OF_BLOCKS = """\
strategy s

plan {
  section go {
    do stop()
    # end of go
  }
}

machine m {
  initial a

  state a {
    do stop()
    # end of a
  }
  # end of m
}
# after m
machine n {
  initial x

  final x
}
"""


def test_a_comment_at_the_end_of_a_block_stays_in_it() -> None:
    """Not above whatever follows the block: inside it, after its last statement."""
    there = convert(END_OF_BLOCKS, "etr", "yaml").splitlines()
    assert there[there.index("    do: stop()") + 1] == "    # end of go"
    at = there.index("        do: stop()")
    assert there[at + 1:at + 5] == ["        # end of a", "    # end of m", "  # after m", '  "n":']
    back = convert("\n".join(there) + "\n", "yaml", "etr")
    assert back == format_source(END_OF_BLOCKS, "s.etr")


def _sprinkled(text: str, syntax: str, seed: int) -> str:
    """``text`` with comments added on many lines (own-line and trailing) wherever they
    leave the meaning alone (a `#` inside a block scalar would not be a comment)."""
    import random

    rng = random.Random(seed)
    meaning = load_text(text, f"a.{syntax}").strategy
    rows, out = text.split("\n"), []
    for i, row in enumerate(rows):
        tries = []
        if rng.random() < 0.3:
            tries.append((out + [" " * (len(row) - len(row.lstrip())) + f"# own {i}"], row))
        if row.strip() and rng.random() < 0.5:
            tries.append((out, f"{row}  # after {i}"))
        for new_out, new_row in tries:
            if load_text("\n".join([*new_out, new_row, *rows[i + 1:]]), f"a.{syntax}").strategy == meaning:
                out, row = new_out, new_row
        out.append(row)
    return "\n".join(out)


def _ids(text: str, syntax: str) -> list[str]:
    import re

    return sorted(re.sub(r"\s+", " ", part).strip() for t in texts(text, syntax)
                  for part in re.findall(r"#[^#]*", t))


@pytest.mark.parametrize("name", ["full.etr", "full.yaml"])
def test_no_comment_is_lost_in_either_direction(name: str) -> None:
    """Comments on about half the lines of the full fixture: every one survives a
    conversion to each syntax and back, and the meaning stays (convert checks it)."""
    from .conftest import DATA

    syntax = name.split(".")[1]
    source = _sprinkled((DATA / name).read_text(encoding="utf-8"), syntax, seed=1)
    assert len(_ids(source, syntax)) > 60
    for target in ("etr", "yaml"):
        out = convert(source, syntax, target)
        assert _ids(out, target) == _ids(source, syntax)
        assert _ids(convert(out, target, syntax), syntax) == _ids(source, syntax)


def test_libyaml_and_python_scanners_find_the_same_comments(monkeypatch: pytest.MonkeyPatch) -> None:
    """scan_yaml uses libyaml's scanner when present: its marks (in characters) must
    match the Python scanner's, non-ASCII text included."""
    import yaml

    from etrobo_dsl.lang import convert_comments
    from .conftest import DATA

    text = (DATA / "full.yaml").read_text(encoding="utf-8") + (
        'extra: "ünï # x"  # c1\nmore: éé#x  # c2\nblock: |  # c3\n  é # no\nflow: [x, "y#"]  # c4\n')
    fast = convert_comments.scan_yaml(text)
    monkeypatch.setattr(convert_comments, "_LOADER", yaml.SafeLoader)
    assert convert_comments.scan_yaml(text) == fast
    assert [c.text for c in fast[0]][-4:] == ["# c1", "# c2", "# c3", "# c4"]
