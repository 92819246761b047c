"""Hostile files around a command: FIFOs, devices, symlink loops, outputs that are the
input spelled differently, and files that are not what their name says.

The table runs each command in this process under a watchdog: a FIFO that is opened
for reading blocks forever, so a hang fails the row instead of the whole session.
Placeholders: ``{NAME}`` is a file of the ``hostile`` fixture below, ``{short}`` the
short strategy, ``{out}`` a fresh folder that must stay empty.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
from pathlib import Path
from typing import Any, Iterator

import pytest

from .conftest import ROOT, SHORT, Outcome, run_cli

R = "strategies/r_course.etr"
REQS = "strategies/requirements.yaml"
FIFO = "it is a FIFO (named pipe), not a regular file"
LOOP = "symlink loop (too many levels of symbolic links)"
TRIALS = ["-n", "1", "--workers", "1"]


class Hung(BaseException):
    """The watchdog fired: the command blocked (a BaseException: main() must not catch it)."""


@pytest.fixture
def watchdog() -> Iterator[None]:
    def fire(_signum: int, _frame: Any) -> None:
        raise Hung("the command hung")

    old = signal.signal(signal.SIGALRM, fire)
    signal.alarm(30)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


@pytest.fixture(scope="module")
def hostile(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("hostile")
    files: dict[str, Path] = {}
    for name in ("fifo.etr", "fifo.yaml", "fifo.npz", "fifo_course.yaml"):
        os.mkfifo(root / name)
        files[name] = root / name
    (root / "loop_a.etr").symlink_to(root / "loop_b.etr")
    (root / "loop_b.etr").symlink_to(root / "loop_a.etr")
    files["loop.etr"] = root / "loop_a.etr"
    (root / "loop_a.npz").symlink_to(root / "loop_b.npz")
    (root / "loop_b.npz").symlink_to(root / "loop_a.npz")
    files["loop.npz"] = root / "loop_a.npz"
    (root / "zero.etr").symlink_to("/dev/zero")
    files["zero.etr"] = root / "zero.etr"
    folder = root / "with_fifo"
    folder.mkdir()
    shutil.copy(SHORT, folder / "good.etr")
    os.mkfifo(folder / "pipe.etr")
    files["with_fifo"] = folder
    yfolder = root / "with_yaml_fifo"
    yfolder.mkdir()
    shutil.copy(SHORT, yfolder / "good.etr")
    os.mkfifo(yfolder / "pipe.yaml")
    files["with_yaml_fifo"] = yfolder
    return files


def row(name: str, args: list[str], code: int, fragment: str) -> Any:
    return pytest.param(args, code, fragment, id=name)


CASES = [
    # item 7: non-regular inputs are named, never opened for reading
    row("lint-fifo", ["lint", "{fifo.etr}"], 2, f"fifo.etr: {FIFO}"),
    row("lint-dir-with-fifo", ["lint", "{with_fifo}"], 2, f"pipe.etr: {FIFO}"),
    row("lint-dir-with-yaml-fifo", ["lint", "{with_yaml_fifo}"], 2, f"pipe.yaml: {FIFO}"),
    row("lint-dev-zero", ["lint", "/dev/zero"], 2, "/dev/zero: it is a character device"),
    row("lint-zero-link", ["lint", "{zero.etr}"], 2, "it is a character device"),
    row("lint-requirements-fifo", ["lint", R, "--requirements", "{fifo.yaml}"], 2, FIFO),
    row("fmt-fifo", ["fmt", "{fifo.etr}"], 2, f"fifo.etr: {FIFO}"),
    row("fmt-dir-with-fifo", ["fmt", "{with_fifo}"], 2, f"pipe.etr: {FIFO}"),
    row("graph-fifo", ["graph", "{fifo.etr}"], 2, f"fifo.etr: {FIFO}"),
    row("convert-fifo", ["convert", "{fifo.yaml}", "--to", "etr"], 2, f"fifo.yaml: {FIFO}"),
    row("sim-fifo", ["sim", "{fifo.etr}"], 2, FIFO),
    row("sim-dev-zero", ["sim", "/dev/zero"], 2, "it is a character device"),
    row("sim-course-fifo", ["sim", "{short}", "--course", "{fifo_course.yaml}"], 2, FIFO),
    row("trials-fifo", ["trials", "{fifo.etr}", *TRIALS], 2, FIFO),
    row("plot-fifo", ["plot", "{fifo.npz}", "-o", "{out}/x.png"], 2, FIFO),
    row("trace-requirements-fifo", ["trace", R, "-r", "{fifo.yaml}"], 2, FIFO),
    row("trace-strategy-fifo", ["trace", "{fifo.etr}", "-r", REQS], 2, FIFO),
    # item 14: a symlink loop is described the same way everywhere
    row("lint-loop", ["lint", "{loop.etr}"], 2, LOOP),
    row("fmt-loop", ["fmt", "{loop.etr}"], 2, LOOP),
    row("graph-loop", ["graph", "{loop.etr}"], 2, LOOP),
    row("convert-loop", ["convert", "{loop.etr}", "--to", "yaml"], 2, LOOP),
    row("sim-loop", ["sim", "{loop.etr}"], 2, LOOP),
    row("trials-loop", ["trials", "{loop.etr}", *TRIALS], 2, LOOP),
    row("plot-loop", ["plot", "{loop.npz}", "-o", "{out}/x.png"], 2, LOOP),
    row("schema-out-loop", ["schema", "-o", "{loop.etr}"], 2, LOOP),
    # item 2: an output that is an input, however it is spelled, is refused
    row("convert-onto-input-respelled", ["convert", R, "--to", "yaml", "-o",
                                         "strategies/../strategies/r_course.etr"], 2,
        "refusing to overwrite the input file"),
    row("sim-trace-onto-strategy", ["sim", "{short}", "--trace", "{short}"], 2,
        "refusing to overwrite the input file"),
    row("trace-out-onto-requirements", ["trace", R, "-r", REQS, "-o", f"./{REQS}"], 2,
        "refusing to overwrite the input file"),
]


def expand(args: list[str], hostile: dict[str, Path], out: Path) -> list[str]:
    values = {**{k: str(v) for k, v in hostile.items()}, "short": str(SHORT), "out": str(out)}
    return [re.sub(r"\{([\w./]+)\}", lambda m: values[m.group(1)], a) for a in args]


@pytest.mark.parametrize(("args", "code", "fragment"), CASES)
def test_hostile_file(args: list[str], code: int, fragment: str, hostile: dict[str, Path],
                      tmp_path: Path, capsys: pytest.CaptureFixture[str], watchdog: None) -> None:
    out = tmp_path / "out"
    out.mkdir()
    got: Outcome = run_cli(expand(args, hostile, out), capsys)
    assert "Traceback" not in got.text
    assert "internal error" not in got.text, got.text
    assert got.code == code, got.text
    assert fragment in got.text, got.text
    assert sorted(p.name for p in out.rglob("*")) == []


def test_the_respelled_input_is_left_as_it_was(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "d").mkdir()
    (tmp_path / "e").mkdir()
    src = tmp_path / "d" / "v.etr"
    shutil.copy(ROOT / "examples" / "01_line_trace.etr", src)
    before = src.read_bytes()
    got = run_cli(["convert", str(src), "--to", "yaml", "-o", str(tmp_path / "e" / ".." / "d" / "v.etr")],
                  capsys)
    assert got.code == 2 and "refusing to overwrite" in got.err
    assert src.read_bytes() == before


# -- item 2: what is at the output path survives ----------------------------------------

UNFORMATTED = "strategy demo\nplan {\n  section go {   do line_trace(edge=left) until course_distance >= 1000 mm }\n}\n"


def test_fmt_write_through_a_symlink_formats_the_target_and_keeps_the_link(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    real = tmp_path / "real.etr"
    real.write_text(UNFORMATTED)
    real.chmod(0o640)
    link = tmp_path / "link.etr"
    link.symlink_to("real.etr")
    got = run_cli(["fmt", "--write", str(link)], capsys)
    assert got.code == 0, got.text
    assert link.is_symlink() and os.readlink(link) == "real.etr"
    assert real.read_text() != UNFORMATTED and "    do line_trace" in real.read_text()
    assert real.stat().st_mode & 0o777 == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.etr", "real.etr"]


def test_fmt_write_on_a_hard_link_keeps_the_link(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    one = tmp_path / "one.etr"
    one.write_text(UNFORMATTED)
    two = tmp_path / "two.etr"
    os.link(one, two)
    inode = one.stat().st_ino
    got = run_cli(["fmt", "--write", str(two)], capsys)
    assert got.code == 0, got.text
    assert one.stat().st_ino == two.stat().st_ino == inode and one.stat().st_nlink == 2
    assert one.read_text() == two.read_text() != UNFORMATTED
    assert sorted(p.name for p in tmp_path.iterdir()) == ["one.etr", "two.etr"]


def test_output_onto_a_fifo_writes_into_it_and_leaves_the_fifo(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], watchdog: None) -> None:
    import threading

    pipe = tmp_path / "pipe.json"
    os.mkfifo(pipe)
    got_bytes: list[bytes] = []
    reader = threading.Thread(target=lambda: got_bytes.append(pipe.read_bytes()), daemon=True)
    reader.start()
    got = run_cli(["schema", "-o", str(pipe)], capsys)
    reader.join(20)  # a daemon: if the FIFO was replaced, the blocked reader cannot hold the run
    assert got.code == 0, got.text
    import stat

    assert stat.S_ISFIFO(os.lstat(pipe).st_mode)  # not replaced by a plain file
    assert got_bytes and got_bytes[0].startswith(b"{") and b'"$schema"' in got_bytes[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe.json"]


def test_output_dash_is_standard_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    got = run_cli(["convert", R, "--to", "yaml", "-o", "-"], capsys)
    assert got.code == 0 and got.out.startswith("#") and "strategy:" in got.out
    assert not (ROOT / "-").exists()
    schema = run_cli(["schema", "-o", "-"], capsys)
    assert schema.code == 0 and '"$schema"' in schema.out


_KILL_WHILE_WRITING = """
import os, signal, sys
# a process started from a terminal: a parent's ignored SIGHUP (nohup) is not inherited
signal.signal(signal.{signal}, signal.SIG_DFL) if signal.{signal} != signal.SIGKILL else None
{prepare}
from etrobo_dsl.fileio import atomic_output
with atomic_output(sys.argv[1], "plot") as tmp:
    with open(tmp, "wb") as fh:
        fh.write(b"half a picture")
        fh.flush()
        os.kill(os.getpid(), signal.{signal})
