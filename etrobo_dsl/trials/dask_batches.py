"""How the Dask engine packs trials into tasks, and the cluster settings it runs with.

A Dask task costs the cluster a few milliseconds (the scheduler's transitions, two
messages each way, the client's bookkeeping), so the engine sends *batches*: one task
runs ``k`` trials one after the other on its worker and returns their records, which
the client hands on (to the results file and the tally) as each batch finishes.

``k`` comes from the number of trials and of workers (:func:`batch_size`): at most
:data:`MAX_BATCH`, and small enough that every worker gets several tasks, so the run
ends with the workers finishing together. The first task of each worker is one
trial (its first records arrive after one trial's time, which is also when the
worker has linted the strategy), and the last ones shrink again (:func:`batches`).

The trial function and each strategy's text are *scattered* once to every worker
(:func:`shared_payload`); a task carries only its trials' identities (seed, index,
overrides), not the text again.

An interrupt ends the workers: the records of a batch that had not come back are
not in the results file, so ``--resume`` runs those trials again — at most ``k`` a
worker, each a few hundred milliseconds of simulation.
"""

from __future__ import annotations

import contextlib
import dataclasses
import itertools
import pickle
import queue
import time
import uuid
from typing import Any, Iterable, Iterator, Mapping, Sequence, Sized

from etrobo_dsl.trials.spec import Trial, TrialFn, error_record, execute

#: most trials in one Dask task (a batch): what an interrupt can give up per worker
MAX_BATCH = 8
#: tasks each worker should get at least over a run, so none idles at the end
TASKS_PER_WORKER = 4

#: Dask settings for the engine's own local cluster (the scheduler runs in this
#: process, the workers inherit them through their nannies). Dask's defaults suit
#: an interactive cluster; a long trials run needs none of what these turn off, and
#: on a shared 2-core machine their wake-ups take CPU time from the trials, and
#: their histories grow the client's memory with the run:
DASK_SETTINGS: dict[str, Any] = {
    # the statistical profiler samples every worker thread's stack every 10 ms
    "distributed.worker.profile.enabled": False,
    # the event-loop health check wakes every process every 20 ms
    "distributed.admin.tick.interval": "500ms",
    # host metrics twice a second, kept for an hour (7,200 samples) in the scheduler
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.admin.system-monitor.log-length": 60,
    "distributed.admin.system-monitor.gil.enabled": False,
    # worker and nanny memory checks every 100 ms
    "distributed.worker.memory.monitor-interval": "1s",
    # per-topic event logs, transition logs and each connection's copy of its last
    # 1,000 message batches (which hold the records sent as events): 10 each
    "distributed.admin.low-level-log-length": 10,
    "distributed.admin.log-length": 100,
    "distributed.diagnostics.computations.max-history": 5,
    # the engine hands out two tasks a worker: nothing is queued to steal
    "distributed.scheduler.work-stealing": False,
    # the cluster object polls the scheduler for a notebook widget twice a second
    "distributed.deploy.cluster-repr-interval": "10s",
}


