"""Trials are taken from the caller a few at a time (two per worker), never all at
once: an absurd number of trials costs no memory before the first one runs."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Iterator

import pytest

import trial_fakes
from etrobo_dsl.trials.executor import DaskExecutor, Executor, LocalExecutor
from etrobo_dsl.trials.spec import Trial, make_trials, trial_seed

STRATEGY = Path(__file__).parent / "data" / "tiny.etr"
MANY = 20_000


def _counted(pulled: list[int]) -> Iterator[Trial]:
    base = make_trials(STRATEGY, 1)[0]
    for i in range(MANY):
        pulled[0] += 1
        yield dataclasses.replace(base, index=i, seed=trial_seed(0, i))


def _engine(kind: str) -> Executor:
    if kind == "dask":
        pytest.importorskip("distributed")
        return DaskExecutor(workers=2, processes=False)
    return LocalExecutor(int(kind[-1]))


@pytest.mark.parametrize("kind", ["local-1", "local-2", "dask"])
def test_trials_are_taken_two_per_worker_at_a_time(kind: str) -> None:
    pulled = [0]
    with _engine(kind) as engine:
        records = engine.run(trial_fakes.fake_sim, _counted(pulled))
        got: list[dict[str, Any]] = [next(records) for _ in range(5)]
        records.close()  # the caller stops reading: the rest is never generated
    assert len({r["trial"] for r in got}) == 5
    # 2 per worker in flight, one more handed out as each of the five came back; on
    # Dask a task can end before its record (sent as an event) arrives: it is no
    # longer in flight, so one more per such task may be out (at most the tasks in flight)
    waiting = 2 * engine.workers if kind == "dask" else 0
    assert pulled[0] <= 2 * engine.workers + 5 + waiting, pulled[0]