"""


@pytest.mark.parametrize(("sig", "prepare"), [
    ("SIGKILL", ""),                   # the anonymous temporary file vanishes with the process
    ("SIGTERM", ""),
    ("SIGTERM", "del os.O_TMPFILE"),   # a named temporary file: removed before the process ends
    ("SIGHUP", "del os.O_TMPFILE"),
])
def test_a_write_killed_midway_leaves_no_temporary_file(tmp_path: Path, sig: str, prepare: str) -> None:
    import subprocess
    import sys

    target = tmp_path / "run.png"
    target.write_bytes(b"the old picture")
    code = _KILL_WHILE_WRITING.format(prepare=prepare, signal=sig)
    proc = subprocess.run([sys.executable, "-c", code, str(target)], cwd=ROOT, timeout=60,
                          capture_output=True, text=True)
    assert proc.returncode != 0
    assert "Traceback" not in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.png"]
    assert target.read_bytes() == b"the old picture"


# -- item 13: user text cannot drive the terminal ------------------------------------

# (a CR would end the shown line: the echo is cut there, which hides what follows it)
_HOSTILE_COMMENT = "\x1b[2J\x1b[H\x1b]0;pwned\x07All clean\u202e\x9b31m"


@pytest.mark.parametrize("color", ["never", "always"])
def test_lint_shows_control_characters_of_the_source_as_escapes(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], color: str) -> None:
    path = tmp_path / "esc.etr"
    path.write_text("strategy demo\nplan {\n  section go { do line_trace(edge=left) until "
                    f"course_distance >= 1000 }}  # {_HOSTILE_COMMENT}\n}}\n", encoding="utf-8")
    got = run_cli(["lint", str(path), "--color", color], capsys)
    assert got.code == 1, got.text
    plain = re.sub(r"\x1b\[[0-9;]*m", "", got.out)  # only the colours lint adds itself
    for raw in ("\x1b", "\x07", "\u202e", "\x9b"):
        assert raw not in plain, repr(raw)
    assert "\\x1b[2J\\x1b[H\\x1b]0;pwned\\x07All clean" in plain and "\\u202e" in plain
    assert "E303" in plain and "W903 [bidi-control]" in plain
    # the caret still points at the finding's text
    lines = plain.splitlines()
    at = next(i for i, line in enumerate(lines) if "E303" in line)
    assert lines[at + 1][lines[at + 2].index("^"):].startswith("1000")


@pytest.mark.parametrize("fmt", ["json", "sarif", "github"])
def test_machine_formats_carry_no_raw_terminal_controls(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], fmt: str) -> None:
    path = tmp_path / "esc\x1b[2J\u202e\x85.yaml"  # the path is echoed in every finding
    path.write_text("strategy: demo\nplan:\n  - section: go\n"
                    "    do: line_trace(edge=left)\n    until: course_distance >= 1000\n", encoding="utf-8")
    got = run_cli(["lint", str(path), "--format", fmt], capsys)
    assert got.code == 1 and "E303" in got.out, got.text
    for raw in ("\x1b", "\u202e", "\x85"):
        assert raw not in got.out, (raw, got.out)
    if fmt != "github":
        import json

        json.loads(got.out)  # still valid JSON: the escapes are JSON's own


def test_an_error_quoting_a_user_path_escapes_it(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    got = run_cli(["lint", str(tmp_path / "x\x1b]0;pwned\x07.etr")], capsys)
    assert got.code == 2
    assert "\x1b" not in got.err and "\x07" not in got.err and "x\\x1b]0;pwned\\x07.etr" in got.err


def test_rule_text_shows_its_bidi_example_as_escapes(capsys: pytest.CaptureFixture[str]) -> None:
    got = run_cli(["rule", "W903"], capsys)
    assert got.code == 0 and "\u202e" not in got.out and "\\u202e" in got.out


@pytest.mark.parametrize("suffix", ["etr", "yaml"])
def test_bidi_controls_in_either_syntax_are_reported(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                     suffix: str) -> None:
    from etrobo_dsl.lint import get_rule

    for kind, want in (("fail", ["W903"]), ("pass", [])):
        path = tmp_path / f"{kind}.{suffix}"
        path.write_text(get_rule("W903").examples()[(kind, suffix)], encoding="utf-8")
        got = run_cli(["lint", str(path), "--format", "json"], capsys)
        import json

        assert [d["code"] for d in json.loads(got.out)] == want, got.text


# -- items 8 and 14: hand-made or damaged traces given to plot -------------------------


def _write_trace(good: Path, out: Path, **columns: Any) -> Path:
    import json

    import numpy as np

    with np.load(good, allow_pickle=False) as z:
        cols = {k: z[k] for k in z.files}
    meta = json.loads(str(cols.pop("meta_json")))
    n = len(cols["t_s"])
    for name, make in columns.items():
        cols[name] = make(cols[name], n)
    np.savez(out, meta_json=np.array(json.dumps(meta)), **cols)
    return out


@pytest.mark.parametrize(("name", "change", "fragment"), [
    ("ragged", {"light_raw": lambda a, n: a[:-5]}, "column light_raw has"),
    ("ragged-time", {"t_s": lambda a, n: a[:-5]}, "but t_s has"),
    ("two-d", {"t_s": lambda a, n: __import__("numpy").stack([a, a], axis=1)}, "column t_s is 2-dimensional"),
    ("strings", {"label": lambda a, n: __import__("numpy").array(["a"] * n)}, "column label holds <U1 values"),
    ("nan-label", {"label": lambda a, n: a * float("nan")}, "column label holds values that are not whole"),
])
def test_plot_refuses_a_damaged_trace_by_column(name: str, change: dict[str, Any], fragment: str,
                                                good_trace: Path, tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    trace = _write_trace(good_trace, tmp_path / f"{name}.npz", **change)
    got = run_cli(["plot", str(trace), "-o", str(tmp_path / "x.png")], capsys)
    assert "internal error" not in got.text and "Traceback" not in got.text, got.text
    assert got.code == 2 and "damaged trace file" in got.err and fragment in got.err, got.text
    assert not (tmp_path / "x.png").exists()


def test_plot_of_nan_columns_prints_no_numpy_warning(good_trace: Path, tmp_path: Path) -> None:
    from .conftest import run_process

    nan = {c: (lambda a, n: a * float("nan")) for c in ("x_mm", "y_mm", "light_raw", "speed_mm_s", "t_s")}
    trace = _write_trace(good_trace, tmp_path / "nan.npz", **nan)
    got = run_process(["plot", str(trace), "-o", str(tmp_path / "x.png")])  # PYTHONWARNINGS=default
    assert got.code == 0 and "Warning" not in got.err, got.text


@pytest.mark.parametrize("command", [["sim"], ["trials", *TRIALS]])
def test_run_reports_escape_a_hostile_strategy_path(command: list[str], tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "e\x1b]0;pwned\x07[red].etr"
    shutil.copy(SHORT, path)
    got = run_cli([command[0], str(path), *command[1:]], capsys)
    assert "internal error" not in got.text, got.text
    assert "\x1b" not in got.text and "\x07" not in got.text, got.text
    assert "e\\x1b]0;pwned\\x07[red].etr" in got.out, got.text


def test_dev_stdout_redirected_to_a_file_is_written_in_place(tmp_path: Path) -> None:
    import stat
    import subprocess
    import sys

    target = tmp_path / "out.json"
    with open(target, "wb") as fh:
        inode = os.fstat(fh.fileno()).st_ino
        subprocess.run([sys.executable, "-m", "etrobo_dsl", "schema", "-o", "/dev/stdout"], cwd=ROOT,
                       stdout=fh, timeout=60, check=True)
    assert target.stat().st_ino == inode and b'"$schema"' in target.read_bytes()
    assert stat.S_ISLNK(os.lstat("/dev/stdout").st_mode) or stat.S_ISCHR(os.stat("/dev/stdout").st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]


def test_plot_to_standard_output_is_the_picture_alone(good_trace: Path) -> None:
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "etrobo_dsl", "plot", str(good_trace), "-o", "-"], cwd=ROOT,
                          capture_output=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(b"\x89PNG\r\n\x1a\n") and proc.stdout.endswith(b"IEND\xaeB`\x82")
