"""``etrobo-dsl trials`` / ``sweep`` end to end, with a cheap trial function.

The kill tests run the CLI in a subprocess and interrupt it half-way (SIGINT, then
SIGKILL): every finished record must be readable and ``--resume`` must finish the run.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from trials_support import HERE, TINY, needs_lint
from etrobo_dsl.cli.main import main
from etrobo_dsl.trials.store import load_results

pytestmark = needs_lint

FAKE = ["--trial-fn", "trial_fakes:fake_sim", "--workers", "1"]


def test_trials_json_summary(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["trials", str(TINY), "-n", "10", "--json", *FAKE]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["n"] == 10 and 0 <= out["completed"] <= 10
    (fig,) = out["sections"]
    assert set(fig) >= {"name", "successes", "n", "ci_low", "ci_high"} and fig["n"] == 10
    assert set(out["result_time_s"]) == {"median", "p25", "p75", "min", "max"}


def test_trials_text_summary(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["trials", str(TINY), "-n", "6", "--set", "back_up=15mm", *FAKE]) == 0
    out = capsys.readouterr().out
    assert "trials: 6" in out and "figure_l" in out and "back_up=15mm" in out


@pytest.mark.parametrize(
    "setting",
    ["--set=bakc_up=20mm",            # unknown param
     "--set=back_up=20s",             # wrong unit
     "--grid=bakc_up=0mm..10mm:5mm",  # unknown param in a grid
     "--grid=back_up=0s..1s:1s"],     # wrong unit in a grid
)
def test_bad_overrides_are_the_linters_error_before_any_trial(
        setting: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r.jsonl"
    command = "sweep" if setting.startswith("--grid") else "trials"
    code = main([command, str(TINY), "-n", "3", setting, "--out", str(out), *FAKE])
    assert code == 1
    err = capsys.readouterr().err
    assert "tiny.etr" in err and "not run" in err
    assert not out.exists()  # no trial ran, not even the file was opened


@pytest.mark.parametrize("command", ["trials", "sweep"])
def test_exit_1_only_when_every_trial_raised(command: str, capsys: pytest.CaptureFixture[str]) -> None:
    grid = ["--grid", "back_up=10mm..20mm:10mm"] if command == "sweep" else []
    base = [command, str(TINY), "-n", "6", *grid, "--workers", "1", "--trial-fn"]
    # some trials raised: the rates of the others are a measurement (exit 0, a warning)
    assert main([*base, "trial_fakes:flaky_sim"]) == 0
    err = capsys.readouterr().err
    assert "trials raised an error" in err and "nothing was measured" not in err
    # every trial raised: no rate at all, and a script must see it
    assert main([*base, "trial_fakes:broken_sim"]) == 1
    err = capsys.readouterr().err
    assert "every trial raised an error; nothing was measured" in err
    assert "RuntimeError: simulator exploded on trial 0" in err


def test_resuming_a_finished_run_is_not_a_failure(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r.jsonl"
    args = ["trials", str(TINY), "-n", "4", "--out", str(out), *FAKE]
    assert main(args) == 0
    assert main([*args, "--resume"]) == 0  # nothing ran now, every record is a measurement
    assert "4 trials already in" in capsys.readouterr().err


def test_a_bad_course_or_out_path_is_refused_before_any_trial(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r.jsonl"
    assert main(["trials", str(TINY), "-n", "3", "--course", "nosuch", "--out", str(out), *FAKE]) == 2
    assert "unknown course 'nosuch' (known: " in capsys.readouterr().err
    assert not out.exists()
    (tmp_path / "plain").write_text("x", encoding="utf-8")
    assert main(["trials", str(TINY), "-n", "3", "--out", str(tmp_path / "plain" / "r.jsonl"), *FAKE]) == 2
    assert "plain is a file, not a folder" in capsys.readouterr().err
    assert main(["trials", str(TINY), "-n", "3", "--out", str(tmp_path), *FAKE]) == 2
    assert "it is a directory" in capsys.readouterr().err
    nested = tmp_path / "new" / "dir" / "r.jsonl"  # missing folders are still created
    assert main(["trials", str(TINY), "-n", "2", "--out", str(nested), *FAKE]) == 0
    assert nested.is_file()


def test_unreachable_scheduler_is_a_clear_error(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("distributed")
    start = time.monotonic()
    code = main(["trials", str(TINY), "-n", "2", "--engine", "dask",
                 "--scheduler", "tcp://127.0.0.1:9", "--trial-fn", "trial_fakes:fake_sim"])
    assert time.monotonic() - start < 30  # a guard against a hang, not a speed test
    assert code == 2
    assert "cannot reach the Dask scheduler" in capsys.readouterr().err


def test_usage_errors(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["trials", str(tmp_path / "none.etr")]) == 2
    assert main(["trials", str(TINY), "--resume"]) == 2
    assert main(["trials", str(TINY), "--randomize", "batery"]) == 2
    assert "did you mean 'battery'" in capsys.readouterr().err
    assert main(["sweep", str(TINY), "--grid", "back_up=0mm..40mm", *FAKE]) == 2
    assert "needs a step" in capsys.readouterr().err


def test_sweep_table_json_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    plot = tmp_path / "sweep.png"
    code = main(["sweep", str(TINY), "--grid", "back_up=0mm..30mm:15mm", "-n", "8",
                 "--plot", str(plot), "--json", *FAKE])
    assert code == 0
    doc = json.loads(capsys.readouterr().out)
    assert [p["setting"]["back_up"] for p in doc["points"]] == ["0 mm", "15 mm", "30 mm"]
    assert doc["sections"] == ["figure_l", "completed"]
    assert plot.read_bytes()[:4] == b"\x89PNG"


def _start(out: Path, n: int, *extra: str) -> subprocess.Popen[bytes]:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")]),
               FAKE_SIM_SLEEP_S="0.1")
    return subprocess.Popen(
        [sys.executable, "-m", "etrobo_dsl", "trials", str(TINY), "-n", str(n), "--out", str(out),
         "--trial-fn", "trial_fakes:slow_sim", *extra],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)


def _wait_for_records(out: Path, count: int, proc: subprocess.Popen[bytes]) -> None:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        if out.exists() and out.read_text().count("\n") >= count:
            return
        time.sleep(0.05)
    raise AssertionError(f"the run did not record {count} trials: {proc.poll()}")


@pytest.mark.parametrize(("sig", "workers"), [(signal.SIGINT, "1"), (signal.SIGKILL, "1"),
                                              (signal.SIGINT, "2")])
def test_a_killed_run_keeps_its_records_and_resume_finishes_it(
        sig: signal.Signals, workers: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r.jsonl"
    n = 30
    proc = _start(out, n, "--workers", workers)
    _wait_for_records(out, 3, proc)
    os.kill(proc.pid, sig)
    _stdout, stderr = proc.communicate(timeout=60)
    if sig == signal.SIGINT:
        assert proc.returncode == 130
        assert b"--resume" in stderr  # says how to continue
    else:
        assert proc.returncode == -signal.SIGKILL
    loaded = load_results(out)
    assert not loaded.bad_lines  # every record is a whole line
    done = len(loaded.records)
    assert 3 <= done < n
    code = main(["trials", str(TINY), "-n", str(n), "--out", str(out), "--resume", "--json",
                 "--workers", "1", "--trial-fn", "trial_fakes:fake_sim"])
    assert code == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["n"] == n
    assert f"{done} trials already in" in captured.err
    final = load_results(out)
    assert sorted(r["trial"] for r in final.records.values()) == list(range(n))
