"""Engines: the same trials give the same records on any engine and worker count."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import pytest

from etrobo_dsl.errors import UsageError
from etrobo_dsl.trials.executor import DaskExecutor, LocalExecutor, make_executor
from etrobo_dsl.trials.runner import run_trials
from etrobo_dsl.trials.spec import comparable, make_trials, trial_seed

import trial_fakes

STRATEGY = Path(__file__).parent / "data" / "tiny.etr"


def _normal(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Records as the results file holds them, without wall-clock fields."""
    return sorted((json.loads(json.dumps(comparable(r))) for r in records), key=lambda r: r["trial"])


def test_trial_seeds_derive_from_base_seed_and_index_only() -> None:
    seeds = [trial_seed(0, i) for i in range(50)]
    assert len(set(seeds)) == 50
    assert trial_seed(0, 1) != trial_seed(1, 0)  # neighbouring base seeds share no trials
    assert [t.seed for t in make_trials(STRATEGY, 5, base_seed=7)] == [trial_seed(7, i) for i in range(5)]


@pytest.fixture(scope="module")
def reference() -> list[dict[str, Any]]:
    trials = make_trials(STRATEGY, 8, base_seed=11, overrides=[("back_up", "20 mm")],
                         randomize=["battery", "pose"])
    return _normal(run_trials(trials, fn=trial_fakes.flaky_sim, executor=LocalExecutor(1), keep_records=True).records)


def test_two_local_workers_give_the_records_of_one(reference: list[dict[str, Any]]) -> None:
    trials = make_trials(STRATEGY, 8, base_seed=11, overrides=[("back_up", "20 mm")],
                         randomize=["battery", "pose"])
    got = _normal(run_trials(trials, fn=trial_fakes.flaky_sim, executor=LocalExecutor(2), keep_records=True).records)
    assert got == reference
    assert any(r["status"] == "error" for r in got)  # error records are equal too


def test_a_dask_local_cluster_gives_the_records_of_one_worker(reference: list[dict[str, Any]]) -> None:
    pytest.importorskip("distributed")
    trials = make_trials(STRATEGY, 8, base_seed=11, overrides=[("back_up", "20 mm")],
                         randomize=["battery", "pose"])
    # a real scheduler and two workers talking TCP on loopback (threads: quick to start)
    with DaskExecutor(workers=2, processes=False) as engine:
        assert engine.workers == 2
        got = _normal(run_trials(trials, fn=trial_fakes.flaky_sim, executor=engine, keep_records=True).records)
    assert got == reference


def test_records_arrive_as_trials_finish_not_in_order() -> None:
    trials = make_trials(STRATEGY, 4)
    seen = [r["trial"] for r in LocalExecutor(2).run(trial_fakes.fake_sim, trials)]
    assert sorted(seen) == [0, 1, 2, 3]


def test_an_unreachable_scheduler_is_a_clear_error_not_a_hang() -> None:
    pytest.importorskip("distributed")
    start = time.monotonic()
    with pytest.raises(UsageError) as info:
        DaskExecutor("tcp://127.0.0.1:9", connect_timeout_s=1.0)
    # a bound against hanging, not a speed test
    assert time.monotonic() - start < 30
    assert "cannot reach the Dask scheduler at tcp://127.0.0.1:9" in str(info.value)
    assert "dask scheduler" in str(info.value)  # the hint says how to start one


def test_a_missing_dask_says_which_extra_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    import builtins

    real_import = builtins.__import__

    def no_distributed(name: str, *args: Any, **kwargs: Any) -> Any:
        if name == "distributed" or name.startswith("distributed."):
            raise ImportError("No module named 'distributed'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_distributed)
    with pytest.raises(UsageError) as info:
        make_executor("dask")
    assert "etrobo-dsl[cluster]" in str(info.value)


def test_bad_engine_options_are_usage_errors() -> None:
    with pytest.raises(UsageError):
        LocalExecutor(0)
    with pytest.raises(UsageError):
        make_executor("ray")


def test_a_worker_without_the_strategy_file_runs_a_copy_of_its_text(tmp_path: Path) -> None:
    import pickle

    from etrobo_dsl.trials.spec import local_strategy_path

    strategy = tmp_path / "mine.etr"
    strategy.write_text(TINY_TEXT)
    (trial,) = make_trials(strategy, 1)
    assert local_strategy_path(trial) == str(strategy)
    moved = pickle.loads(pickle.dumps(trial))  # what a cluster worker receives
    strategy.unlink()  # ... on a machine that does not have the file
    copy = Path(local_strategy_path(moved))
    assert copy.name.endswith("mine.etr") and copy.read_text() == TINY_TEXT
    assert moved == trial and moved.key == trial.key


TINY_TEXT = STRATEGY.read_text()


def test_dask_worker_processes_log_only_critical_messages(monkeypatch: pytest.MonkeyPatch) -> None:
    """A worker whose scheduler closes first (an interrupt) must not print a heartbeat
    traceback: the worker processes' own ``distributed`` loggers are CRITICAL."""
    pytest.importorskip("distributed")
    import logging
    import operator
    import os

    from etrobo_dsl.trials.executor import WORKER_LOG_ENV

    monkeypatch.delenv(WORKER_LOG_ENV, raising=False)
    level = operator.methodcaller("getEffectiveLevel")
    with DaskExecutor(workers=1) as engine:  # real worker processes
        # a logger pickles by its name: the worker's own logger answers
        got = engine._client.submit(level, logging.getLogger("distributed.worker"), pure=False).result()
    assert got == logging.CRITICAL
    assert WORKER_LOG_ENV not in os.environ  # the setting was for the workers only
