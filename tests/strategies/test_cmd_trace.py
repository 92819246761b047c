"""``etrobo-dsl trace`` on the seed strategies: every spec covered, in every format."""

from __future__ import annotations

import csv
import io
import subprocess
import sys
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
STRATS = [str(ROOT / "strategies" / "r_course.etr"), str(ROOT / "strategies" / "l_course.etr")]
REQS = str(ROOT / "strategies" / "requirements.yaml")


def _trace(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["trace", *args])
    out, err = capsys.readouterr()
    return code, out, err


def test_every_seed_spec_has_an_element_a_mechanism_and_a_class(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _trace(capsys, *STRATS, "--requirements", REQS, "--format", "csv", "--strict")
    assert code == 0, err
    rows = list(csv.DictReader(io.StringIO(out)))
    assert len(rows) == 33
    for row in rows:
        assert row["strategy elements"] and row["strategy elements"] != "NOT COVERED", row["spec"]
        assert row["mechanisms"] != "-", row["spec"]
        assert "unregistered" not in row["implementation"], row
        assert row["implementation"].startswith("etrobo_dsl.mechanisms."), row
    by_id = {r["spec"]: r for r in rows}
    assert "seed_r_course: machine figure_l / state back" in by_id["REQ01-11"]["strategy elements"]
    assert "etrobo_dsl.mechanisms.running.drive.Drive" in by_id["REQ01-11"]["implementation"]
    assert "barcode reading (read_barcode)" in by_id["REQ01-05"]["mechanisms"]
    assert "battery compensation" in by_id["REQ03-05"]["mechanisms"]
    assert err == ""


def test_markdown_and_html(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, out, _ = _trace(capsys, *STRATS, "-r", REQS)
    assert code == 0
    assert "## REQ02 Run the R course in 45 s and the L course in 80 s" in out
    assert "33/33 specs covered." in out
    page = tmp_path / "matrix.html"
    code, out, _ = _trace(capsys, *STRATS, "-r", REQS, "-f", "html", "-o", str(page))
    assert code == 0 and out == ""
    assert "<td>REQ01-21</td>" in page.read_text(encoding="utf-8")


def test_one_course_leaves_the_other_courses_specs_uncovered(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _trace(capsys, STRATS[0], "-r", REQS, "--strict")
    assert code == 1
    assert "REQ01-01 is not covered" in err  # the double bridge is on the L course
    code, _, _ = _trace(capsys, STRATS[0], "-r", REQS)
    assert code == 0  # without --strict the gaps are warnings


def test_unknown_id_is_an_error_with_its_location(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    strat = tmp_path / "s.etr"
    strat.write_text("strategy s\nplan {\n  section a { do line_trace(edge=left) "
                     "until distance >= 1 m req REQ09-01 }\n}\n", encoding="utf-8")
    code, _, err = _trace(capsys, str(strat), "-r", REQS, "--strict")
    assert code == 1
    assert "unknown requirement id REQ09-01" in err and f"{strat}:3:" in err


def test_missing_files_exit_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, _, err = _trace(capsys, STRATS[0], "-r", str(tmp_path / "none.yaml"))
    assert code == 2 and "no such requirements file" in err
    code, _, err = _trace(capsys, str(tmp_path / "none.etr"), "-r", REQS)
    assert code == 2 and "no such file" in err


def test_trace_never_imports_the_simulator() -> None:
    script = ("import sys\nfrom etrobo_dsl.cli.main import main\n"
              f"code = main(['trace', {STRATS[0]!r}, '-r', {REQS!r}, '-f', 'csv'])\n"
              "bad = [m for m in sys.modules if m.startswith(('etrobo_dsl.sim', 'pymunk'))]\n"
              "sys.stderr.write(repr(bad))\nraise SystemExit(code if not bad else 9)\n")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
