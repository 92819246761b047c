"""Engines that run trials: submit many, get the records back as they finish.

``LocalExecutor`` is a process pool on this machine (the default); ``DaskExecutor``
sends the trials to a Dask distributed cluster.  Both run :func:`spec.execute`, so a
trial that raises comes back as an error record rather than an exception, and both
give the same records for the same trials.
"""

from __future__ import annotations

import contextlib
import functools
import itertools
import logging
import os
import signal
import threading
from abc import ABC, abstractmethod
from typing import Any, Iterable, Iterator

from etrobo_dsl.errors import EtroboError, UsageError
from etrobo_dsl.trials.spec import Trial, TrialFn, error_record, execute

#: seconds to wait for a Dask scheduler before saying it is unreachable
DASK_CONNECT_TIMEOUT_S = 3.0
#: most worker processes ``--workers`` may start (each holds its own simulator: a
#: typo such as ``--workers 1500`` would otherwise fill the memory)
MAX_WORKERS = 64


def default_workers() -> int:
    """All cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


class Executor(ABC):
    """Runs trial functions. Use as a context manager; ``close`` is idempotent."""

    #: how many trials run at the same time
    workers: int = 1

    @abstractmethod
    def run(self, fn: TrialFn, trials: Iterable[Trial]) -> Iterator[dict[str, Any]]:
        """Submit every trial, yield each record as soon as its trial finishes."""

    def close(self) -> None:
        """Release workers; pending trials are cancelled."""

    def __enter__(self) -> "Executor":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _watch_parent(parent_pid: int) -> None:
    """Exit this worker when the parent is gone (killed), instead of idling forever."""
    import time

    while True:
        time.sleep(1.0)
        if os.getppid() != parent_pid:
            os._exit(1)


def _worker_init(parent_pid: int) -> None:
    # Ctrl-C is the parent's to handle: it stops the run, keeps what finished and ends
    # the workers; SIGTERM (how it ends them) kills at once, whatever the parent installed
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    threading.Thread(target=_watch_parent, args=(parent_pid,), daemon=True).start()


def _in_flight(workers: int) -> int:
    """How many trials are handed out at once: each worker has one running and one
    waiting, so none idles, and an absurd number of trials costs no memory up front."""
    return 2 * max(1, workers)


@contextlib.contextmanager
def _children_ignore_sigint() -> Iterator[None]:
    """Processes started inside inherit an ignored SIGINT (through ``exec`` too), so a
    Ctrl-C at the terminal, which reaches the whole process group, is handled by this
    process alone: Dask's worker processes would otherwise each print a traceback.
    A Ctrl-C in these few seconds of start-up is ignored as well."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


#: read by dask's config when a worker process imports distributed: its loggers' level
WORKER_LOG_ENV = "DASK_LOGGING__DISTRIBUTED"


@contextlib.contextmanager
def _quiet_worker_logs() -> Iterator[None]:
    """Worker processes started inside log only CRITICAL messages (unless the user set
    :data:`WORKER_LOG_ENV`): a worker whose scheduler closes first, as on an interrupt,
    would print a heartbeat ERROR with a traceback; a lost worker reaches the user as
    its trial's error record instead. ``silence_logs`` alone covers this process."""
    if WORKER_LOG_ENV in os.environ:
        yield
        return
    os.environ[WORKER_LOG_ENV] = "critical"
    try:
        yield
    finally:
        os.environ.pop(WORKER_LOG_ENV, None)


def check_workers(workers: int) -> int:
    """``--workers`` as a number of worker processes: 1 to :data:`MAX_WORKERS`."""
    if not 1 <= workers <= MAX_WORKERS:
        raise UsageError(f"--workers must be 1 to {MAX_WORKERS}, got {workers}",
                         hint="each worker is a process with its own simulator; "
                              "more workers than cores only share the same cores")
    return workers


