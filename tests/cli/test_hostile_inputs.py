"""Hostile inputs (issue 18): course files that would cost unbounded memory or time,
numbers that overflow, odd line endings, division by zero at run time.

Same contract as ``test_bad_input.py``: the exit code, a fragment of the message and
never a traceback or an internal error (exit 3). ``{NAME}`` is a file written by the
``hostile`` fixture below, ``{short}`` the short strategy, ``{out}`` an empty folder.
"""

from __future__ import annotations

import re
from pathlib import Path
import pytest

from .conftest import SHORT, Outcome, run_cli
from .test_bad_input import row

R = "strategies/r_course.etr"

#: the straight test course; the hostile courses below are small edits of it
BASE = """\
name: hostile
mat: {width_mm: 5000, height_mm: 1000}
line:
  start: {x_mm: 300, y_mm: 500, heading_deg: 0}
  path:
    - straight: 4400
gates:
  - {name: goal, at_s_mm: 3000, goal: true}
"""
BOARD = "  - {{name: {name}, frame: {{at_s_mm: {at}}}, rect: {{length_mm: 300, width_mm: 300}}}}\n"
SECTION = ("sections:\n  - {name: s, at_s_mm: 100, exit_s_mm: 900, clear: {on_boards: [[b]]}}\n"
           "boards:\n" + BOARD.format(name="b", at=200))


def _course(*edits: tuple[str, str]) -> str:
    text = BASE
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new)
    return text


def _machines(depth: int) -> str:
    """The plan runs m0, each machine runs the next: ``depth`` machines one inside another."""
    lines = ["strategy deep", "robot nxtrike", "course straight", "plan { run m0() }"]
    for i in range(depth):
        body = f"do m{i + 1}()" if i < depth - 1 else "do stop()"
        lines.append(f"machine m{i} {{ initial s state s {{ {body} on done -> finish }} final finish }}")
    return "\n".join(lines) + "\n"


