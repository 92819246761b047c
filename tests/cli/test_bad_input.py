"""Every command against the bad inputs a stranger hands it: the exit code, a fragment of
the message (with the location where there is one) and never a Python traceback.

Exit codes (docs/cli.md): 0 ok, 1 findings or a refused strategy, 2 usage or unreadable
input, 3 internal error. No bad input may reach 3: that is the "please report" path.

Placeholders in the argument lists: ``{NAME}`` is a file of the ``bad`` fixture
(``{missing.etr}``, ``{list.yaml}`` …), ``{trace}`` a real trace, ``{short}`` the short
strategy, ``{out}`` a fresh folder for outputs (it must stay empty: nothing half-written).
Rows marked xfail are problems in files owned by engineers still at work; the reason
names the file and what should happen (strict: they turn red once fixed, so the mark
is removed then).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest

from .conftest import SHORT, Outcome, run_cli

R = "strategies/r_course.etr"
L_YAML = "strategies/l_course.yaml"
REQS = "strategies/requirements.yaml"
EX1 = "examples/01_line_trace.etr"
TRIALS = ["-n", "2", "--workers", "1"]


def owner(reason: str) -> Any:
    """A row that fails today because of a file owned by another engineer."""
    return pytest.mark.xfail(reason=reason, strict=True)


def row(name: str, args: list[str], code: int, fragment: str, *marks: Any) -> Any:
    return pytest.param(args, code, fragment, id=name, marks=marks)


CASES = [
    # ----------------------------------------------------------------- top level
    row("top-unknown-command", ["lnit", EX1], 2, "did you mean 'lint'"),
    row("top-no-command", [], 2, "COMMAND"),
    row("courses-extra-arg", ["courses", "extra"], 2, "unrecognized arguments"),
    # ---------------------------------------------------------------------- lint
    row("lint-missing", ["lint", "{missing.etr}"], 2, "missing.etr: no such file"),
    row("lint-empty-dir", ["lint", "{adir}"], 2, "no strategy files"),
    row("lint-empty-etr", ["lint", "{empty.etr}"], 1, "empty.etr:1:1: E001"),
    row("lint-empty-yaml", ["lint", "{empty.yaml}"], 1, "empty.yaml:1:1: E009"),
    row("lint-binary-etr", ["lint", "{garbage.etr}"], 1, "garbage.etr:1:1: E001 [syntax-error] the file is not UTF-8"),
    row("lint-binary-yaml", ["lint", "{garbage.yaml}"], 1, "garbage.yaml:1:1: E002"),
    row("lint-yaml-list", ["lint", "{list.yaml}"], 1, "list.yaml:1:1: E006"),
    row("lint-error-last-line", ["lint", "{lasterr.etr}"], 1, "lasterr.etr:24:3: E001"),
    row("lint-unknown-robot", ["lint", "{badrobot.etr}"], 1, "badrobot.etr:5:7: E105"),
    row("lint-set-unknown-param", ["lint", R, "--set", "nope=3"], 1, "E306"),
    row("lint-set-wrong-unit", ["lint", R, "--set", "back_up=3s"], 1, "E304"),
    row("lint-set-out-of-range", ["lint", R, "--set", "back_up=99mm"], 1, "E305"),
    row("lint-set-no-equals", ["lint", R, "--set", "back_up"], 1, "expected NAME=VALUE"),
    row("lint-select-unknown", ["lint", R, "--select", "ZZZ"], 2, "matches no rule"),
    row("lint-format-unknown", ["lint", R, "--format", "xml"], 2, "invalid choice"),
    row("lint-requirements-list", ["lint", R, "--requirements", "{list.yaml}"], 2, "must be a mapping"),
    row("lint-requirements-binary", ["lint", R, "--requirements", "{garbage.yaml}"], 2,
        "cannot read requirements file"),
    row("lint-requirements-missing", ["lint", R, "--requirements", "{missing.etr}"], 2,
        "no such requirements file"),
    # ---------------------------------------------------------------------- rule
    row("rule-unknown-code", ["rule", "E999"], 2, "unknown rule 'E999'"),
    row("rule-near-name", ["rule", "syntax-eror"], 2, "did you mean 'syntax-error'"),
    row("rule-no-args", ["rule"], 2, "'etrobo-dsl rule --list' lists every rule"),
    # ----------------------------------------------------------------------- fmt
    row("fmt-check-yaml", ["fmt", "--check", L_YAML], 2, "fmt formats .etr files"),
    row("fmt-missing", ["fmt", "{missing.etr}"], 2, "no such file"),
    row("fmt-error-last-line", ["fmt", "{lasterr.etr}"], 1, "lasterr.etr:24:3: E001"),
    row("fmt-check-and-write", ["fmt", "--check", "--write", R], 2, "not allowed with"),
    row("fmt-binary-etr", ["fmt", "{garbage.etr}"], 1, "not UTF-8"),
    row("fmt-directory", ["fmt", "{adir}"], 2, "is a directory with no .etr files"),
    # ------------------------------------------------------------------- convert
    row("convert-to-toml", ["convert", R, "--to", "toml"], 2, "invalid choice: 'toml'"),
    row("convert-yaml-list", ["convert", "{list.yaml}", "--to", "etr"], 1, "list.yaml:1:1: E006"),
    row("convert-out-proc", ["convert", R, "--to", "yaml", "-o", "/proc/x.yaml"], 2, "cannot write"),
    row("convert-out-under-file", ["convert", R, "--to", "yaml", "-o", "{afile}/x.yaml"], 2,
        "cannot write"),
    row("convert-out-dir", ["convert", R, "--to", "yaml", "-o", "{out}"], 2, "cannot write"),
    row("convert-onto-input", ["convert", R, "--to", "etr", "-o", R], 2, "refusing to overwrite"),
    # -------------------------------------------------------------- schema/graph
    row("schema-out-proc", ["schema", "-o", "/proc/x.json"], 2, "cannot write"),
    row("schema-out-dir", ["schema", "-o", "{out}"], 2, "cannot write"),
    row("graph-unknown-machine", ["graph", R, "--machine", "nope"], 2, "no machine 'nope'"),
    row("graph-missing", ["graph", "{missing.etr}"], 2, "no such file"),
    row("graph-binary", ["graph", "{garbage.yaml}"], 1, "garbage.yaml:1:1: E002"),
    row("graph-format-png", ["graph", R, "--format", "png"], 2, "invalid choice"),
    row("primitives-unknown", ["primitives", "line_trac"], 2, "did you mean 'line_trace'"),
    # ----------------------------------------------------------------------- sim
    row("sim-missing", ["sim", "{missing.etr}"], 2, "missing.etr: no such file"),
    row("sim-directory", ["sim", "{adir}"], 2, "it is a directory"),
    row("sim-empty", ["sim", "{empty.etr}"], 1, "empty.etr:1:1: E001"),
    row("sim-binary", ["sim", "{garbage.yaml}"], 1, "garbage.yaml:1:1: E002"),
    row("sim-yaml-list", ["sim", "{list.yaml}"], 1, "list.yaml:1:1: E006"),
    row("sim-error-last-line", ["sim", "{lasterr.etr}"], 1, "lasterr.etr:24:3: E001"),
    row("sim-unknown-robot", ["sim", "{badrobot.etr}"], 1, "E105 [unknown-robot]"),
    row("sim-unknown-course", ["sim", "{short}", "--course", "X"], 2, "unknown course 'X'"),
    row("sim-course-binary", ["sim", "{short}", "--course", "{garbage.yaml}"], 2, "not UTF-8"),
    row("sim-course-bad-yaml", ["sim", "{short}", "--course", "{badsyntax_course.yaml}"], 2,
        "badsyntax_course.yaml:3:1: not valid YAML"),
    row("sim-course-list", ["sim", "{short}", "--course", "{list.yaml}"], 2, "must be a mapping"),
    row("sim-set-unknown-param", ["sim", "{short}", "--set", "nope=3"], 1, "E306"),
    row("sim-set-wrong-unit", ["sim", "{short}", "--set", "back_up=3s"], 1, "--set:1:9: E304"),
    row("sim-set-no-equals", ["sim", "{short}", "--set", "nope"], 1, "E010"),
    row("sim-seed-abc", ["sim", "{short}", "--seed", "abc"], 2, "invalid int value: 'abc'"),
    row("sim-seed-negative", ["sim", "{short}", "--seed", "-1"], 2, "--seed: must be 0 or more"),
    row("sim-same-stem-traces", ["sim", "{short}", "{copy/short.etr}", "--trace", "{out}/t.npz"], 2,
        "would both write"),
    row("sim-randomize-unknown", ["sim", "{short}", "--randomize", "bogus"], 2, "unknown randomize"),
    row("sim-trace-under-file", ["sim", "{short}", "--trace", "{afile}/t.npz"], 2,
        "cannot write the trace"),
    row("sim-trace-missing-dir", ["sim", "{short}", "--trace", "{out}/no/such/dir/t.npz"], 2,
        "does not exist"),
    row("sim-trace-proc", ["sim", "{short}", "--trace", "/proc/t.npz"], 2, "cannot write the trace"),
    row("sim-plot-proc", ["sim", "{short}", "--plot", "/proc/x.png"], 2, "cannot write the plot"),
    row("sim-plot-txt", ["sim", "{short}", "--plot", "{out}/x.txt"], 2, "cannot draw a txt file"),
    # --------------------------------------------------------------------- score
    row("score-missing", ["score", "{missing.etr}"], 2, "no such file"),
    row("score-yaml-list", ["score", "{list.yaml}", "{short}"], 1, "list.yaml:1:1: E006"),
    row("score-seed-negative", ["score", "{short}", "--seed", "-1"], 2, "must be 0 or more"),
    row("score-seed-abc", ["score", "{short}", "--seed", "x"], 2, "invalid int value"),
    # ---------------------------------------------------------------------- plot
    row("plot-missing", ["plot", "{missing.npz}"], 2, "not found"),
    row("plot-directory", ["plot", "{adir}"], 2, "is a directory"),
    row("plot-text-file", ["plot", "{not_a_trace.npz}", "-o", "{out}/x.png"], 2,
        "not an etrobo-dsl trace file"),
    row("plot-other-npz", ["plot", "{other.npz}", "-o", "{out}/x.png"], 2, "not an etrobo-dsl trace file"),
    row("plot-yaml", ["plot", "{list.yaml}", "-o", "{out}/x.png"], 2, "not an etrobo-dsl trace file"),
    row("plot-out-proc", ["plot", "{trace}", "-o", "/proc/x.png"], 2, "cannot write the plot"),
    row("plot-out-txt", ["plot", "{trace}", "-o", "{out}/x.txt"], 2, "cannot draw a txt file"),
    row("plot-out-under-file", ["plot", "{trace}", "-o", "{afile}/x.png"], 2, "is a file, not a folder"),
    row("plot-out-dir", ["plot", "{trace}", "-o", "{out}"], 2, "it is a directory"),
    row("plot-unknown-course", ["plot", "{trace}", "-o", "{out}/x.png", "--course", "X"], 2,
        "unknown course 'X'"),
    row("plot-course-binary", ["plot", "{trace}", "-o", "{out}/x.png", "--course", "{garbage.yaml}"], 2,
        "not UTF-8"),
    row("plot-dpi-zero", ["plot", "{trace}", "-o", "{out}/x.png", "--dpi", "0"], 2, "--dpi must be"),
    # -------------------------------------------------------------------- trials
    row("trials-negative-n", ["trials", "{short}", "-n", "-3"], 2, "-n must be at least 1"),
    row("trials-seed-abc", ["trials", "{short}", "--seed", "abc"], 2, "invalid int value: 'abc'"),
    row("trials-missing", ["trials", "{missing.etr}"], 2, "no such strategy file"),
    row("trials-yaml-list", ["trials", "{list.yaml}", *TRIALS], 1, "list.yaml:1:1: E006"),
    row("trials-workers-zero", ["trials", "{short}", "-n", "2", "--workers", "0"], 2, "--workers must be"),
    row("trials-set-no-equals", ["trials", "{short}", *TRIALS, "--set", "nope"], 2, "expected NAME=VALUE"),
    row("trials-set-unknown-param", ["trials", "{short}", *TRIALS, "--set", "nope=1mm"], 1, "E306"),
    row("trials-set-wrong-unit", ["trials", "{short}", *TRIALS, "--set", "back_up=3s"], 1, "E304"),
    row("trials-randomize-unknown", ["trials", "{short}", *TRIALS, "--randomize", "bogus"], 2,
        "unknown key 'bogus'"),
    row("trials-out-proc", ["trials", "{short}", *TRIALS, "--out", "/proc/t.jsonl"], 2,
        "cannot write results file"),
    row("trials-out-directory", ["trials", "{short}", *TRIALS, "--out", "{out}"], 2, "directory"),
    row("trials-resume-no-out", ["trials", "{short}", "--resume"], 2, "--resume needs --out"),
    row("trials-directory", ["trials", "{adir}"], 2, "directory"),
    row("trials-unknown-course", ["trials", "{short}", *TRIALS, "--course", "X"], 2, "unknown course 'X'"),
    row("trials-out-under-file", ["trials", "{short}", *TRIALS, "--out", "{afile}/x.jsonl"], 2,
        "is a file, not a folder"),
    row("trials-course-binary", ["trials", "{short}", *TRIALS, "--course", "{garbage.yaml}"], 2, "not UTF-8"),
    row("trials-unknown-robot", ["trials", "{badrobot.etr}", *TRIALS], 1, "E105 [unknown-robot]"),
    # --------------------------------------------------------------------- sweep
    row("sweep-no-grid", ["sweep", "{short}", *TRIALS], 2, "needs at least one --grid"),
    row("sweep-grid-no-equals", ["sweep", "{short}", *TRIALS, "--grid", "back_up"], 2, "expected NAME=VALUES"),
    row("sweep-grid-unknown-param", ["sweep", "{short}", *TRIALS, "--grid", "nope=1mm..2mm:1mm"], 1, "E306"),
    row("sweep-grid-wrong-unit", ["sweep", "{short}", *TRIALS, "--grid", "back_up=0s..1s:1s"], 1, "E304"),
    row("sweep-unknown-course", ["sweep", "{short}", *TRIALS, "--grid", "back_up=0mm..10mm:10mm",
                                 "--course", "X"], 2, "unknown course 'X'"),
    row("sweep-directory", ["sweep", "{adir}", "--grid", "back_up=0mm..10mm:10mm"], 2, "is a directory"),
    row("sweep-out-directory", ["sweep", "{short}", *TRIALS, "--grid", "back_up=0mm..10mm:10mm",
                                "--out", "{out}"], 2, "it is a directory"),
    row("sweep-grid-zero-step", ["sweep", "{short}", *TRIALS, "--grid", "back_up=0mm..9mm:0mm"], 2,
        "STEP must be positive"),
    # --------------------------------------------------------------------- trace
    row("trace-no-requirements", ["trace", R], 2, "--requirements"),
    row("trace-requirements-missing", ["trace", R, "-r", "{missing.etr}"], 2, "no such requirements file"),
    row("trace-requirements-list", ["trace", R, "-r", "{list.yaml}"], 2, "list.yaml:1:1"),
    row("trace-requirements-binary", ["trace", R, "-r", "{garbage.yaml}"], 2, "cannot read requirements"),
    row("trace-requirements-etr", ["trace", R, "-r", R], 2, "not valid YAML"),
    row("trace-strategy-list", ["trace", "{list.yaml}", "-r", REQS], 2, "list.yaml:1:1"),
    row("trace-out-proc", ["trace", R, "-r", REQS, "-o", "/proc/x.md"], 2, "cannot write"),
    row("trace-out-dir", ["trace", R, "-r", REQS, "-o", "{out}"], 2, "it is a directory"),
    row("trace-out-missing-dir", ["trace", R, "-r", REQS, "-o", "{out}/no/x.md"], 2, "does not exist"),
    # ----------------------------------------------------------------------- run
    row("run-device-unknown", ["run", EX1, "--device", "foo"], 2, "invalid choice: 'foo'"),
    row("run-missing", ["run", "{missing.etr}", "--device", "ev3dev"], 2, "no such file"),
    row("run-yaml-list", ["run", "{list.yaml}", "--device", "ev3dev"], 1, "list.yaml:1:1: E006"),
    row("run-unknown-robot", ["run", EX1, "--device", "ev3dev", "--robot", "nosuch"], 2,
        "unknown robot profile 'nosuch'"),
    row("run-profile-without-backend", ["run", EX1, "--device", "ev3dev"], 2, "no devices.ev3dev section"),
    row("run-trace-unwritable", ["run", "{short}", "--device", "ev3dev", "--robot", "ev3", "--rehearse",
                                 "straight", "--yes", "--trace", "{afile}/t.npz"], 2, "cannot write the trace"),
    row("run-period-negative", ["run", "{short}", "--device", "ev3dev", "--robot", "ev3", "--rehearse",
                                "straight", "--yes", "--period", "-5"], 2, "--period: must be more than 0 ms"),
    row("run-period-zero", ["run", "{short}", "--device", "ev3dev", "--period", "0"], 2, "--period"),
    row("run-period-nan", ["run", "{short}", "--device", "ev3dev", "--period", "nan"], 2, "--period"),
    row("run-time-limit-negative", ["run", "{short}", "--device", "ev3dev", "--robot", "ev3", "--rehearse",
                                    "straight", "--yes", "--time-limit", "-1"], 2,
        "--time-limit: must be more than 0 s"),
    row("run-rehearse-unknown-course", ["run", EX1, "--device", "ev3dev", "--robot", "ev3",
                                        "--rehearse", "X", "--yes"], 2, "unknown course 'X'"),
]


def expand(args: list[str], bad: dict[str, Path], trace: Path, out: Path) -> list[str]:
    values = {**{k: str(v) for k, v in bad.items()}, "trace": str(trace), "short": str(SHORT),
              "out": str(out)}
    return [re.sub(r"\{([\w./]+)\}", lambda m: values[m.group(1)], a) for a in args]


@pytest.mark.parametrize(("args", "code", "fragment"), CASES)
def test_bad_input(args: list[str], code: int, fragment: str, bad: dict[str, Path],
                   good_trace: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    out.mkdir()
    got: Outcome = run_cli(expand(args, bad, good_trace, out), capsys)
    assert "Traceback" not in got.text
    assert "etrobo-dsl: internal error" not in got.text, got.text
    assert got.code == code, got.text
    assert fragment in got.text, got.text
    # a failed command leaves nothing behind: no output, no temporary file
    assert sorted(p.name for p in out.rglob("*")) == []
