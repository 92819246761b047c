"""Rules that need more than a strategy text: robot files, overrides, requirements."""

from __future__ import annotations

from pathlib import Path

import pytest

from .cases import SYNTAXES, section
from etrobo_dsl.lint import LintConfig, lint_file, lint_paths

pytest.importorskip("etrobo_dsl.lang")


def _write(tmp: Path, name: str, text: str) -> str:
    path = tmp / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def _codes(report) -> list[str]:  # type: ignore[no-untyped-def]
    return [d.code for d in report.diagnostics]


@pytest.fixture
def robots(monkeypatch: pytest.MonkeyPatch) -> None:
    """Two extra robot profiles, as if shipped: no_sonar and narrow (steering +-30 deg)."""
    import etrobo_dsl.lint.context as context
    from etrobo_dsl.robot import RobotProfile

    extra = {"no_sonar": RobotProfile("no_sonar", {"limits": {"steer_limit_deg": 80,
                                                              "power_limit_pct": 100},
                                                   "sensors": ["light", "encoders"]}),
             "narrow": RobotProfile("narrow", {"limits": {"steer_limit_deg": 30,
                                                          "power_limit_pct": 100},
                                               "sensors": ["light", "encoders"]})}
    real = context.load_robot
    monkeypatch.setattr(context, "load_robot", lambda name: extra.get(name) or real(name))


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_missing_sensor(tmp_path: Path, syntax: str, robots: None) -> None:
    bad = _write(tmp_path, f"bad.{syntax}", section(syntax, "stop()", "train_passed",
                                                    header={"robot": "no_sonar"}))
    good = _write(tmp_path, f"good.{syntax}", section(syntax, "stop()", "train_passed",
                                                      header={"robot": "nxtrike"}))
    assert "E108" in _codes(lint_file(bad, config=LintConfig()))
    assert "E108" not in _codes(lint_file(good, config=LintConfig()))


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_robot_limits_come_from_the_profile(tmp_path: Path, syntax: str, robots: None) -> None:
    do = "drive(steer=55 deg, left=30 %, right=30 %, distance=10 mm)"
    narrow = _write(tmp_path, f"n.{syntax}", section(syntax, do, "done",
                                                     header={"robot": "narrow"}))
    wide = _write(tmp_path, f"w.{syntax}", section(syntax, do, "done"))
    (d,) = [d for d in lint_file(narrow, config=LintConfig()).diagnostics if d.code == "E305"]
    assert "-30 deg .. 30 deg" in d.message and "narrow" in d.message
    assert "E305" not in _codes(lint_file(wide, config=LintConfig()))


OVERRIDES = [
    (["bak_up=20mm"], "E306"),
    (["back_up=20s"], "E304"),
    (["back_up=20"], "E303"),
    (["back_up=40mm"], "E305"),
    (["back_up=20mm"], None),
]


@pytest.mark.parametrize("syntax", SYNTAXES)
@pytest.mark.parametrize("items,code", OVERRIDES)
def test_overrides_are_checked_like_defaults(tmp_path: Path, syntax: str, items: list[str],
                                             code: str | None) -> None:
    param = "15 mm range 0 mm .. 30 mm" if syntax == "etr" else None
    text = section(syntax, "drive(left=-30 %, right=-30 %, distance=back_up)", "done",
                   params={"back_up": param} if param else None)
    if syntax == "yaml":
        text = text.replace("plan:", "params:\n  back_up: {value: 15 mm, range: [0 mm, 30 mm]}"
                            "\nplan:")
    path = _write(tmp_path, f"s.{syntax}", text)
    report = lint_file(path, overrides=items, config=LintConfig())
    errors = [d.code for d in report.diagnostics if d.is_error]
    assert errors == ([code] if code else []), report.diagnostics
    if code == "E306":
        assert report.diagnostics[0].hint == "did you mean 'back_up'?"


REQS = """requirements:
  - id: REQ01
    text: Conquer Figure L
    groups:
      - name: Figure L
        specs:
          - id: REQ01-11
            text: Back up a fixed distance
          - id: REQ01-12
            text: Turn right 55 deg
"""


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_requirement_ids_and_coverage(tmp_path: Path, syntax: str) -> None:
    reqs = _write(tmp_path, "reqs.yaml", REQS)
    config = LintConfig(requirements=reqs)

    def strategy(name: str, req: str) -> str:
        text = section(syntax, "drive(left=-30 %, right=-30 %, distance=15 mm)", "done")
        if syntax == "etr":
            text = text.replace(" }\n}", f" req {req} }}\n}}")
        else:
            text += f"    req: [{req}]\n"
        return _write(tmp_path, f"{name}.{syntax}", text)

    bad = lint_file(strategy("bad", "REQ01-99"), config=config)
    (d,) = [d for d in bad.diagnostics if d.code == "E601"]
    assert "REQ01-99" in d.message and d.fixes and d.fixes[0].replacement in ("REQ01",
                                                                              "REQ01-11", "REQ01-12")
    good = lint_file(strategy("good", "REQ01-11"), config=config)
    assert "E601" not in _codes(good)
    # coverage counts over every file linted together and points into the requirements file
    reports = lint_paths([strategy("a", "REQ01-11")], config=config)
    uncovered = [d for r in reports for d in r.diagnostics if d.code == "W602"]
    assert [d.message.split()[2] for d in uncovered] == ["REQ01-12"]
    assert uncovered[0].span.file == reqs and uncovered[0].span.line == 9
    both = lint_paths([strategy("a", "REQ01-11"), strategy("b", "REQ01-12")], config=config)
    assert not [d for r in both for d in r.diagnostics if d.code == "W602"]


def test_bad_config_is_reported(tmp_path: Path) -> None:
    (tmp_path / "pyproject.toml").write_text(
        '[tool.etrobo-dsl]\nignore = ["X999"]\nseverity = { W210 = "fatal" }\nfoo = 1\n')
    path = _write(tmp_path, "s.etr", section("etr", "line_trace(edge=left)"))
    messages = [d.message for d in lint_file(path).diagnostics if d.code == "E902"]
    assert len(messages) == 3
    assert any("X999" in m for m in messages) and any("fatal" in m for m in messages)
    assert any("foo" in m for m in messages)


@pytest.mark.parametrize("syntax", SYNTAXES)
def test_time_limit_comes_from_the_course_file(tmp_path: Path, syntax: str) -> None:
    from etrobo_dsl.lint.context import course_time_limit, shipped_course_names

    if "R" not in shipped_course_names() or course_time_limit("R") is None:
        pytest.skip("course R with time_limit_s is not shipped")
    limit = course_time_limit("R")
    text = section(syntax, "line_trace(edge=left)",
                   header={"course": "R", "target": f"{limit + 10:g} s"})
    report = lint_file(_write(tmp_path, f"s.{syntax}", text), config=LintConfig())
    (d,) = [d for d in report.diagnostics if d.code == "E403"]
    assert "course 'R'" in d.message