COURSES = {
    "mat20m.yaml": _course(("5000, height_mm: 1000", "20000, height_mm: 20000")),
    "mat50m.yaml": _course(("width_mm: 5000", "width_mm: 50000")),
    "line10km.yaml": _course(("straight: 4400", "straight: 10000000")),
    "line100km.yaml": _course(("straight: 4400", "straight: 100000000")),
    "arcs.yaml": _course(("straight: 4400", "arc: {radius_mm: 400, left_deg: 3600000}")),
    "wide.yaml": _course(("path:", "width_mm: 5000\n  path:")),
    "pieces.yaml": _course(("- straight: 4400", "\n".join(["    - straight: 1"] * 1500)[4:])),
    "tinyarc.yaml": _course(("straight: 4400", "arc: {radius_mm: 4.9e-324, left_deg: 360}")),
    "points.yaml": BASE + "boards:\n  - {name: p, polygon: [" + ", ".join(f"[{i}, {i * i % 7}]" for i in range(40))
    + "]}\n",
    "offmat.yaml": BASE + "barcodes:\n  - {name: bc, frame: {x_mm: 9000, y_mm: 500, heading_deg: 0}}\n",
    "tinymat.yaml": _course(("height_mm: 1000", "height_mm: 4.9e-324")),
    "nan.yaml": _course(("straight: 4400", "straight: .nan")),
    "inf.yaml": _course(("at_s_mm: 3000", "at_s_mm: .inf")),
    "bigint.yaml": _course(("straight: 4400", "straight: " + "9" * 400)),
    "hexint.yaml": _course(("straight: 4400", "straight: 0x" + "F" * 300)),
    "exp.yaml": _course(("straight: 4400", "straight: 4.4e3"), ("at_s_mm: 3000", "at_s_mm: 3e3")),
    "deep.yaml": BASE + "doc: " + "[" * 5000 + "]" * 5000 + "\n",
    "onboards.yaml": BASE + SECTION,
    "overlap.yaml": BASE + "boards:\n" + BOARD.format(name="a", at=200) + BOARD.format(name="b", at=300),
    "samename.yaml": BASE + "boards:\n" + BOARD.format(name="a", at=200) + BOARD.format(name="a", at=900),
    "flat.yaml": BASE + "boards:\n  - {name: f, polygon: [[0, 0], [100, 0], [200, 0]]}\n",
    "twisted.yaml": BASE + "boards:\n  - {name: t, polygon: [[0, 0], [300, 0], [0, 100], [100, 200]]}\n",
    "gatepast.yaml": _course(("at_s_mm: 3000", "at_s_mm: 9000")),
    "gateneg.yaml": _course(("at_s_mm: 3000", "at_s_mm: -5")),
    "halfgrid.yaml": BASE + "grids:\n  - {name: g, frame: {at_s_mm: 1000}, size: 0.5, layout: []}\n",
    "div0.etr": SHORT.read_text(encoding="utf-8").replace(
        "until course_distance >= 500 mm", "until distance / (distance - distance) >= 1"),
    "div0run.etr": SHORT.read_text(encoding="utf-8").replace(
        "until course_distance >= 500 mm", "until distance / (distance - distance + 0 mm) >= 1"),
    "over.etr": SHORT.read_text(encoding="utf-8").replace("500 mm", "1e300 mm * 1e300"),
    "over_m.etr": SHORT.read_text(encoding="utf-8").replace("500 mm", "1e308 m"),
    "under.etr": SHORT.read_text(encoding="utf-8").replace("500 mm", "1e-400 mm"),
    "digits.yaml": "strategy: t\ntarget: " + "9" * 5000 + "\n",
    "hex.yaml": "strategy: t\ntarget: 0x" + "F" * 300 + "\n",
    "digits_unit.yaml": "strategy: t\ntarget: " + "9" * 400 + " s\n",
    "cr.yaml": "strategy: t\rrobot: nxtrike\r# a comment\rtarget: 10 s  # etrobo: ignore[E402]\r",
    "ls.etr": "strategy t\n# a \u2028 comment\ntarget 10 s  # x \x85 y\n",
    "eofspaces.yaml": "strategy: t\nplan:\n  - section: a\n    do: stop()\n    until: done\n# c\n    ",
    "twoprofiles.etr": "strategy t\nprofile p = pid(kp=1, ki=0, kd=0)\nprofile p = pid(kp=2, ki=0, kd=0)\n",
    "flat.etr": "strategy t\ntarget " + " + ".join(["1 s"] * 101) + "\n",
    "longsum.etr": "strategy t\ntarget " + " + ".join(["1 s"] * 30_000) + "\n",
    "deep17.etr": _machines(17),
    "big.yaml": BASE + "doc: |\n" + ("  " + "x" * 78 + "\n") * 13_000,
}


