"""The requirements file loader: ids, specs, and errors with file:line."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.requirements import RequirementsError, is_requirements_file, load_requirements

ROOT = Path(__file__).resolve().parents[2]
GOOD = """# comment
requirements:
  - id: REQ01
    text: Conquer all six difficult sections
    reason: bonus
    explanation: realise each strategy
    groups:
      - name: Conquer the double bridge
        specs:
          - id: REQ01-01
            text: Detect the bridge
          - id: REQ01-02
            text: Trace on the bridge
  - id: REQ02
    text: Fast
    specs:
      - id: REQ02-01
        text: Gate R within 20 s
"""


def test_loads_ids_specs_and_groups(tmp_path: Path) -> None:
    path = tmp_path / "r.yaml"
    path.write_text(GOOD)
    reqs = load_requirements(path)
    assert reqs.ids == {"REQ01", "REQ01-01", "REQ01-02", "REQ02", "REQ02-01"}
    assert [(s.id, s.parent, s.group) for s in reqs.specs] == [
        ("REQ01-01", "REQ01", "Conquer the double bridge"),
        ("REQ01-02", "REQ01", "Conquer the double bridge"), ("REQ02-01", "REQ02", None)]
    assert reqs.get("REQ01").reason == "bonus"  # type: ignore[union-attr]
    assert reqs.get("REQ01-02").text == "Trace on the bridge"  # type: ignore[union-attr]
    assert reqs.get("NOPE") is None
    assert reqs.specs[0].span.line == 10
    assert is_requirements_file(path)


BAD = [
    ("requirements:\n  - id: R1\n    txt: x\n", 3, "unknown key 'txt'"),
    ("requirements:\n  - id: R1\n    text: a\n  - id: R1\n    text: b\n", 4, "duplicate id 'R1'"),
    ("requirements:\n  - text: a\n", 2, "needs 'id'"),
    ("requirements: {a: 1}\n", 1, "must be a list"),
    ("requirements:\n  - id: [R1\n", 3, "not valid YAML"),
    ("strategy: x\n", 1, "unknown key 'strategy'"),
]


@pytest.mark.parametrize("text,line,message", BAD)
def test_errors_carry_file_and_line(tmp_path: Path, text: str, line: int, message: str) -> None:
    path = tmp_path / "r.yaml"
    path.write_text(text)
    with pytest.raises(RequirementsError) as info:
        load_requirements(path)
    assert f"{path}:{line}:" in str(info.value) and message in str(info.value)


def test_missing_file_is_a_usage_error(tmp_path: Path) -> None:
    with pytest.raises(RequirementsError) as info:
        load_requirements(tmp_path / "none.yaml")
    assert info.value.exit_code == 2


def test_shipped_requirements_file_loads() -> None:
    path = ROOT / "strategies" / "requirements.yaml"
    if not path.exists():
        pytest.skip("no shipped requirements file")
    reqs = load_requirements(path)
    assert {"REQ01", "REQ02", "REQ03", "REQ01-11"} <= reqs.ids
    assert not is_requirements_file(ROOT / "pyproject.toml")
