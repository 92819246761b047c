"""The trials of several robustness probes through one engine stream.

A probe is the N trials of one setting, judged on its first trials as soon as they
decide it (:func:`etrobo_dsl.trials.robustness.verdict`). :class:`ProbeRunner` runs
the probes of a round (every edge under way) side by side: their trials are handed out
in turns (trial 0 of each probe, then trial 1, ...), and a probe's trials stop being
handed out once its first trials decide it, so every worker keeps busy until the last
probe of the round is decided. Which trial came back first changes nothing: each
probe is judged on the records of its first trials in trial order
(:func:`etrobo_dsl.trials.robustness.decisive`).

The results file (``--out``) is opened once for the whole report. With ``--resume``
it is read once, at the start, into an index of where each trial's last finished
record is (its byte offset, not the record): a probe's records are read back from the
file when it is planned.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator, Sequence

from etrobo_dsl.trials.executor import Executor
from etrobo_dsl.trials.spec import Trial, TrialFn, simulate_trial
from etrobo_dsl.trials.store import ResultStore, check_results_path, record_problem


def index_results(path: str | Path) -> dict[str, int]:
    """Trial key → the byte offset of its last record in the results file at ``path``,
    for keys whose last record is a finished trial (``status`` ok); lines that are not
    records are passed over (nothing for a missing file)."""
    offsets: dict[str, int] = {}
    p = check_results_path(path)
    if not p.exists():
        return offsets
    with open(p, "rb") as fh:
        offset = 0
        for line in fh:
            record = _parse(line)
            if record is not None:
                if record.get("status") == "ok":
                    offsets[record["key"]] = offset
                else:
                    offsets.pop(record["key"], None)  # an error record is run again
            offset += len(line)
    return offsets


def _parse(line: bytes) -> dict[str, Any] | None:
    try:
        record = json.loads(line.decode("utf-8", errors="replace"))
    except ValueError:
        return None
    return record if record_problem(record) is None else None


@dataclass
class _Probe:
    trials: list[Trial]
    records: dict[str, dict[str, Any]] = field(default_factory=dict)
    #: the records of the first trials, in trial order, as far as all of them finished
    first: list[dict[str, Any]] = field(default_factory=list)
    done: bool = False

    def advance(self, n: int, target: float) -> None:
        from etrobo_dsl.trials.robustness import verdict

        while len(self.first) < len(self.trials):
            record = self.records.get(self.trials[len(self.first)].key)
            if record is None:
                break
            self.first.append(record)
        self.done = len(self.first) == len(self.trials) or verdict(self.first, n, target) is not None


class ProbeRunner:
    """Runs rounds of probes on ``engine``; ``ran`` counts the trials run (every record
    that came back, the ones a decided probe no longer needed included). Use as a
    context manager: the results file stays open (and locked) until it closes."""

    def __init__(self, engine: Executor, n: int, target: float, out: str | Path | None = None,
                 resume: bool = False, fn: TrialFn = simulate_trial) -> None:
        self.engine, self.n, self.target, self.fn = engine, n, target, fn
        self.out = out
        self.index = index_results(out) if out is not None and resume else {}
        self.store = ResultStore(out, resume=resume) if out is not None else None
        self.ran = 0

    def __enter__(self) -> "ProbeRunner":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        if self.store is not None:
            self.store.close()

    def _resumed(self, key: str) -> dict[str, Any] | None:
        offset = self.index.get(key)
        if offset is None or self.out is None:
            return None
        with open(self.out, "rb") as fh:
            fh.seek(offset)
            record = _parse(fh.readline())
        return record if record is not None and record["key"] == key else None

    def run(self, probes: Sequence[Sequence[Trial]]) -> list[list[dict[str, Any]]]:
        """Each probe's records of its first trials (in trial order), run until its
        first trials decide it (or all have run)."""
        states = [_Probe(list(trials)) for trials in probes]
        owners: dict[str, list[_Probe]] = {}
        for state in states:
            for trial in state.trials:
                owners.setdefault(trial.key, []).append(state)
                record = self._resumed(trial.key)
                if record is not None:
                    state.records[trial.key] = record
            state.advance(self.n, self.target)
        sent: set[str] = set()

        def todo() -> Iterator[Trial]:
            for i in range(max((len(s.trials) for s in states), default=0)):
                for state in states:
                    if state.done or i >= len(state.trials):
                        continue  # decided: the rest of its trials are not needed
                    trial = state.trials[i]
                    if trial.key not in state.records and trial.key not in sent:
                        sent.add(trial.key)
                        yield trial

        if not all(s.done for s in states):
            stream = self.engine.run(self.fn, todo())
            try:
                for record in stream:
                    if self.store is not None:
                        self.store.append(record)
                    self.ran += 1
                    for state in owners.get(record["key"], ()):
                        state.records[record["key"]] = record
                        state.advance(self.n, self.target)
                    if all(s.done for s in states):
                        break
            finally:
                close = getattr(stream, "close", None)
                if close is not None:
                    close()  # an engine's generator ends its workers when it is closed
        return [s.first for s in states]
