"""The commands as real processes (``python -m etrobo_dsl``): what the user sees,
including what the interpreter itself prints at exit, Ctrl-C, and the help texts."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import COMMANDS
from etrobo_dsl.tracefile import load_trace

from .conftest import ROOT, SHORT, run_process


@pytest.mark.parametrize(("args", "code", "fragment"), [
    pytest.param(["lint", "{garbage.etr}"], 1, "not UTF-8", id="lint-binary"),
    pytest.param(["sim", "{adir}"], 2, "it is a directory", id="sim-directory"),
    pytest.param(["plot", "{other.npz}"], 2, "not an etrobo-dsl trace file", id="plot-not-a-trace"),
    pytest.param(["convert", "{list.yaml}", "--to", "toml"], 2, "invalid choice", id="convert-toml"),
    pytest.param([], 2, "usage: etrobo-dsl", id="no-command"),
    # a closed port on loopback: refused at once, no traffic leaves the machine
    pytest.param(["run", "examples/01_line_trace.etr", "--device", "nxt", "--address", "127.0.0.1:9"], 2,
                 "no NXT brick found at 127.0.0.1:9", id="run-nxt-bad-address"),
])
def test_process_bad_input(args: list[str], code: int, fragment: str, bad: dict[str, Path]) -> None:
    import re

    argv = [re.sub(r"\{([\w.]+)\}", lambda m: str(bad[m.group(1)]), a) for a in args]
    got = run_process(argv)
    assert "Traceback" not in got.text, got.text
    assert got.code == code, got.text
    assert fragment in got.text


def test_version_and_help_exit_zero() -> None:
    got = run_process(["--version"])
    assert got.code == 0 and got.out.startswith("etrobo-dsl ")
    got = run_process(["--help"])
    assert got.code == 0
    for name in COMMANDS:  # every command is listed with its one-line help
        assert f"    {name}" in got.out
    assert "COMMAND --help" in got.out


def test_lint_does_not_import_the_simulator() -> None:
    """The linter's promise (issue 2): no numpy, no pymunk, no matplotlib for a lint."""
    code = ("import sys; from etrobo_dsl.cli.main import main; "
            "rc = main(['lint', 'examples/01_line_trace.etr', 'strategies/l_course.yaml']); "
            "heavy = sorted(m for m in sys.modules if m.split('.')[0] in "
            "('numpy', 'pymunk', 'matplotlib', 'pandas', 'dask')); "
            "print('HEAVY', heavy); sys.exit(rc)")
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "HEAVY []" in proc.stdout


def _strategies(tmp: Path, count: int) -> list[str]:
    """``count`` copies of a lap of the oval: together they run far longer than it takes
    to start the process, so the Ctrl-C lands in the middle of a run."""
    text = SHORT.read_text(encoding="utf-8").replace("course straight", "course oval")
    text = text.replace("course_distance >= 500 mm", "course_distance >= 60000 mm")
    paths = []
    for i in range(count):
        path = tmp / f"lap{i}.etr"
        path.write_text(text, encoding="utf-8")
        paths.append(str(path))
    return paths


def test_ctrl_c_during_sim_exits_130_and_leaves_no_half_written_trace(tmp_path: Path) -> None:
    strategies = _strategies(tmp_path, 12)
    out = tmp_path / "outputs"
    out.mkdir()
    proc = subprocess.Popen([sys.executable, "-m", "etrobo_dsl", "sim", *strategies,
                             "--trace", str(out / "t.npz")],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # past the interpreter's own start-up (whose Ctrl-C handling is Python's), into a run
    time.sleep(2.5)
    assert proc.poll() is None, "the runs ended before they could be interrupted"
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stdout + stderr
    assert "Traceback" not in stdout + stderr
    assert "interrupted" in stderr
    written = sorted(out.iterdir())
    assert len(written) < len(strategies)
    for path in written:  # the runs that finished wrote whole traces; no temporary file
        assert path.suffix == ".npz" and not path.name.startswith(".")
        assert len(load_trace(path)) > 0


@pytest.mark.parametrize("args", [["sim", str(SHORT)], ["primitives"], ["rule", "--markdown"]],
                         ids=["sim", "primitives", "rule-markdown"])
def test_a_closed_pipe_ends_quietly(args: list[str]) -> None:
    """``etrobo-dsl ... | head -1``: the reader goes away; exit 0 and no traceback."""
    proc = subprocess.Popen([sys.executable, "-m", "etrobo_dsl", *args], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    proc.stdout.close()  # the reader is gone before the first line is written
    _out, err = proc.communicate(timeout=60)
    assert "Traceback" not in err and "Exception ignored" not in err, err
    assert proc.returncode == 0, err
