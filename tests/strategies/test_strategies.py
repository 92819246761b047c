"""The seed strategies: lint clean against the requirements, YAML twins equal IR."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.lang import load_file

ROOT = Path(__file__).resolve().parents[2]
STRATEGIES = ROOT / "strategies"
COURSES = ("r_course", "l_course")


def test_lint_clean_against_the_seed_requirements(capsys: pytest.CaptureFixture[str]) -> None:
    files = [str(STRATEGIES / f"{c}.{ext}") for c in COURSES for ext in ("etr", "yaml")]
    code = main(["lint", *files, "--requirements", str(STRATEGIES / "requirements.yaml")])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "warning" not in out.lower(), out


def test_lint_of_the_whole_folder_is_clean(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["lint", str(STRATEGIES)])
    out = capsys.readouterr().out
    assert code == 0, out


@pytest.mark.parametrize("course", COURSES)
def test_yaml_twin_gives_equal_ir(course: str) -> None:
    text = load_file(STRATEGIES / f"{course}.etr")
    yaml = load_file(STRATEGIES / f"{course}.yaml")
    assert text.ok and yaml.ok, (text.diagnostics, yaml.diagnostics)
    assert text.strategy == yaml.strategy


@pytest.mark.parametrize("course, name", [("r_course", "R"), ("l_course", "L")])
def test_strategy_header(course: str, name: str) -> None:
    st = load_file(STRATEGIES / f"{course}.etr").strategy
    assert st is not None and st.course == name and st.robot == "nxtrike"
    # the seed's Advanced-PID settings: max/high/low per section kind
    limits = {}
    for prof in st.profiles:
        if prof.controller.func == "advanced_pid":
            limits[prof.name] = tuple(prof.controller.arg(k).value.value  # type: ignore[union-attr]
                                      for k in ("max", "high", "low"))
    assert limits == {"straight": (100, 100, 84), "curve": (80, 80, 32), "sharp": (65, 65, 26)}


@pytest.mark.parametrize("course", COURSES)
def test_yaml_twin_is_up_to_date(course: str) -> None:
    from tests.strategies.twins import yaml_twin

    committed = (STRATEGIES / f"{course}.yaml").read_text(encoding="utf-8")
    assert committed == yaml_twin(course), "run: python -m tests.strategies.twins"
