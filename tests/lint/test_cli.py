"""`etrobo-dsl lint` and `etrobo-dsl rule`, in process (exit codes, formats, discovery)
and once as a real process (no numpy/pymunk imported, no traceback on bad input)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from .cases import section
from etrobo_dsl.cli.main import main

pytest.importorskip("etrobo_dsl.lang")
ROOT = Path(__file__).resolve().parents[2]

CLEAN = section("etr", "line_trace(edge=left)")
BROKEN = section("etr", "line_trase(edge=left)")


def _files(tmp: Path) -> tuple[str, str]:
    good, bad = tmp / "good.etr", tmp / "bad.etr"
    good.write_text(CLEAN)
    bad.write_text(BROKEN)
    return str(good), str(bad)


def test_exit_codes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good, bad = _files(tmp_path)
    assert main(["lint", good]) == 0
    assert "All clean" in capsys.readouterr().out
    assert main(["lint", good, bad]) == 1
    out = capsys.readouterr().out
    assert f"{bad}:3:19: E101 [unknown-primitive]" in out
    assert main(["lint", str(tmp_path / "missing.etr")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["lint", good, "--select", "Q9"]) == 2
    assert main(["lint", "--format", "xml", good]) == 2


def test_warnings_alone_exit_zero(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "w.etr"
    path.write_text(section("etr", "line_trace(edge=left, profile=p)",
                            profiles={"p": "pid(kp=1.0)", "q": "pid(kp=2.0)"}))
    assert main(["lint", str(path)]) == 0
    assert "W110" in capsys.readouterr().out


def test_json_and_select(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _good, bad = _files(tmp_path)
    assert main(["lint", bad, "--format", "json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert [d["code"] for d in data] == ["E101"]
    assert main(["lint", bad, "--format", "json", "--ignore", "E1"]) == 0
    assert json.loads(capsys.readouterr().out) == []


def test_directory_discovery_skips_requirements_files(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    _files(tmp_path)
    (tmp_path / "requirements.yaml").write_text("requirements:\n  - id: R1\n    text: t\n")
    (tmp_path / "notes.txt").write_text("not a strategy")
    (tmp_path / "course.yaml").write_text("name: R\ntime_limit_s: 120\n")
    (tmp_path / "y.yaml").write_text(section("yaml", "line_trace(edge=left)"))
    assert main(["lint", str(tmp_path), "--format", "json"]) == 1
    paths = {Path(d["path"]).name for d in json.loads(capsys.readouterr().out)}
    assert paths == {"bad.etr"}
    # a shell glob passes the requirements file too; it is skipped, not linted as a strategy
    assert main(["lint", str(tmp_path / "requirements.yaml"), str(tmp_path / "y.yaml")]) == 0
    assert "All clean: 1 file checked." in capsys.readouterr().out


def test_set_and_requirements_options(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "s.etr"
    path.write_text(section("etr", "drive(left=-30 %, right=-30 %, distance=back_up)", "done",
                            params={"back_up": "15 mm"}))
    assert main(["lint", str(path), "--set", "back_up=2s", "--format", "json"]) == 1
    assert [d["code"] for d in json.loads(capsys.readouterr().out)] == ["E304"]
    assert main(["lint", str(path), "--requirements", str(tmp_path / "none.yaml")]) == 2


def test_rule_command(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["rule", "E205"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("E205 done-never-fires (error by default)")
    assert "Failing example (etr):" in out and "Passing example (yaml):" in out
    assert main(["rule", "unreachable-state"]) == 0
    assert "W210" in capsys.readouterr().out
    assert main(["rule", "E003"]) == 0
    assert "yaml-duplicate-key" in capsys.readouterr().out
    assert main(["rule", "unreachable-stat"]) == 2
    assert "did you mean 'unreachable-state'?" in capsys.readouterr().err
    assert main(["rule", "--list"]) == 0
    listing = capsys.readouterr().out.splitlines()
    assert any(line.startswith("E101  unknown-primitive") for line in listing)


def test_rules_doc_is_current(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["rule", "--markdown"]) == 0
    generated = capsys.readouterr().out
    current = (ROOT / "docs" / "rules.md").read_text(encoding="utf-8")
    assert generated == current, "docs/rules.md is stale: etrobo-dsl rule --markdown > docs/rules.md"


RUNNER = """
import sys
from etrobo_dsl.cli.main import main
code = main(sys.argv[1:])
heavy = sorted(m for m in ("numpy", "pymunk", "matplotlib", "dask") if m in sys.modules)
print("HEAVY:" + ",".join(heavy))
raise SystemExit(code)
"""


def test_lint_process_is_light_and_never_prints_a_traceback(tmp_path: Path) -> None:
    bad_yaml = tmp_path / "b.yaml"
    bad_yaml.write_text("strategy: [\n  on: {{{\n")
    garbage = tmp_path / "g.etr"
    garbage.write_bytes(b"\xff\xfe machine {{{ state")
    good, _bad = _files(tmp_path)
    for path, code in ((good, 0), (str(bad_yaml), 1), (str(garbage), 1)):
        proc = subprocess.run([sys.executable, "-c", RUNNER, "lint", path], capture_output=True,
                              text=True, timeout=60, cwd=tmp_path)
        assert proc.returncode == code, proc.stdout + proc.stderr
        assert "Traceback" not in proc.stdout + proc.stderr
        assert "HEAVY:\n" in proc.stdout, proc.stdout
    proc = subprocess.run([sys.executable, "-m", "etrobo_dsl", "lint", good],
                          capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert proc.returncode == 0 and "All clean" in proc.stdout
