"""Course files: the shipped ones load and fit; bad files give errors with file and key."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.errors import CourseError
from etrobo_dsl.sim import Simulator, load_course, shipped_courses

SMALL = ("straight", "oval", "circle", "s_curve", "step", "barcode", "grid", "figure_l", "train")


def test_all_courses_are_shipped() -> None:
    assert set(shipped_courses()) >= {"R", "L", *SMALL}


@pytest.mark.parametrize("name", ["R", "L", *SMALL])
def test_course_lines_lie_on_the_mat(name: str) -> None:
    c = load_course(name)
    pts, _ = c.line.samples(10.0)
    w, h = c.mat_mm
    assert (pts[:, 0] > 100).all() and (pts[:, 0] < w - 100).all()
    assert (pts[:, 1] > 100).all() and (pts[:, 1] < h - 100).all()


def test_goal_is_reachable_in_the_seed_budgets() -> None:
    # REQ02: R <= 45 s, L <= 80 s at ~0.73 m/s top speed -> at most ~25 m / ~40 m of line
    r, l_ = load_course("R"), load_course("L")
    assert [g.name for g in r.gates] == ["first_gate_R", "goal"]
    assert r.gate("goal").s_mm <= 25_000 and l_.gate("goal").s_mm <= 40_000
    assert {s.name: s.bonus_s for s in r.sections} == {"figure_l": 10, "shinkansen": 30, "parallel_parking": 10}
    assert {s.name: s.bonus_s for s in l_.sections} == {"double_bridge": 20, "area_2": 65,
                                                       "right_angle_parking": 20}
    assert r.time_limit_s == l_.time_limit_s == 120


def test_unknown_course_lists_the_known_ones() -> None:
    with pytest.raises(CourseError) as info:
        load_course("Q")
    assert "unknown course 'Q'" in str(info.value) and "R" in str(info.value) and "oval" in str(info.value)


BAD = """
name: bad
mat: {width_mm: 1000, height_mm: 1000}
line:
  start: {x_mm: 100, y_mm: 500, heading_deg: 0}
  path: [{straight: 500}]
boards:
  - {name: b, height_mm: tall, rect: {length_mm: 100, width_mm: 100}}
"""


@pytest.mark.parametrize("text, expected", [
    (BAD, "boards[0].height_mm: expected a number"),
    (BAD.replace("height_mm: tall", "hieght_mm: 10"), "boards[0].hieght_mm: unknown key"),
    (BAD.replace("[{straight: 500}]", "[{curve: 500}]"), "line.path[0]: unknown piece 'curve'"),
    (BAD.replace("name: bad", "name: bad\nname: again"), "duplicate key 'name'"),
    (BAD.replace("mat:", "on: 1\nmat:"), "is not a string"),
    ("- just a list", "must be a mapping"),
])
def test_malformed_course_names_file_and_key(tmp_path: Path, text: str, expected: str) -> None:
    p = tmp_path / "bad.yaml"
    p.write_text(text, encoding="utf-8")
    with pytest.raises(CourseError) as info:
        load_course(str(p))
    assert str(p) in str(info.value) and expected in str(info.value)


def test_unknown_randomize_key_is_refused() -> None:
    from etrobo_dsl.errors import UsageError

    with pytest.raises(UsageError, match="unknown randomize key"):
        Simulator("straight", randomize=("weather",))


def test_the_documented_example_course_loads_and_fits(tmp_path: Path) -> None:
    doc = (Path(__file__).resolve().parents[2] / "docs" / "courses.md").read_text(encoding="utf-8")
    start = doc.index("```yaml\nname: my_step") + len("```yaml\n")
    p = tmp_path / "my_step.yaml"
    p.write_text(doc[start:doc.index("```", start)], encoding="utf-8")
    c = load_course(str(p))
    pts, _ = c.line.samples(10.0)
    assert (pts[:, 1] < c.mat_mm[1] - 200).all()
    assert [b.name for b in c.boards] == ["step"] and c.gate("goal").s_mm == 1900
