"""``trials`` and ``sweep`` against hostile input: absurd counts, negative seeds, bad
scheduler addresses, a full disk, a results file another run holds, a results file
edited by hand. Each row gives the exit code and a fragment of the message; no row
may print a traceback or reach exit 3 (docs/cli.md lists the codes and the limits).

Rows run in process (``run_cli``); ``{short}`` is the short strategy, ``{out}`` a
fresh folder that must stay empty (a refused run writes nothing).
"""

from __future__ import annotations

import errno
import json
import os
import re
from pathlib import Path
from typing import Any, Iterator

import pytest

from etrobo_dsl.trials import store as store_module
from etrobo_dsl.trials.spec import MAX_TRIALS
from etrobo_dsl.trials.store import ResultStore, load_results

from .conftest import SHORT, run_cli

TRIALS = ["-n", "2", "--workers", "1"]
GRID = ["--grid", "back_up=10mm..20mm:10mm"]
#: a fake trial function (tests/trials/trial_fakes.py): no simulator in the stateful tests
FAKE = ["--trial-fn", "trial_fakes:fake_sim", "--workers", "1"]
HUGE = "99999999999999999999"


def row(name: str, args: list[str], code: int, fragment: str, *marks: Any) -> Any:
    return pytest.param(args, code, fragment, id=name, marks=marks)


CASES = [
    # ------------------------------------------------------- counts (item 6)
    row("trials-n-absurd", ["trials", "{short}", "-n", HUGE], 2,
        f"-n {HUGE} is more than {MAX_TRIALS} trials, the limit of one run"),
    row("trials-n-over-limit", ["trials", "{short}", "-n", str(MAX_TRIALS + 1)], 2, "the limit of one run"),
    row("sweep-n-absurd", ["sweep", "{short}", "-n", HUGE, *GRID], 2, "the limit of one run"),
    row("sweep-n-times-settings", ["sweep", "{short}", "-n", "100", "--grid", "back_up=0mm..40mm:0.05mm"], 2,
        f"-n 100 times 801 settings is more than {MAX_TRIALS} trials"),
    row("sweep-grids-product", ["sweep", "{short}", "-n", "1", "--grid", "back_up=0mm..40mm:0.05mm",
                                "--grid", "wait=1s,2s,3s,4s,5s,6s,7s,8s,9s,10s,11s,12s,13s,14s,15s,16s,"
                                          "17s,18s,19s,20s,21s,22s,23s,24s,25s,26s,27s,28s,29s,30s,"
                                          "31s,32s,33s,34s,35s,36s,37s,38s,39s,40s,41s,42s,43s,44s,"
                                          "45s,46s,47s,48s,49s,50s,51s,52s,53s,54s,55s,56s,57s,58s,"
                                          "59s,60s,61s,62s,63s"], 2, "times 50463 settings"),
    row("trials-workers-absurd", ["trials", "{short}", "-n", "2", "--workers", HUGE], 2,
        f"--workers must be 1 to 64, got {HUGE}"),
    row("trials-workers-150", ["trials", "{short}", "-n", "2", "--workers", "150"], 2, "--workers must be 1 to 64"),
    row("sweep-workers-150", ["sweep", "{short}", "-n", "2", *GRID, "--workers", "150"], 2,
        "--workers must be 1 to 64"),
    row("trials-dask-workers-150", ["trials", "{short}", "-n", "2", "--engine", "dask", "--workers", "150"], 2,
        "--workers must be 1 to 64"),
    # ------------------------------------------------------- seeds (item 14)
    row("trials-seed-negative", ["trials", "{short}", *TRIALS, "--seed", "-5"], 2, "--seed: must be 0 or more, got -5"),
    row("sweep-seed-negative", ["sweep", "{short}", *TRIALS, *GRID, "--seed", "-5"], 2, "--seed: must be 0 or more"),
    # ------------------------------------------- scheduler addresses (item 14)
    row("trials-scheduler-bad-port", ["trials", "{short}", *TRIALS, "--engine", "dask",
                                      "--scheduler", "tcp://127.0.0.1:notaport"], 2,
        "malformed address: the port 'notaport' is not a number"),
    row("trials-scheduler-no-port", ["trials", "{short}", *TRIALS, "--scheduler", "tcp://127.0.0.1"], 2,
        "malformed address: no port"),
    row("sweep-scheduler-ipv6-no-brackets", ["sweep", "{short}", *TRIALS, *GRID, "--scheduler", "tcp://:::"], 2,
        "malformed address"),
    row("trials-scheduler-escape", ["trials", "{short}", *TRIALS, "--scheduler", "tcp://h\x1b]0;x\x07:1"], 2,
        r"'tcp://h\x1b]0;x\x07:1': malformed address: a space or control character"),
    row("trials-scheduler-refused", ["trials", "{short}", *TRIALS, "--engine", "dask",
                                     "--scheduler", "tcp://127.0.0.1:9"], 2, "(connection refused"),
    # ---------------------------------------------------- full disk (item 10)
    row("trials-out-dev-full", ["trials", "{short}", "-n", "1", "--workers", "1", "--out", "/dev/full"], 2,
        "cannot write results file /dev/full: No space left on device"),
]


def _expand(args: list[str], out: Path) -> list[str]:
    values = {"short": str(SHORT), "out": str(out)}
    return [re.sub(r"\{(\w+)\}", lambda m: values[m.group(1)], a) for a in args]


