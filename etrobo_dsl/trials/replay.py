"""Replay one trial of a results file: the same strategy, course, seed, overrides and
randomization, so the run (and its trace) is the run the trial made.

``trials STRATEGY --out FILE --rerun K`` and ``sim --trial FILE:K`` both come here.
"""

from __future__ import annotations

import hashlib
import sys
from pathlib import Path
from typing import Any, Mapping

from etrobo_dsl.errors import UsageError

__all__ = ["default_trace_path", "find_trial", "parse_trial_ref", "replay"]


def parse_trial_ref(text: str) -> tuple[str, int]:
    """``results.jsonl:7`` → (``results.jsonl``, 7)."""
    path, sep, index = text.rpartition(":")
    if not sep or not path or not index.strip().isdigit():
        raise UsageError(f"--trial {text!r}: expected FILE.jsonl:K, K the trial number",
                         hint="e.g. --trial results.jsonl:7 (the trial numbers are in trials' output)")
    return path, int(index)


def find_trial(results: str | Path, index: int) -> dict[str, Any]:
    """The ok record of trial ``index`` in ``results``; a clear error when the file or
    the trial is not there, or when the number is ambiguous (a sweep's file)."""
    from etrobo_dsl.trials.store import load_results

    if not Path(results).is_file():
        raise UsageError(f"results file {str(results)!r} not found",
                         hint="give the --out file of an earlier trials run")
    loaded = load_results(results)
    found = [r for r in loaded.records.values() if r.get("trial") == index]
    if not found:
        known = sorted({r.get("trial") for r in loaded.records.values() if isinstance(r.get("trial"), int)})
        span = f"{known[0]}..{known[-1]}" if known else "none"
        raise UsageError(f"{results}: no trial {index} (trials in the file: {span})")
    if len(found) > 1:
        settings = "; ".join(_setting(r) for r in found[:4])
        raise UsageError(f"{results}: {len(found)} records are trial {index} (a sweep: {settings})",
                         hint="replay it with sim --seed N --randomize ... --set ... from the record")
    record = found[0]
    if record.get("status") != "ok":
        error = record.get("error") or {}
        raise UsageError(f"{results}: trial {index} raised {error.get('type', 'an error')}: "
                         f"{error.get('message', '')}; there is no run to replay")
    for field, kind in (("seed", int), ("path", str), ("randomize", list), ("overrides", dict)):
        if not isinstance(record.get(field), kind):
            raise UsageError(f"{results}: trial {index}: the record has no valid '{field}'")
    return record


def _setting(record: Mapping[str, Any]) -> str:
    return ", ".join(f"{k}={v}" for k, v in dict(record.get("overrides") or {}).items()) or "no overrides"


def default_trace_path(results: str | Path, index: int) -> str:
    """``results.jsonl`` → ``results.trial7.npz`` beside it."""
    p = Path(results)
    return str(p.with_name(f"{p.stem}.trial{index}.npz"))


def replay(record: Mapping[str, Any], *, strategy: str | None = None, trace_path: str | None = None,
           events: bool = False) -> dict[str, Any]:
    """Simulate the trial ``record`` again (``strategy`` replaces the recorded path)."""
    from etrobo_dsl.simulate import simulate

    path = strategy or str(record["path"])
    if not Path(path).is_file():
        raise UsageError(f"the trial's strategy {path!r} is not there",
                         hint="run from the directory trials ran in, or give the strategy file")
    _warn_if_changed(path, record)
    return simulate(path, course=record.get("course"), seed=int(record["seed"]),
                    overrides=[f"{k}={v}" for k, v in dict(record["overrides"]).items()],
                    randomize=list(record["randomize"]), trace_path=trace_path, events=events,
                    start=record.get("start"), from_item=record.get("from_item"))


def _warn_if_changed(path: str, record: Mapping[str, Any]) -> None:
    """A strategy edited since the trial ran replays a different run: say so (the
    trial's key hashes the strategy's text with the trial's setting)."""
    from etrobo_dsl.trials.spec import Trial

    sha = hashlib.sha256(Path(path).read_bytes()).hexdigest()[:12]
    keys = {Trial(strategy=path, index=int(record.get("trial", -1)),
                  base_seed=int(record.get("base_seed", 0)), seed=int(record["seed"]),
                  course=course,
                  overrides=tuple((str(k), str(v)) for k, v in dict(record["overrides"]).items()),
                  randomize=tuple(record["randomize"]), strategy_sha=sha).key
            # the record names the course it ran on; the key has it only when trials was given one
            for course in (None, record.get("course"))}
    if record.get("key") not in keys:
        print(f"etrobo-dsl: warning: {path} is not the file trial {record.get('trial')} ran "
              "(it changed since); this replays the file as it is now", file=sys.stderr)
