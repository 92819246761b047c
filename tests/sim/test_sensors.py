"""Sonar, train, light sensor and barcode rendering."""

from __future__ import annotations

from pathlib import Path

from etrobo_dsl.sim import Simulator, load_course
from tests.sim.drive import drive

TRAIN_ON_LINE = """
name: train_stop
mat: {width_mm: 3200, height_mm: 1600}
line:
  start: {x_mm: 200, y_mm: 500, heading_deg: 0}
  path: [{straight: 2600}]
start: {at_s_mm: START}
train:
  track: {frame: {x_mm: 1500, y_mm: 600, heading_deg: 90}, straight_mm: 300, radius_mm: 250}
  speed_mm_s: 320
sections:
  - {name: shinkansen, kind: shinkansen, bonus_s: 30, penalty_s: 30, at_s_mm: 850, exit_s_mm: 1900,
     clear: {no_contact: train}}
"""


def _course(tmp_path: Path, start_s: float) -> str:
    p = tmp_path / "train_stop.yaml"
    p.write_text(TRAIN_ON_LINE.replace("START", str(start_s)), encoding="utf-8")
    return str(p)


def test_sonar_sees_the_train_and_respects_its_period(tmp_path: Path) -> None:
    # the robot stands with its rear axle 450 mm before the first track (s 1050), facing it
    sim = Simulator(_course(tmp_path, 600))
    values, changes = [], []
    for _ in range(int(8.0 / sim.period_s)):
        r = sim.read()
        if values and r.sonar_cm != values[-1]:
            changes.append(r.t_s)
        values.append(r.sonar_cm)
        sim.write(0, 0, 0)
        sim.sync()
    seen = [v for v in values if v < 255]
    # sonar 240 mm ahead of the rear axle (s 840); the track at s 1050, the train 80 mm wide
    assert seen and 12 <= min(seen) <= 25
    gaps = [b - a for a, b in zip(changes, changes[1:])]
    assert gaps and min(gaps) >= 0.040 - 1e-9  # robot profile: 40 ms sonar period (>= 15 ms)


def test_train_contact_is_detected_and_penalised(tmp_path: Path) -> None:
    sim = Simulator(_course(tmp_path, 830))
    drive(sim, 30, 30, 0, 0.3)  # into the section, body across the first track (s 1050)
    drive(sim, 0, 0, 0, 8.0)
    assert "train" in sim.truth.contacts
    sec = sim.score()["sections"][0]
    assert not sec["cleared"] and sec["why"] == "touched the train" and sec["bonus_s"] == -30


def test_light_reads_black_on_the_line_and_white_beside_it() -> None:
    sim = Simulator("straight")
    on_line = sim.read().light_raw  # the sensor starts on the line centre
    assert on_line >= 585
    white = sim.calibration_sample("white")
    assert 535 <= white <= 550


def test_barcode_bits_are_painted_from_the_layout() -> None:
    course = load_course("barcode")
    sim = Simulator(course)
    bc = course.barcodes[0]
    bits = course.barcode_bits(bc)
    assert bits == (1, 0, 1, 1, 1, 0, 0, 1, 0, 1)  # start, 01 11 00 10, stop
    for i, bit in enumerate(bits):
        x, y = bc.frame.point((i + 0.5) * bc.bit_mm, 0)
        assert (sim.raster.at(x, y) < 60) == bool(bit)


def test_layout_override_moves_obstacles_and_barcode() -> None:
    sim = Simulator("L", layout=(0, 0, 3, 3))
    assert sim.course.layout == (0, 0, 3, 3)
    assert sim.course.barcode_bits(sim.course.barcodes[0])[1:9] == (0, 0, 0, 0, 1, 1, 1, 1)


BOX_ON_LINE = """
name: box
mat: {width_mm: 3000, height_mm: 1000}
line:
  start: {x_mm: 300, y_mm: 500, heading_deg: 0}
  path: [{straight: 2000}]
obstacles:
  - {name: box, frame: {at_s_mm: 1000}, rect: {length_mm: 80, width_mm: 80}}
sections:
  - {name: area, kind: area, bonus_s: 65, at_s_mm: 500, exit_s_mm: 1500, clear: {no_contact: obstacles}}
"""


def test_obstacle_blocks_the_robot_and_loses_the_bonus(tmp_path: Path) -> None:
    p = tmp_path / "box.yaml"
    p.write_text(BOX_ON_LINE, encoding="utf-8")
    sim = Simulator(str(p))
    drive(sim, 50, 50, 0, 3.0)
    first = sim.read().enc_left_deg
    drive(sim, 50, 50, 0, 0.5)
    assert sim.read().enc_left_deg == first  # stalled against the block
    assert sim.truth.contacts == ("box",)
    sec = sim.score()["sections"][0]
    assert not sec["cleared"] and "touched obstacle box" in sec["why"]
    # the sonar saw the block before the contact
    assert sim.read().sonar_cm < 10


def test_sonar_sees_area_two_obstacles() -> None:
    # row 1 (130 mm left of the entry line): column 0's block ~55 cm ahead, inside the beam;
    # row 0 (390 mm left): only the far edge of the beam grazes column 3 (~1.4 m)
    near = Simulator("grid", layout=(1, 1, 1, 1))
    far = Simulator("grid", layout=(0, 0, 0, 0))
    for sim in (near, far):
        drive(sim, 0, 0, 0, 0.1)
    assert 40 <= near.read().sonar_cm <= 70
    assert far.read().sonar_cm > 100


def test_layout_change_repaints_only_the_barcode_but_exactly() -> None:
    import numpy as np

    from etrobo_dsl.sim import raster as R

    course = load_course("barcode")
    fast = R.render(course, 8.0).as_array()
    img, _ = R._base(course, 8.0)
    img = img.copy()
    bc = course.barcodes[0]
    f, half = bc.frame, bc.width_mm / 2
    bits = course.barcode_bits(bc)
    total = bc.bit_mm * len(bits)
    R._fill_rect(img, (f.point(0, half), f.point(0, -half), f.point(total, -half), f.point(total, half)), 255)
    for i, bit in enumerate(bits):
        a, b = i * bc.bit_mm, (i + 1) * bc.bit_mm
        if bit:
            R._fill_rect(img, (f.point(a, half), f.point(a, -half), f.point(b, -half), f.point(b, half)), 0)
    full = np.clip(np.rint(R._box_blur(img, 4)), 0, 255).astype(np.uint8)
    assert np.array_equal(fast, full)


def test_touch_button_can_be_pressed() -> None:
    sim = Simulator("straight")
    assert sim.read().touch is False
    sim.press_touch(0.1)
    assert sim.read().touch is True
    drive(sim, 0, 0, 0, 0.12)
    assert sim.read().touch is False