@pytest.mark.parametrize(("args", "code", "fragment"), CASES)
def test_hostile_trials_input(args: list[str], code: int, fragment: str, tmp_path: Path,
                              capsys: pytest.CaptureFixture[str]) -> None:
    if "/dev/full" in args and not Path("/dev/full").exists():
        pytest.skip("no /dev/full here")
    if "dask" in args or any(a.startswith("tcp://") for a in args):
        pytest.importorskip("distributed")
    out = tmp_path / "out"
    out.mkdir()
    got = run_cli(_expand(args, out), capsys)
    assert "Traceback" not in got.text
    assert "internal error" not in got.text, got.text
    assert got.code == code, got.text
    assert fragment in got.text, got.text
    assert "\x1b" not in got.text  # an escape in the address is shown, not obeyed
    assert sorted(p.name for p in out.rglob("*")) == []


# ------------------------------------------------------------------ stateful cases


@pytest.fixture
def fakes_on_path(monkeypatch: pytest.MonkeyPatch) -> None:
    """``--trial-fn trial_fakes:…`` importable (it lives beside the trials tests)."""
    monkeypatch.syspath_prepend(str(Path(__file__).resolve().parents[1] / "trials"))


def _trials(out: Path, n: int, *extra: str) -> list[str]:
    return ["trials", str(SHORT), "-n", str(n), "--out", str(out), "--json", *FAKE, *extra]


@pytest.mark.parametrize("resume", [False, True], ids=["new-run", "resume"])
def test_a_second_run_on_the_same_out_is_refused(resume: bool, tmp_path: Path, fakes_on_path: None,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r.jsonl"
    assert run_cli(_trials(out, 3), capsys).code == 0
    before = out.read_bytes()
    with ResultStore(out, resume=True):  # the first run, still writing
        got = run_cli(_trials(out, 6, *(["--resume"] if resume else [])), capsys)
    assert got.code == 2, got.text
    assert f"results file {out} is in use by another run" in got.err, got.err
    assert out.read_bytes() == before  # nothing mixed in, nothing repeated
    got = run_cli(_trials(out, 6, "--resume"), capsys)  # once that run ended: resumed
    assert got.code == 0 and "3 trials already in" in got.err, got.text


class _DiskFills:
    """A results file on a disk with ``room`` bytes left: a write past it writes what
    fits, the next one fails with ENOSPC (what a full file system does)."""

    def __init__(self, real: Any, room: int) -> None:
        self.real, self.room = real, room

    def write(self, data: Any) -> int:
        if self.room <= 0:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        part = bytes(data)[: self.room]
        self.room -= len(part)
        return int(self.real.write(part))

    def __getattr__(self, name: str) -> Any:
        return getattr(self.real, name)


@pytest.fixture
def disk_fills(monkeypatch: pytest.MonkeyPatch) -> Iterator[dict[str, int]]:
    """Set ``room["bytes"]``: the results file then fills up after that many bytes."""
    room = {"bytes": 10**9}
    real_open = store_module._open_for_append
    monkeypatch.setattr(store_module, "_open_for_append",
                        lambda path: _DiskFills(real_open(path), room["bytes"]))
    yield room


def test_a_full_disk_mid_run_keeps_whole_records_and_resume_finishes(
        tmp_path: Path, fakes_on_path: None, disk_fills: dict[str, int],
        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r.jsonl"
    assert run_cli(_trials(tmp_path / "probe.jsonl", 1), capsys).code == 0
    line = (tmp_path / "probe.jsonl").stat().st_size  # one record's size, about
    disk_fills["bytes"] = int(3.5 * line)  # room for three records and half of a fourth
    got = run_cli(_trials(out, 10), capsys)
    assert got.code == 2, got.text
    assert "internal error" not in got.text and "Traceback" not in got.text
    assert f"cannot write results file {out}: No space left on device" in got.err, got.err
    assert "--resume" in got.err
    loaded = load_results(out)
    assert not loaded.bad_lines  # the half record was taken back
    assert out.read_bytes().endswith(b"\n")
    kept = len(loaded.records)
    assert 1 <= kept <= 3
    disk_fills["bytes"] = 10**9  # space was freed
    got = run_cli(_trials(out, 10, "--resume"), capsys)
    assert got.code == 0, got.text
    assert f"{kept} trials already in" in got.err and json.loads(got.out)["n"] == 10
    assert sorted(r["trial"] for r in load_results(out).records.values()) == list(range(10))


@pytest.mark.parametrize(("field", "value", "why"), [
    ("sections", "x", "'sections' is a string, expected a list"),
    ("trial", "7", "'trial' is a string, expected a whole number"),
    ("result_time_s", [1], "'result_time_s' is a list, expected a number"),
    ("overrides", ["back_up"], "'overrides' is a list, expected an object of strings"),
    ("failure", 3, "'failure' is an integer, expected an object"),
    ("sections", [{"name": ["figure_l"], "kind": "difficult"}], "sections[0]: 'name' is a list"),
    ("sections", [{"name": "figure_l", "time_s": "fast"}], "sections[0]: 'time_s' is a string"),
])
def test_a_resumed_record_of_wrong_types_is_named_by_its_line(
        field: str, value: Any, why: str, tmp_path: Path, fakes_on_path: None,
        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r.jsonl"
    assert run_cli(_trials(out, 3), capsys).code == 0
    lines = out.read_text(encoding="utf-8").splitlines()
    record = json.loads(lines[1])
    record[field] = value  # valid JSON, the right key, the wrong type
    lines[1] = json.dumps(record)
    out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    got = run_cli(_trials(out, 3, "--resume"), capsys)
    assert got.code == 0, got.text
    assert "internal error" not in got.text
    assert f"{out}:2: corrupt record skipped (not a trial record: {why}" in got.err, got.err
    assert "2 trials already in" in got.err  # the bad one ran again
    assert json.loads(got.out)["n"] == 3