def batch_size(n: int, workers: int) -> int:
    """Trials per task for ``n`` trials on ``workers`` workers: 1 to :data:`MAX_BATCH`,
    at most ``n / (TASKS_PER_WORKER * workers)``."""
    return max(1, min(MAX_BATCH, n // (TASKS_PER_WORKER * max(1, workers))))


def batches(trials: Iterable[Trial], n: int | None, workers: int) -> Iterator[list[Trial]]:
    """``trials`` in batches: one trial each for the first task of every worker, then
    :func:`batch_size` trials, fewer as the end nears (never more than the trials left
    over all workers' next tasks). ``n`` is how many trials there are (None: unknown;
    then every batch is one trial)."""
    todo = iter(trials)
    workers = max(1, workers)
    k = batch_size(n, workers) if n is not None else 1
    left = n if n is not None else 0
    for _ in range(workers):
        first = list(itertools.islice(todo, 1))
        if not first:
            return
        left -= 1
        yield first
    while True:
        size = max(1, min(k, left // (2 * workers))) if n is not None else 1
        batch = list(itertools.islice(todo, size))
        if not batch:
            return
        left -= len(batch)
        yield batch


def shared_payload(batch: Sequence[Trial], sources: dict[str, str]) -> list[Trial]:
    """The batch without the strategy texts (they go in ``sources``, by the strategy's
    SHA-256, scattered once): what a task carries."""
    out = []
    for trial in batch:
        if trial.source and trial.strategy_sha:
            sources.setdefault(trial.strategy_sha, trial.source)
            trial = dataclasses.replace(trial, source="")
        out.append(trial)
    return out


def run_batch(fn: TrialFn, sources: Mapping[str, str], batch: Sequence[Trial],
              topic: str | None = None, batch_key: str = "") -> list[dict[str, Any] | None]:
    """What a Dask task does: each trial of the batch, with its strategy text put back.

    With ``topic``, each record is sent to the client the moment its trial ends (a
    Dask event ``[batch_key, index, pickled record]`` on that topic) and its place in
    the returned list is None; a record that cannot be sent so (no worker: the
    function was called outside Dask) is returned instead."""
    worker = None
    if topic:
        try:
            from distributed import get_worker

            worker = get_worker()
        except (ImportError, ValueError):
            worker = None
    out: list[dict[str, Any] | None] = []
    for index, trial in enumerate(batch):
        if not trial.source and trial.strategy_sha in sources:
            trial = dataclasses.replace(trial, source=sources[trial.strategy_sha])
        record = execute(fn, trial)
        if worker is not None:
            worker.log_event(topic, [batch_key, index, pickle.dumps(record, protocol=5)])
            out.append(None)
        else:
            out.append(record)
    return out


#: seconds a finished batch waits for a record its worker sent (events and the
#: task's end travel separately) before that trial is an error record
ARRIVAL_GRACE_S = 30.0
#: seconds between looks at the finished tasks while no record arrives
POLL_S = 0.1


def stream(client: Any, fn: TrialFn, trials: Iterable[Trial], workers: int,
           in_flight: int | None = None) -> Iterator[dict[str, Any]]:
    """Run ``trials`` on ``client``'s cluster in :func:`batches`, ``in_flight`` tasks at
    a time (default two a worker), and yield each record as it arrives.

    Records come back one trial at a time (the worker's events, on a topic of this
    run), so an interrupt keeps every finished trial, batch or not; a batch's future
    is released as soon as it has finished, and a record is not kept once yielded.
    A lost worker makes its batch's missing trials error records."""
    from distributed import as_completed

    n = len(trials) if isinstance(trials, Sized) else None
    todo = batches(trials, n, workers)
    flight = in_flight if in_flight is not None else 2 * max(1, workers)
    topic = f"etrobo-dsl-trials-{uuid.uuid4().hex}"
    arrived: queue.SimpleQueue[Any] = queue.SimpleQueue()
    live: dict[str, tuple[Any, list[Trial]]] = {}   # task key -> (future, batch)
    got: dict[str, set[int]] = {}                    # task key -> indices yielded
    finishing: dict[str, tuple[list[Trial], float]] = {}  # done, records still on the way
    texts: dict[str, str] = {}  # strategy SHA -> text, scattered once each
    scattered: dict[str, Any] = {}
    count = itertools.count()

    def submit(more: Iterable[list[Trial]]) -> list[Any]:
        made = []
        for batch in more:
            slim = shared_payload(batch, texts)
            for sha in texts.keys() - scattered.keys():
                [scattered[sha]] = client.scatter([texts[sha]], broadcast=True, hash=False)
            sources = {t.strategy_sha: scattered[t.strategy_sha] for t in slim if t.strategy_sha in scattered}
            key = f"trials-{batch[0].key}-{next(count)}"
            # pure=False: equal trials are still separate runs, never deduplicated
            future = client.submit(run_batch, fn, sources, slim, topic, key, pure=False, key=key)
            live[key], got[key] = (future, batch), set()
            made.append(future)
        return made

    def finished(future: Any) -> Iterator[dict[str, Any]]:
        key = future.key
        _, batch = live.pop(key)
        try:
            result: list[Any] = future.result()
        except Exception as exc:  # noqa: BLE001 - a worker was lost: the rest are errors
            result = [error_record(trial, exc) for trial in batch]
        future.release()
        for index, record in enumerate(result):
            if record is not None and index not in got[key]:
                got[key].add(index)
                yield record
        if len(got[key]) < len(batch):
            finishing[key] = (batch, time.monotonic() + ARRIVAL_GRACE_S)
        else:
            del got[key]

    client.subscribe_topic(topic, arrived.put)
    pending = as_completed(submit(itertools.islice(todo, flight)), loop=client.loop)
    try:
        while live or finishing:
            try:
                _when, (key, index, blob) = arrived.get(timeout=POLL_S)
            except queue.Empty:
                pass
            else:
                if key in got and index not in got[key]:
                    got[key].add(index)
                    # from this run's own workers, as Dask's own task results are
                    yield pickle.loads(blob)  # noqa: S301
                    if key in finishing and len(got[key]) == len(finishing[key][0]):
                        del finishing[key], got[key]
            for future in pending.next_batch(block=False) if pending.has_ready() else ():
                yield from finished(future)
            pending.update(submit(itertools.islice(todo, flight - len(live))))
            now = time.monotonic()
            for key, (batch, deadline) in list(finishing.items()):
                if now >= deadline:
                    del finishing[key]
                    lost = RuntimeError("the worker sent this trial's record but it did not arrive")
                    for index in sorted(set(range(len(batch))) - got.pop(key)):
                        yield error_record(batch[index], lost)
    finally:
        with contextlib.suppress(Exception):
            client.unsubscribe_topic(topic)
        if live:
            client.cancel([f for f, _ in live.values()])
        live.clear()
        for held in scattered.values():
            held.release()
