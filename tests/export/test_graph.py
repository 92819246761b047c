"""State-machine diagrams: markers, actions, `event [guard] / effect` labels, timeouts,
machine-level transitions, in both diagram languages and from both syntaxes."""

from __future__ import annotations

from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main

lang = pytest.importorskip("etrobo_dsl.lang")

ETR = """strategy demo
plan { run m() }
machine m {
  initial approach
  on wheel_stall(for=2 s) -> escape
  state approach {
    entry stop()
    do line_trace(edge=left, speed=50 %)
    on t_junction if distance > 100 mm -> back / stop()
    timeout 8 s -> escape
  }
  state back { do drive(left=-30 %, right=-30 %, distance=15 mm) on done -> finish }
  state escape { do escape() on done -> finish }
  final finish
}
"""


@pytest.fixture(params=["etr", "yaml"])
def strategy_file(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    strategy = lang.load_text(ETR, "g.etr").strategy
    assert strategy is not None
    if request.param == "etr":
        text = ETR
    else:
        text = lang.to_yaml(strategy)
    path = tmp_path / f"g.{request.param}"
    path.write_text(text)
    return str(path)


def test_mermaid(strategy_file: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["graph", strategy_file]) == 0
    out = capsys.readouterr().out
    assert out.startswith("stateDiagram-v2\n")
    assert "[*] --> s_approach" in out and "s_finish --> [*]" in out
    assert "s_approach --> s_back : t_junction [distance > 100 mm] / stop()" in out
    assert "s_approach --> s_escape : after 8 s" in out
    assert "s_back --> s_escape : wheel_stall(for=2 s) (any state)" in out
    assert "s_approach : entry / stop()" in out
    assert "s_approach : do / line_trace(edge=left, speed=50 %)" in out


def test_dot(strategy_file: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["graph", strategy_file, "--format", "dot", "--machine", "m"]) == 0
    out = capsys.readouterr().out
    assert out.startswith('digraph "demo" {')
    assert '"m.__initial" -> "m.approach";' in out
    assert '"m.finish" [shape=doublecircle' in out
    assert '"m.approach" -> "m.back" [label="t_junction [distance > 100 mm] / stop()"];' in out
    assert '"m.back" -> "m.escape" [label="wheel_stall(for=2 s)", style=dashed];' in out
    assert out.rstrip().endswith("}")


def test_unknown_machine_is_a_usage_error(strategy_file: str,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["graph", strategy_file, "--machine", "mm"]) == 2
    assert "did you mean 'm'?" in capsys.readouterr().err
    assert main(["graph", strategy_file, "--machine", "xyz"]) == 2
    assert "machines: m" in capsys.readouterr().err


def test_broken_file_prints_diagnostics(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "b.etr"
    path.write_text("strategy demo\nmachine m {\n")
    assert main(["graph", str(path)]) == 1
    assert "E001" in capsys.readouterr().err
