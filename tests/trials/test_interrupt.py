"""Ctrl-C and SIGTERM stop ``trials`` and ``sweep`` at once, whatever the engine.

The run is a real process in its own session (so its process group is the one a
terminal's Ctrl-C reaches); after four quick trials every trial sleeps ten minutes,
so a worker that goes on computing, or a parent that waits for one, is caught: the
whole group must be gone within seconds, exit 130, with no traceback, and every
finished record kept for ``--resume``.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from trials_support import HERE, TINY, needs_lint
from etrobo_dsl.trials.store import load_results

pytestmark = needs_lint

#: seconds the whole process group may take to end after the signal (a trial takes 600)
PROMPT_S = 20.0


def _start(out: Path, command: str, engine: str) -> subprocess.Popen[bytes]:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")]))
    env.pop("ETROBO_DSL_DEBUG", None)
    grid = ["--grid", "back_up=10mm..20mm:10mm"] if command == "sweep" else []
    return subprocess.Popen(
        [sys.executable, "-m", "etrobo_dsl", command, str(TINY), "-n", "40", *grid, "--out", str(out),
         "--trial-fn", "stuck_fakes:stuck_sim", "--workers", "2", "--engine", engine],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)


def _wait_for_records(out: Path, count: int, proc: subprocess.Popen[bytes]) -> None:
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if out.exists() and out.read_text().count("\n") >= count:
            time.sleep(0.5)  # the workers are now inside their long trials
            return
        time.sleep(0.05)
    _kill_group(proc)
    raise AssertionError(f"the run did not record {count} trials: {proc.poll()}")


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def _kill_group(proc: subprocess.Popen[bytes]) -> None:
    if _group_alive(proc.pid):
        os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate()


def _interrupt(proc: subprocess.Popen[bytes], sig: signal.Signals, twice: bool) -> tuple[float, str]:
    """Send ``sig`` (SIGINT to the whole group, like a terminal; SIGTERM to the parent,
    like ``kill``), wait for the group to end: the seconds it took and stderr."""
    start = time.monotonic()
    send = (lambda: os.killpg(proc.pid, sig)) if sig == signal.SIGINT else (lambda: os.kill(proc.pid, sig))
    send()
    if twice:
        time.sleep(0.3)
        if proc.poll() is None:
            send()
    try:
        _out, err = proc.communicate(timeout=PROMPT_S)
    except subprocess.TimeoutExpired:
        _kill_group(proc)
        raise AssertionError(f"still running {PROMPT_S:g} s after {sig.name}") from None
    while _group_alive(proc.pid) and time.monotonic() - start < PROMPT_S:
        time.sleep(0.05)
    took = time.monotonic() - start
    alive = _group_alive(proc.pid)
    if alive:
        os.killpg(proc.pid, signal.SIGKILL)
    assert not alive, f"workers still running {took:.1f} s after {sig.name}"
    return took, err.decode(errors="replace")


CASES = [("trials", "local", signal.SIGINT, False), ("trials", "local", signal.SIGTERM, False),
         ("trials", "local", signal.SIGINT, True), ("sweep", "local", signal.SIGINT, False),
         ("trials", "dask", signal.SIGINT, False), ("trials", "dask", signal.SIGTERM, False),
         ("trials", "dask", signal.SIGINT, True)]


@pytest.mark.parametrize(("command", "engine", "sig", "twice"), CASES,
                         ids=[f"{c}-{e}-{s.name}{'-twice' if t else ''}" for c, e, s, t in CASES])
def test_an_interrupt_ends_every_worker_at_once_and_keeps_the_records(
        command: str, engine: str, sig: signal.Signals, twice: bool, tmp_path: Path) -> None:
    if engine == "dask":
        pytest.importorskip("distributed")
    out = tmp_path / "r.jsonl"
    proc = _start(out, command, engine)
    _wait_for_records(out, 4, proc)
    _took, err = _interrupt(proc, sig, twice)
    # 130; or, for a second Ctrl-C that lands in the interpreter's last teardown (its
    # handlers are reset by then), killed by SIGINT, which a shell reports as 130 too
    assert proc.returncode == 130 or (twice and proc.returncode == -signal.SIGINT), err
    assert "Traceback" not in err and "Exception ignored" not in err, err
    assert "interrupted" in err and "--resume" in err, err
    loaded = load_results(out)
    assert not loaded.bad_lines
    assert sorted(r["trial"] for r in loaded.records.values()) == [0, 1, 2, 3]  # the quick ones
