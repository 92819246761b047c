"""The Dask engine sends trials in batches, streams each record back as its trial ends,
sends each strategy's text once, and keeps nothing of a finished batch in the client."""

from __future__ import annotations

import gc
import json
import threading
import tracemalloc
from pathlib import Path
from typing import Any

import pytest

import trial_fakes
from etrobo_dsl.trials import dask_batches
from etrobo_dsl.trials.dask_batches import MAX_BATCH, batch_size, batches, run_batch
from etrobo_dsl.trials.executor import LocalExecutor
from etrobo_dsl.trials.runner import run_trials
from etrobo_dsl.trials.spec import Trial, comparable, make_trials

STRATEGY = Path(__file__).parent / "data" / "tiny.etr"


def _sizes(n: int, workers: int) -> list[int]:
    trials = make_trials(STRATEGY, n)
    got = list(batches(trials, n, workers))
    assert [t.index for b in got for t in b] == list(range(n))  # every trial once, in order
    return [len(b) for b in got]


def test_batches_start_with_one_trial_a_worker_then_grow_then_shrink() -> None:
    assert batch_size(2000, 2) == MAX_BATCH and batch_size(60, 2) == 7 and batch_size(5, 2) == 1
    sizes = _sizes(200, 2)
    assert sizes[:2] == [1, 1] and max(sizes) == MAX_BATCH
    assert sizes[-1] == 1 and sizes[-4:] == sorted(sizes[-4:], reverse=True)
    assert _sizes(6, 2) == [1] * 6  # too few trials to batch
    assert _sizes(60, 2)[:4] == [1, 1, 7, 7]


def test_a_batch_outside_dask_returns_its_records() -> None:
    trials = make_trials(STRATEGY, 3)
    slim = dask_batches.shared_payload(trials, texts := {})
    assert all(t.source == "" for t in slim) and texts == {trials[0].strategy_sha: trials[0].source}
    got = run_batch(trial_fakes.fake_sim, texts, slim, topic="unused")  # no worker: returned
    assert [r["trial"] for r in got] == [0, 1, 2]  # type: ignore[index]


def _dask() -> Any:
    pytest.importorskip("distributed")
    from etrobo_dsl.trials.executor import DaskExecutor

    return DaskExecutor(workers=2, processes=False)


def _normal(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return sorted((json.loads(json.dumps(comparable(r))) for r in records), key=lambda r: r["trial"])


#: the batches the counting task function saw (module level: the task is pickled by name)
_CALLS: list[int] = []
_REAL_RUN_BATCH = dask_batches.run_batch


def _counted(fn: Any, sources: Any, batch: list[Trial], *rest: Any) -> Any:
    _CALLS.append(len(batch))
    assert sources and all(t.source == "" for t in batch)  # the text went once, scattered
    return _REAL_RUN_BATCH(fn, sources, batch, *rest)


def test_batched_records_equal_the_local_engine_s_and_tasks_are_fewer(monkeypatch: pytest.MonkeyPatch) -> None:
    trials = make_trials(STRATEGY, 60, base_seed=3, randomize=["pose"])
    want = _normal(run_trials(trials, fn=trial_fakes.flaky_sim, executor=LocalExecutor(1),
                              keep_records=True).records)
    _CALLS.clear()
    monkeypatch.setattr(dask_batches, "run_batch", _counted)
    with _dask() as engine:
        got = _normal(run_trials(trials, fn=trial_fakes.flaky_sim, executor=engine, keep_records=True).records)
    assert got == want  # error records included
    assert sum(_CALLS) == 60 and len(_CALLS) < 20 and max(_CALLS) == 7, _CALLS


#: set by the test: trial 2's record has arrived, so trial 3 (same batch) may end
_RELEASE = threading.Event()
#: whether trial 3 was let go by the test (True) or gave up waiting (False)
_LET_GO: list[bool] = []


def _held_sim(trial: Trial) -> dict[str, Any]:
    if trial.index == 3:
        _LET_GO.append(_RELEASE.wait(20.0))
    return trial_fakes.fake_sim(trial)


def test_a_record_comes_back_when_its_trial_ends_not_when_its_batch_does() -> None:
    _RELEASE.clear()
    _LET_GO.clear()
    trials = make_trials(STRATEGY, 40)  # batches [0] [1] [2..6] ...: 2 and 3 share one
    seen: list[int] = []
    with _dask() as engine:
        for record in engine.run(_held_sim, trials):
            seen.append(record["trial"])
            if record["trial"] == 2:
                assert 3 not in seen
                _RELEASE.set()
    assert _LET_GO == [True] and sorted(seen) == list(range(40))


#: a record's padding: large enough that keeping records (or their futures, or the
#: events that carried them) would stand far above the cluster's own ups and downs
BULK = 20_000


def _bulky_sim(trial: Trial) -> dict[str, Any]:
    return {**trial_fakes.fake_sim(trial), "bulk": "x" * BULK}


def test_the_client_keeps_nothing_per_trial() -> None:
    """Traced memory of this process (client, scheduler and thread workers) between
    trial 100 and trial 400 of a run whose records are 20 KB each: keeping them would
    add 6 MB; the cluster's own buffers move by about 1 MB."""
    trials = make_trials(STRATEGY, 400)
    marks: dict[int, int] = {}

    def mark(record: dict[str, Any], count: list[int] = [0]) -> None:  # noqa: B006
        count[0] += 1
        if count[0] in (100, 400):
            gc.collect()
            marks[count[0]] = tracemalloc.get_traced_memory()[0]

    with _dask() as engine:
        tracemalloc.start()
        try:
            run_trials(trials, fn=_bulky_sim, executor=engine, on_record=mark)
        finally:
            tracemalloc.stop()
    grown = marks[400] - marks[100]
    assert grown < 300 * BULK // 3, f"{grown / 300:.0f} bytes a trial"


def _worker_setting(key: str) -> Any:
    import dask

    return dask.config.get(key)


def test_the_engine_s_cluster_settings_are_dask_s_own_and_reach_the_worker_processes() -> None:
    pytest.importorskip("distributed")
    import dask

    from etrobo_dsl.trials.dask_batches import DASK_SETTINGS
    from etrobo_dsl.trials.executor import DaskExecutor

    for key in DASK_SETTINGS:  # a key this Dask does not know would be set for nothing
        dask.config.get(key)
    before = dask.config.get("distributed.worker.profile.enabled")
    with DaskExecutor(workers=1) as engine:  # a real worker process, through its nanny
        got = engine._client.submit(_worker_setting, "distributed.worker.profile.enabled", pure=False).result()
        length = engine._client.submit(_worker_setting, "distributed.admin.low-level-log-length", pure=False).result()
    assert (got, length) == (False, DASK_SETTINGS["distributed.admin.low-level-log-length"])
    assert dask.config.get("distributed.worker.profile.enabled") == before  # this process's, restored