@pytest.fixture(scope="module")
def hostile(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("hostile")
    files = {}
    for name, text in COURSES.items():
        files[name] = root / name
        files[name].write_text(text, encoding="utf-8", newline="")
    return files


def on(course: str) -> list[str]:
    return ["sim", "{short}", "--course", "{" + course + "}"]


CASES = [
    # ------------------------------------------------- course files: cost (item 3)
    row("course-mat-20m", on("mat20m.yaml"), 2, "mat20m.yaml: mat: 20000 x 20000 mm is 400 m²; the limit is 40 m²"),
    row("course-mat-50m", on("mat50m.yaml"), 2, "mat50m.yaml: mat.width_mm: must be <= 20000"),
    row("course-line-10km", on("line10km.yaml"), 2, "line.path: the lines drawn so far are 10,000,000 mm"),
    row("course-line-100km", on("line100km.yaml"), 2, "the limit is 100,000 mm"),
    row("course-arc-turns", on("arcs.yaml"), 2, "line.path: the lines drawn so far are"),
    row("course-line-wide", on("wide.yaml"), 2, "line.width_mm: must be <= 100"),
    row("course-many-pieces", on("pieces.yaml"), 2, "line.path: 1,500 entries; the limit is 1,000"),
    row("course-50mb", on("big.yaml"), 2, "big.yaml: the course file is 1,0"),
    # ------------------------------------------------ course files: values (item 12)
    row("course-arc-tiny-radius", on("tinyarc.yaml"), 2, "line.path[0].arc.radius_mm: must be >= 1, found 4.94066e-324"),
    row("course-polygon-points", on("points.yaml"), 2, "boards[0].polygon: 40 points; the limit is 32"),
    row("course-barcode-off-mat", on("offmat.yaml"), 0, "not completed"),
    row("course-mat-tiny", on("tinymat.yaml"), 2, "mat.height_mm: must be >= 100, found 4.94066e-324"),
    row("course-nan", on("nan.yaml"), 2, "line.path[0].straight: expected a finite number, found nan"),
    row("course-inf", on("inf.yaml"), 2, "gates[0].at_s_mm: expected a finite number, found inf"),
    row("course-huge-int", on("bigint.yaml"), 2, "bigint.yaml: line 6: the number 9999"),
    row("course-hex-int", on("hexint.yaml"), 2, "hexint.yaml: line 6: the number 0xFFFF"),
    row("course-deep-list", on("deep.yaml"), 2, "deep.yaml:9:37: nested more than 32 lists or mappings deep"),
    row("course-on-boards-nested", on("onboards.yaml"), 2,
        "sections[0].clear.on_boards: expected a name or a list of names"),
    row("course-boards-overlap", on("overlap.yaml"), 2, "boards[0] ('a') and boards[1] ('b') overlap"),
    row("course-boards-same-name", on("samename.yaml"), 2, "boards[1] has the name 'a' of boards[0]"),
    row("course-board-flat", on("flat.yaml"), 2, "boards[0] ('f') has no area"),
    row("course-board-twisted", on("twisted.yaml"), 2, "boards[0] ('t'): edges 1 and 3 cross each other"),
    row("course-gate-past-end", on("gatepast.yaml"), 2, "gates[0].at_s_mm: must be <= 4400, found 9000"),
    row("course-gate-negative", on("gateneg.yaml"), 2, "gates[0].at_s_mm: must be >= 0, found -5"),
    row("course-grid-half", on("halfgrid.yaml"), 2, "grids[0].size: expected a whole number, found 0.5"),
    row("course-exponent-numbers", on("exp.yaml"), 0, "exp.yaml, seed 0"),
    # ------------------------------------------------ overflowing numbers (item 5)
    row("set-overflow-lint", ["lint", R, "--set", "back_up=1e400mm"], 1,
        "--set:1:9: E010 [bad-override] the number 1e400 mm is too large"),
    row("set-overflow-sim", ["sim", "{short}", "--set", "back_up=1e400mm"], 1, "the number 1e400 mm is too large"),
    row("set-underflow", ["lint", R, "--set", "back_up=1e-400mm"], 1, "the number 1e-400 mm is too small"),
    row("set-overflow-in-unit", ["lint", R, "--set", "back_up=1e308m"], 1, "the number 1e308 m is too large"),
    row("set-overflow-product", ["lint", R, "--set", "back_up=1e300mm*1e300"], 1,
        "E307 [bad-arithmetic] '1e+300 mm * 1e+300' is too large"),
    row("sweep-grid-overflow-list", ["sweep", "{short}", "-n", "1", "--workers", "1", "--grid", "back_up=1e400mm"],
        1, "the number 1e400 mm is too large"),
    row("sweep-grid-overflow-range", ["sweep", "{short}", "-n", "1", "--workers", "1", "--grid",
                                      "back_up=0mm..1e400mm:5mm"], 2, "the number 1e400 mm is too large"),
    row("sweep-grid-endless-range", ["sweep", "{short}", "--grid", "back_up=0mm..1e300mm:1e-300mm"], 2,
        "endlessly many values is too many"),
    row("etr-overflow-in-unit", ["lint", "{over_m.etr}"], 1, "over_m.etr:11:30: E001 [syntax-error] the number 1e308 m"),
    row("etr-overflow-product", ["lint", "{over.etr}"], 1, "over.etr:11:30: E307"),
    row("etr-underflow", ["lint", "{under.etr}"], 1, "under.etr:11:30: E001 [syntax-error] the number 1e-400 mm is too small"),
    # ------------------------------------------------------ flat chains (item 4)
    row("flat-sum-message", ["lint", "{flat.etr}"], 1,
        "E008 [input-too-large] expression more than 100 levels deep: each operator adds a level"),
    row("long-flat-sum", ["lint", "{longsum.etr}"], 1, "longsum.etr:2:"),
    # ------------------------------------------------ machine depth (item 14)
    row("machine-depth-lint", ["lint", "{deep17.etr}"], 1,
        "E206 [machine-recursion] machine 'm16' would run 17 machines deep"),
    row("machine-depth-sim", ["sim", "{deep17.etr}"], 1, "machine 'm16' would run 17 machines deep"),
    # ------------------------------------------------------- internal errors (item 8)
    row("yaml-target-5000-digits", ["lint", "{digits.yaml}"], 1, "digits.yaml:2:9: E006"),
    row("yaml-target-hex", ["lint", "{hex.yaml}"], 1, "hex.yaml:2:9: E006"),
    row("yaml-target-digits-unit", ["lint", "{digits_unit.yaml}"], 1, "digits_unit.yaml:2:9: E001"),
    row("set-self", ["sim", "{short}", "--set", "back_up=back_up"], 1,
        "E306 [unknown-override] --set back_up: the value uses 'back_up', the param it replaces"),
    row("convert-cr-only-yaml", ["convert", "{cr.yaml}", "--to", "etr"], 0, "# a comment\ntarget 10 s"),
    row("convert-line-separator-comment", ["convert", "{ls.etr}", "--to", "yaml"], 0,
        "# a ? comment\ntarget: 10 s  # x ? y"),
    row("convert-yaml-ending-in-spaces", ["convert", "{eofspaces.yaml}", "--to", "etr"], 0, "}\n# c"),
    row("convert-profile-twice", ["convert", "{twoprofiles.etr}", "--to", "yaml"], 1,
        "two of the profiles are named 'p'"),
    row("set-self-plus", ["sim", "{short}", "--set", "back_up=back_up + 1 mm"], 1,
        "--set back_up: the value uses 'back_up'"),
    row("div-zero-lint", ["lint", "{div0.etr}"], 1,
        "div0.etr:11:23: E307 [bad-arithmetic] division by zero: the divisor 'distance - distance'"),
    row("div-zero-run", ["sim", "{div0run.etr}"], 0, "failure: run_error at 0.00 s section go state go"),
    row("div-zero-run-json", ["sim", "{div0run.etr}", "--json"], 0,
        'div0run.etr:11:11",\n    "detail": "division by zero: the divisor became 0 during the run"'),
]


def expand(args: list[str], files: dict[str, Path], out: Path) -> list[str]:
    values = {**{k: str(v) for k, v in files.items()}, "short": str(SHORT), "out": str(out)}
    return [re.sub(r"\{([\w./]+)\}", lambda m: values[m.group(1)], a) for a in args]


@pytest.mark.parametrize(("args", "code", "fragment"), CASES)
def test_hostile_input(args: list[str], code: int, fragment: str, hostile: dict[str, Path],
                       tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    out.mkdir()
    got: Outcome = run_cli(expand(args, hostile, out), capsys)
    assert "Traceback" not in got.text
    assert "etrobo-dsl: internal error" not in got.text, got.text
    assert got.code == code, got.text
    assert fragment in got.text, got.text
    assert sorted(p.name for p in out.rglob("*")) == []
