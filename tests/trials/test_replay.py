"""`trials --rerun K` and `sim --trial FILE.jsonl:K` replay trial K of a results file
with its exact seed, randomization and settings, and write its trace."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.tracefile import load_trace

STRATEGY = """strategy: replayed
course: oval
params: {lap: 3000 mm}
calibration: {black: sample, white: sample, threshold: 50 %}
plan:
  - section: lap
    do: line_trace(edge=left, speed=50 %)
    until: course_distance >= lap
"""
#: what differs between two equal runs (wall clock) or between a record and a sim object
SKIP = {"wall_time_s", "setup_s", "course_s", "run_wall_s", "raster", "trace", "key", "trial",
        "base_seed", "status", "path", "overrides"}


@pytest.fixture(scope="module")
def results(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("replay")
    (root / "s.yaml").write_text(STRATEGY, encoding="utf-8")
    out = root / "r.jsonl"
    assert main(["trials", str(root / "s.yaml"), "-n", "3", "--workers", "1", "--set", "lap=2500mm",
                 "--out", str(out), "--json"]) == 0
    return out


def _record(results: Path, k: int) -> dict:
    return next(r for r in map(json.loads, results.read_text().splitlines()) if r["trial"] == k)


def test_sim_trial_replays_the_trial_exactly(results: Path, capsys: pytest.CaptureFixture[str]) -> None:
    capsys.readouterr()
    record = _record(results, 2)
    assert main(["sim", "--trial", f"{results}:2", "--json"]) == 0
    run = json.loads(capsys.readouterr().out)
    assert run["seed"] == record["seed"] and run["randomize"] == record["randomize"]
    assert run["overrides"] == ["lap=2500mm"]
    assert {k: v for k, v in run.items() if k not in SKIP} == \
        {k: v for k, v in record.items() if k not in SKIP}
    trace = load_trace(results.with_name("r.trial2.npz"))
    assert trace.meta["seed"] == record["seed"] and len(trace) == record["ticks"]


def test_trials_rerun_writes_the_trace_where_asked(results: Path, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    capsys.readouterr()
    strategy = str(results.with_name("s.yaml"))
    trace = tmp_path / "one.npz"
    assert main(["trials", strategy, "--out", str(results), "--rerun", "0", "--trace", str(trace)]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"trial 0 of {results}:") and "why: " in out
    assert trace.is_file() and f"trace: {trace}" in out


@pytest.mark.parametrize("argv, words", [
    (["sim", "--trial", "{results}:7"], "no trial 7 (trials in the file: 0..2)"),
    (["sim", "--trial", "{results}"], "expected FILE.jsonl:K"),
    (["sim", "--trial", "{missing}:1"], "not found"),
    (["sim", "--trial", "{results}:1", "--seed", "3"], "replays the trial's own setting"),
    (["trials", "{strategy}", "--rerun", "1"], "--rerun needs the results file"),
])
def test_bad_replays_are_usage_errors(results: Path, argv: list[str], words: str,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    fill = {"results": str(results), "missing": str(results.with_name("none.jsonl")),
            "strategy": str(results.with_name("s.yaml"))}
    assert main([a.format(**fill) for a in argv]) == 2
    assert words in capsys.readouterr().err
