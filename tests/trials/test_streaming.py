"""Records are streamed: the run's summary is built as they arrive, in any order, and a
long run keeps no record per trial unless asked to."""

from __future__ import annotations

import random
import tracemalloc
from pathlib import Path
from typing import Any

import pytest

from etrobo_dsl.trials.executor import LocalExecutor
from etrobo_dsl.trials.runner import RecordsNotKept, run_trials
from etrobo_dsl.trials.spec import Trial, make_trials
from etrobo_dsl.trials.store import load_results
from etrobo_dsl.trials.summary import summarize
from etrobo_dsl.trials.tally import Tally

import trial_fakes

STRATEGY = Path(__file__).parent / "data" / "tiny.etr"


def _records(n: int) -> list[dict[str, Any]]:
    """Records with ties everywhere: failure places, reasons and error causes of equal
    counts, a plan item first seen late but listed first in its records."""
    out: list[dict[str, Any]] = []
    for i, trial in enumerate(make_trials(STRATEGY, n, base_seed=5)):
        if i % 7 == 3:
            out.append({"key": trial.key, "trial": i, "status": "error",
                        "error": {"type": "RuntimeError" if i // 7 % 2 else "ValueError", "message": "boom"}})
            continue
        record = {"key": trial.key, "trial": i, "status": "ok", **trial_fakes.fake_sim(trial)}
        if i % 4 in (1, 2):
            record["completed"] = False
            record["reason_key"] = "fell" if i // 4 % 2 else "stuck"
            record["reason"] = f"trial {i} ended early"
            record["failure"] = {"kind": "fall", "state": "turn" if i // 4 % 2 else "find_t"}
        if i >= 20:  # a plan item first seen late, with a verdict of the simulator's own
            record["sections"].insert(0, {"name": "late", "kind": "plan", "cleared": True, "time_s": 3.0 + i,
                                          "budget_s": 9.0 + i % 2, "budget_met": i % 3 == 0})
        out.append(record)
    return out


def test_records_in_any_arrival_order_give_the_summary_of_the_trial_order() -> None:
    records = _records(56)
    want = summarize(records)
    counts = [[g["count"] for g in want[k]] for k in ("failures", "reasons", "error_causes")]
    assert all(len(c) >= 2 and c[0] == c[1] for c in counts)  # the ties are there
    assert [p["name"] for p in want["plan_sections"]] == ["first_straight", "late"]
    rng = random.Random(3)
    for _ in range(20):
        order = list(range(len(records)))
        rng.shuffle(order)
        tally = Tally()
        for i in order:
            tally.add(records[i], i)
        assert tally.summary() == want


def test_a_run_keeps_the_summary_not_the_records(tmp_path: Path) -> None:
    out = tmp_path / "r.jsonl"
    trials = make_trials(STRATEGY, 12, base_seed=2)
    report = run_trials(trials, fn=trial_fakes.flaky_sim, executor=LocalExecutor(2), out=out)
    with pytest.raises(RecordsNotKept, match="keep_records=True"):
        report.records  # noqa: B018 - the property refuses
    from_file = load_results(out).records
    assert report.summary() == summarize(from_file[t.key] for t in trials)
    assert report.tally.errors == 4 and report.tally.total == 12


def test_resume_counts_the_file_s_records_in_the_summary(tmp_path: Path) -> None:
    out = tmp_path / "r.jsonl"
    trials = make_trials(STRATEGY, 9, base_seed=4)
    run_trials(trials[:5], fn=trial_fakes.flaky_sim, executor=LocalExecutor(1), out=out)
    report = run_trials(trials, fn=trial_fakes.fake_sim, executor=LocalExecutor(1), out=out, resume=True)
    assert (report.skipped, report.ran) == (3, 6)  # trials 1 and 4 had errored: run again
    final = load_results(out).records  # the last record of each key wins
    assert report.summary() == summarize(final[t.key] for t in trials)
    assert report.summary()["errors"] == 0


def _fat(trial: Trial) -> dict[str, Any]:
    """A trial whose record is big (a real one is about 5 KB of JSON)."""
    return {**trial_fakes.fake_sim(trial), "events": ["x" * 40 for _ in range(400)]}


def test_memory_does_not_grow_with_the_trials() -> None:
    trials = make_trials(STRATEGY, 700, base_seed=1)
    seen: dict[int, int] = {}

    def measure(record: dict[str, Any]) -> None:
        if record["trial"] in (100, 699):
            seen[record["trial"]] = tracemalloc.get_traced_memory()[0]

    tracemalloc.start()
    try:
        run_trials(trials, fn=_fat, executor=LocalExecutor(1), on_record=measure)
    finally:
        tracemalloc.stop()
    per_trial = (seen[699] - seen[100]) / 599
    assert per_trial < 400, f"{per_trial:.0f} bytes kept per trial"  # keeping them: ~4.7 KB
