"""Results files: streaming, corrupt lines, half-written last lines, resume."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from etrobo_dsl.errors import UsageError
from etrobo_dsl.trials.executor import LocalExecutor
from etrobo_dsl.trials.runner import run_trials
from etrobo_dsl.trials.spec import make_trials
from etrobo_dsl.trials.store import ResultStore, load_results

import trial_fakes

STRATEGY = Path(__file__).parent / "data" / "tiny.etr"


def test_records_are_appended_one_line_each(tmp_path: Path) -> None:
    out = tmp_path / "r.jsonl"
    with ResultStore(out) as store:
        store.append({"key": "a", "status": "ok"})
        store.append({"key": "b", "status": "ok"})
        # readable before the store is closed: every line is flushed
        assert len(out.read_text().splitlines()) == 2
    assert [json.loads(line)["key"] for line in out.read_text().splitlines()] == ["a", "b"]


def test_an_existing_file_is_not_mixed_with_without_resume(tmp_path: Path) -> None:
    out = tmp_path / "r.jsonl"
    out.write_text('{"key": "a"}\n')
    with pytest.raises(UsageError, match="--resume"):
        ResultStore(out)


def test_corrupt_line_reported_with_its_number_and_others_kept(tmp_path: Path) -> None:
    out = tmp_path / "r.jsonl"
    out.write_text('{"key": "a", "status": "ok"}\n{"key": "b", "sta\n[1, 2]\n{"key": "c", "status": "ok"}\n')
    loaded = load_results(out)
    assert sorted(loaded.records) == ["a", "c"]
    assert [b.line for b in loaded.bad_lines] == [2, 3]
    assert str(loaded.bad_lines[0]).startswith(f"{out}:2: corrupt record")
    # json's own message ends in "at" here: the reason must not read "starting at at"
    assert loaded.bad_lines[0].reason == "not JSON: Unterminated string starting at column 14"
    assert loaded.bad_lines[1].reason == "not a trial record (no 'key')"
    assert all(" at at " not in str(b) for b in loaded.bad_lines)


def test_a_json_message_without_at_gets_its_column(tmp_path: Path) -> None:
    out = tmp_path / "r.jsonl"
    out.write_text('{"key": "a", "status": "ok"}\n}{\n')
    reason = load_results(out).bad_lines[0].reason
    assert reason == "not JSON: Expecting value at column 1"


def test_a_half_written_last_line_does_not_swallow_the_next_record(tmp_path: Path) -> None:
    out = tmp_path / "r.jsonl"
    out.write_text('{"key": "a", "status": "ok"}\n{"key": "b", "status"')
    with ResultStore(out, resume=True) as store:
        store.append({"key": "c", "status": "ok"})
    loaded = load_results(out)
    assert sorted(loaded.records) == ["a", "c"]
    assert [b.line for b in loaded.bad_lines] == [2]


def test_error_trial_is_recorded_and_the_run_goes_on(tmp_path: Path) -> None:
    out = tmp_path / "r.jsonl"
    trials = make_trials(STRATEGY, 6, base_seed=3)
    report = run_trials(trials, fn=trial_fakes.flaky_sim, executor=LocalExecutor(1), out=out,
                        keep_records=True)
    assert report.ran == 6
    status = {r["trial"]: r["status"] for r in report.records}
    assert status == {0: "ok", 1: "error", 2: "ok", 3: "ok", 4: "error", 5: "ok"}
    err = next(r for r in report.records if r["trial"] == 1)
    assert err["error"]["type"] == "RuntimeError"
    assert "exploded on trial 1" in err["error"]["message"]
    assert "trial_fakes.py:" in err["error"]["where"]  # where it raised, for the bug report
    assert len(load_results(out).records) == 6


def test_resume_skips_done_trials_and_reruns_errors(tmp_path: Path) -> None:
    out = tmp_path / "r.jsonl"
    trials = make_trials(STRATEGY, 6, base_seed=3)
    run_trials(trials[:4], fn=trial_fakes.flaky_sim, executor=LocalExecutor(1), out=out)
    with out.open("a") as f:
        f.write("this is not json\n")
    ran: list[int] = []
    report = run_trials(trials, fn=trial_fakes.fake_sim, executor=LocalExecutor(1), out=out,
                        resume=True, on_record=lambda r: ran.append(r["trial"]), keep_records=True)
    # 0, 2, 3 were done; 1 had errored and is tried again; 4 and 5 are new
    assert sorted(ran) == [1, 4, 5]
    assert report.skipped == 3
    assert [b.line for b in report.bad_lines] == [5]
    assert [r["trial"] for r in report.records] == list(range(6))
    assert all(r["status"] == "ok" for r in report.records)


def test_editing_the_strategy_makes_its_trials_new(tmp_path: Path) -> None:
    strategy = tmp_path / "s.etr"
    strategy.write_text(STRATEGY.read_text())
    before = make_trials(strategy, 2)
    strategy.write_text(STRATEGY.read_text() + "\n# tuned\n")
    after = make_trials(strategy, 2)
    assert {t.key for t in before}.isdisjoint({t.key for t in after})
    assert [t.seed for t in before] == [t.seed for t in after]


def test_a_dead_worker_is_recorded_and_resume_reruns_what_it_took(tmp_path: Path) -> None:
    out = tmp_path / "r.jsonl"
    trials = make_trials(STRATEGY, 6)
    report = run_trials(trials, fn=trial_fakes.crashing_sim, executor=LocalExecutor(2), out=out,
                        keep_records=True)
    assert len(report.records) == 6  # every trial has a record: nothing hangs, nothing lost
    dead = [r for r in report.records if r["status"] == "error"]
    assert any(r["trial"] == 2 for r in dead)
    assert all(r["error"]["type"] == "BrokenProcessPool" for r in dead)
    again = run_trials(trials, fn=trial_fakes.fake_sim, executor=LocalExecutor(2), out=out, resume=True,
                       keep_records=True)
    assert again.ran == len(dead) and all(r["status"] == "ok" for r in again.records)


def test_the_trials_after_a_dead_worker_run_on_a_fresh_pool(tmp_path: Path) -> None:
    # the pool breaks while most trials are not yet submitted: they still run, and
    # only the trials that were in flight with the dead one are recorded as errors
    trials = make_trials(STRATEGY, 12)
    report = run_trials(trials, fn=trial_fakes.crashing_first_sim, executor=LocalExecutor(2),
                        out=tmp_path / "r.jsonl", keep_records=True)
    assert sorted(r["trial"] for r in report.records) == list(range(12))
    dead = [r["trial"] for r in report.records if r["status"] == "error"]
    assert 0 in dead and len(dead) < 12 // 2
