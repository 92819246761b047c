"""The experiment scripts of examples/experiments/ run end to end (one trial per setting)."""

from __future__ import annotations

import importlib
import json
import sys
from pathlib import Path

import pytest

from trials_support import needs_sim

pytestmark = needs_sim

EXPERIMENTS = Path(__file__).resolve().parents[2] / "examples" / "experiments"
SCRIPTS = sorted(p.stem for p in EXPERIMENTS.glob("*.py") if not p.name.startswith("_"))


def test_every_seed_experiment_has_a_script() -> None:
    assert SCRIPTS == ["barcode_offset", "figure_l_backup", "line_return", "right_angle_parking",
                       "shinkansen_wait"]


@pytest.mark.parametrize("name", SCRIPTS)
def test_experiment_script_runs_and_writes_its_table(name: str, tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.syspath_prepend(str(EXPERIMENTS))
    module = importlib.import_module(name)
    exp = module.EXPERIMENT
    from _harness import run_experiment

    code = run_experiment(exp, ["--n", "1", "--workers", "1", "--out-dir", str(tmp_path)])
    assert code == 0, capsys.readouterr().err
    table = (tmp_path / f"{name}.md").read_text()
    assert table.startswith(f"### {exp.title}") and "| seed |" in table
    doc = json.loads((tmp_path / f"{name}.json").read_text())
    assert doc["n"] == 1 and doc["sections"] == [exp.section, "completed"]
    assert all(p["summary"]["errors"] == 0 for p in doc["points"])  # the trials really ran
    if exp.grid:
        assert (tmp_path / f"{name}.png").stat().st_size > 0
    sys.modules.pop(name, None)