class LocalExecutor(Executor):
    """A process pool on this machine.

    ``workers=1`` runs the trials in this process (no pool) unless ``pool=True``
    (the benchmark uses that to measure what the pool itself costs).
    """

    def __init__(self, workers: int | None = None, *, pool: bool | None = None) -> None:
        self.workers = check_workers(default_workers() if workers is None else int(workers))
        self._use_pool = self.workers > 1 if pool is None else pool
        self._pool: Any = None

    def run(self, fn: TrialFn, trials: Iterable[Trial]) -> Iterator[dict[str, Any]]:
        todo = iter(trials)
        first = list(itertools.islice(todo, _in_flight(self.workers)))
        if not self._use_pool or not first:
            for trial in itertools.chain(first, todo):
                yield execute(fn, trial)
            return
        import multiprocessing
        from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
        from concurrent.futures.process import BrokenProcessPool

        # fork: workers inherit the warmed-up simulator instead of each building it again
        method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
        prepare = getattr(fn, "prepare", None)
        if method == "fork" and callable(prepare):
            try:
                prepare(first)  # the trials of a run share their strategy and course
            except Exception:  # noqa: BLE001 - only an optimisation: the trials report errors
                pass
        def start() -> None:
            self._pool = ProcessPoolExecutor(
                max_workers=min(self.workers, len(first)),
                mp_context=multiprocessing.get_context(method),
                initializer=_worker_init,
                initargs=(os.getpid(),),
            )

        start()
        call = functools.partial(execute, fn)
        running: dict[Any, Trial] = {}

        def submit(batch: Iterable[Trial]) -> None:
            for trial in batch:
                try:
                    future = self._pool.submit(call, trial)
                except BrokenProcessPool:
                    # a worker died (its trials in flight are recorded as errors):
                    # the trials not yet started get a fresh pool
                    self.close()
                    start()
                    future = self._pool.submit(call, trial)
                running[future] = trial

        try:
            submit(first)
            while running:
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in done:
                    trial = running.pop(future)
                    try:
                        record = future.result()
                    except Exception as exc:  # noqa: BLE001 - a worker died (BrokenProcessPool)
                        record = error_record(trial, exc)
                    yield record
                submit(itertools.islice(todo, _in_flight(self.workers) - len(running)))
            pool, self._pool = self._pool, None
            pool.shutdown(wait=True)  # every trial is done: the workers are idle
        finally:
            self.close()

    def close(self) -> None:
        """Cancel what has not started and end the workers now (Ctrl-C, an error, or
        the caller stopped reading): a running trial is given up; it was not finished,
        so ``--resume`` runs it again."""
        pool, self._pool = self._pool, None
        if pool is None:
            return
        # the pool's own processes (Python 3.14 adds ``terminate_workers`` for this)
        processes = list((getattr(pool, "_processes", None) or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            with contextlib.suppress(Exception):
                process.terminate()
        for process in processes:
            with contextlib.suppress(Exception):
                process.join(5.0)
                if process.is_alive():
                    process.kill()
        pool.shutdown(wait=True)


def check_scheduler_address(scheduler: str) -> None:
    """Refuse a malformed ``--scheduler`` before anything is contacted."""
    from etrobo_dsl.trials.scheduler_probe import MalformedAddress, parse_scheduler_address

    try:
        parse_scheduler_address(scheduler)
    except MalformedAddress as exc:
        raise UsageError(f"--scheduler {scheduler!r}: malformed address: {exc}",
                         hint="write tcp://HOST:PORT, e.g. tcp://127.0.0.1:8786") from None


def _import_distributed() -> Any:
    try:
        import distributed
    except ImportError:
        raise UsageError(
            "the dask engine needs dask distributed",
            hint="install etrobo-dsl[cluster]  (pip install 'etrobo-dsl[cluster]')",
        ) from None
    return distributed


class DaskExecutor(Executor):
    """Trials on a Dask distributed cluster.

    With ``scheduler`` (``tcp://HOST:8786``) it connects to that cluster; without, it
    starts a ``LocalCluster`` on loopback with ``workers`` single-threaded processes
    (``processes=False`` keeps the workers as threads in this process, for tests).
    """

    def __init__(
        self,
        scheduler: str | None = None,
        workers: int | None = None,
        *,
        processes: bool = True,
        connect_timeout_s: float | None = None,
    ) -> None:
        distributed = _import_distributed()
        if connect_timeout_s is None:  # read now, so a test (or a caller) can lower it
            connect_timeout_s = DASK_CONNECT_TIMEOUT_S
        self._cluster: Any = None
        self._settings: Any = None
        if scheduler:
            self._client = None
            self._client, self.workers = self._connect(distributed, scheduler, connect_timeout_s)
        else:
            n = check_workers(default_workers() if workers is None else int(workers))
            import dask

            from etrobo_dsl.trials.dask_batches import DASK_SETTINGS

            # kept while the cluster lives: the in-process scheduler reads some of
            # them as it goes; the nannies pass them to their worker processes
            self._settings = dask.config.set(DASK_SETTINGS)
            try:
                with _children_ignore_sigint(), _quiet_worker_logs():
                    self._cluster = distributed.LocalCluster(
                        n_workers=n, threads_per_worker=1, processes=processes,
                        host="127.0.0.1", protocol="tcp", dashboard_address=None,
                        silence_logs=logging.CRITICAL,  # see _quiet_worker_logs
                    )
                self._client = distributed.Client(self._cluster, set_as_default=False)
            except Exception as exc:  # noqa: BLE001 - dask raises many kinds here
                self._end_settings()
                raise EtroboError(
                    f"could not start a local Dask cluster: {type(exc).__name__}: {exc}",
                    hint="try --engine local, or start `dask scheduler` and pass --scheduler",
                ) from None
            self.workers = n

    @staticmethod
    def _connect(distributed: Any, scheduler: str, timeout_s: float) -> tuple[Any, int]:
        """A client of the scheduler at ``scheduler`` and its worker threads, or a
        :class:`UsageError` within a few seconds, whatever is (or is not) listening."""
        from etrobo_dsl.trials.scheduler_probe import SchedulerUnreachable, probe_scheduler, within

        if timeout_s <= 0:
            raise UsageError(f"the scheduler connect timeout must be positive, got {timeout_s:g} s")
        check_scheduler_address(scheduler)
        made: list[Any] = []

        def client() -> tuple[Any, int]:
            c = distributed.Client(scheduler, timeout=timeout_s, set_as_default=False)
            made.append(c)
            info = c.scheduler_info()
            threads = sum(int(w.get("nthreads", 1)) for w in info.get("workers", {}).values())
            return c, max(1, threads)

        try:
            # the probe proves a scheduler answers; the client's own handshake then has
            # a deadline too, in case the peer stops answering in between
            probe_scheduler(scheduler, timeout_s)
            return within(timeout_s + 2.0, client, "scheduler client")
        except SchedulerUnreachable as exc:
            for c in made:  # a client made before a deadline passed is not kept
                threading.Thread(target=c.close, daemon=True).start()
            raise UsageError(
                f"cannot reach the Dask scheduler at {scheduler} ({exc.why})",
                hint="start it with `dask scheduler` and workers with "
                     "`dask worker tcp://HOST:8786`, or drop --scheduler for a local cluster",
            ) from None

    def run(self, fn: TrialFn, trials: Iterable[Trial]) -> Iterator[dict[str, Any]]:
        """Batches of trials, two tasks in flight per worker, each record streamed
        back as its trial finishes (:func:`etrobo_dsl.trials.dask_batches.stream`)."""
        from etrobo_dsl.trials.dask_batches import stream

        return stream(self._client, fn, trials, self.workers)

    def close(self) -> None:
        client, self._client = getattr(self, "_client", None), None
        if client is not None:
            client.close()
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None
        self._end_settings()

    def _end_settings(self) -> None:
        settings, self._settings = getattr(self, "_settings", None), None
        if settings is not None:
            settings.__exit__(None, None, None)


def make_executor(engine: str = "local", *, workers: int | None = None,
                  scheduler: str | None = None,
                  connect_timeout_s: float | None = None) -> Executor:
    """The executor the CLI options name (``--engine``, ``--workers``, ``--scheduler``);
    ``connect_timeout_s`` bounds the wait for a scheduler (default
    :data:`DASK_CONNECT_TIMEOUT_S`)."""
    if scheduler and engine == "local":
        engine = "dask"  # an address only makes sense for the cluster engine
    if engine == "local":
        return LocalExecutor(workers)
    if engine == "dask":
        return DaskExecutor(scheduler, workers, connect_timeout_s=connect_timeout_s)
    raise UsageError(f"unknown engine '{engine}'", hint="use --engine local or --engine dask")
