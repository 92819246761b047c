"""Shared pieces of the CLI tests: a folder of bad inputs, and two ways to run a command.

``run_cli`` calls :func:`etrobo_dsl.cli.main.main` in this process (fast: most of the
table); ``run_process`` starts ``python -m etrobo_dsl`` (what a user types: the
interpreter's own output, signals and exit status included).
"""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "data"
#: the short strategy the sim-based tests run (straight course, ~2 s simulated)
SHORT = DATA / "short.etr"


@dataclass(frozen=True)
class Outcome:
    """What a command did: exit code and the two streams."""

    code: int
    out: str
    err: str

    @property
    def text(self) -> str:
        return self.out + self.err


def run_cli(args: list[str], capsys: pytest.CaptureFixture[str]) -> Outcome:
    """Run ``etrobo-dsl ARGS`` in process; the cwd is the repository root."""
    from etrobo_dsl.cli.main import main

    capsys.readouterr()
    old = os.getcwd()
    os.chdir(ROOT)
    try:
        code = main(args)
    finally:
        os.chdir(old)
    got = capsys.readouterr()
    return Outcome(code, got.out, got.err)


def run_process(args: list[str], timeout: float = 120.0, **kwargs: object) -> Outcome:
    """Run ``python -m etrobo_dsl ARGS`` as a real process from the repository root."""
    env = {**os.environ, "PYTHONWARNINGS": "default"}
    env.pop("ETROBO_DSL_DEBUG", None)
    proc = subprocess.run([sys.executable, "-m", "etrobo_dsl", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=timeout, **kwargs)  # type: ignore[call-overload]
    return Outcome(proc.returncode, proc.stdout, proc.stderr)


def _write_bad_inputs(root: Path) -> dict[str, Path]:
    """Every kind of bad input a stranger might hand a command."""
    garbage = bytes(range(256))[::-1] * 3  # not UTF-8, not YAML, not a zip
    files: dict[str, Path] = {}

    def put(name: str, content: bytes | str) -> Path:
        path = root / name
        if isinstance(content, str):
            path.write_text(content, encoding="utf-8")
        else:
            path.write_bytes(content)
        files[name] = path
        return path

    put("empty.etr", "")
    put("empty.yaml", "")
    put("garbage.etr", garbage)
    put("garbage.yaml", garbage)
    put("list.yaml", "- strategy\n- oval\n")
    good = (ROOT / "examples" / "01_line_trace.etr").read_text(encoding="utf-8")
    lines = good.rstrip("\n").split("\n")
    # a syntax error on the very last line: the closing brace of `plan` is mangled
    assert lines[-1] == "}"
    put("lasterr.etr", "\n".join(lines[:-1] + ["} }"]) + "\n")
    put("badrobot.etr", good.replace("robot nxtrike", "robot nosuchbot"))
    put("badsyntax_course.yaml", "name: x\nline: [1, 2\n")
    put("not_a_trace.npz", "this is text, not a trace\n")
    put("afile", "a plain file, used as if it were a folder\n")
    other = root / "other.npz"
    np.savez(other, a=np.arange(3))  # a real .npz that is not a trace
    files["other.npz"] = other
    (root / "copy").mkdir()
    files["copy/short.etr"] = put("copy/short.etr", SHORT.read_text(encoding="utf-8"))
    (root / "adir").mkdir()
    files["adir"] = root / "adir"
    files["missing.etr"] = root / "missing.etr"
    files["missing.npz"] = root / "missing.npz"
    return files


@pytest.fixture(scope="session")
def bad(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """name -> path of the bad inputs (``missing.*`` do not exist)."""
    return _write_bad_inputs(tmp_path_factory.mktemp("bad_inputs"))


@pytest.fixture(scope="session")
def good_trace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real trace of the short strategy (one simulated run, shared by the session)."""
    from etrobo_dsl.simulate import simulate

    path = tmp_path_factory.mktemp("trace") / "short.npz"
    simulate(str(SHORT), trace_path=str(path))
    assert path.is_file()
    return path
