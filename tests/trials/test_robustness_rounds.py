"""``robustness``: edges and items searched side by side, probes run in one stream, the
results file read once for ``--resume``."""

from __future__ import annotations

import argparse
import json
import random
from pathlib import Path
from typing import Any, Iterable, Iterator

from hypothesis import given, settings
from hypothesis import strategies as st

from etrobo_dsl.trials.executor import Executor, LocalExecutor
from etrobo_dsl.trials.probes import ProbeRunner, index_results
from etrobo_dsl.trials.robustness import Item, Probe, collect_items, decisive, find_window, find_windows
from etrobo_dsl.trials.spec import Trial, error_record, execute, make_trials

from test_robustness import STRATEGY
from test_robustness_search import _record


def _fake(low: float, high: float):
    def probe(item: Item, value: float) -> Probe:
        ok = low <= value <= high
        return Probe(value, ok, 1.0 if ok else 0.0, "" if ok else ("short" if value < low else "long"))
    return probe


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-50, 99), st.floats(101, 400)), min_size=1, max_size=6),
       st.integers(1, 5))
def test_side_by_side_windows_are_the_windows_found_one_value_at_a_time(
        edges: list[tuple[float, float]], width: int) -> None:
    items = [Item(f"x{i}", "literal", 100.0, "mm") for i in range(len(edges))]
    fakes = {it.name: _fake(lo, hi) for it, (lo, hi) in zip(items, edges)}
    rounds: list[int] = []

    def many(asks: Any) -> list[Probe]:
        rounds.append(len(asks))
        return [fakes[it.name](it, v) for it, v in asks]

    together = find_windows(items, many, width=width)
    alone = [find_window(it, fakes[it.name]) for it in items]
    assert [w.item for w in together] == items
    assert [(w.low, w.high, w.low_reason, w.high_reason, [p.value for p in w.probes])
            for w in together] == [(w.low, w.high, w.low_reason, w.high_reason,
                                    [p.value for p in w.probes]) for w in alone]
    for w in together:  # listed as one at a time: the lower edge's probes first
        values = [p.value for p in w.probes]
        assert values == sorted(values, key=lambda v: v > 100.0)
    # both edges of every item under way are asked in the same round
    assert max(rounds) == min(2 * width, 2 * len(items))


def fail_from_one(trial: Trial) -> dict[str, Any]:
    """Trial 0 clears, every later one fails (module level: picklable)."""
    return _record(trial.index, trial.index == 0, (trial.index == 0,))


def clear_all(trial: Trial) -> dict[str, Any]:
    return _record(trial.index, True, (True,))


class Shuffled(Executor):
    """Runs every trial it is handed, ``ahead`` at a time, and gives the records
    back in a random order (a stand-in for workers that finish out of order)."""

    def __init__(self, seed: int, ahead: int = 4) -> None:
        self.rng, self.ahead, self.handed = random.Random(seed), ahead, 0

    def run(self, fn: Any, trials: Iterable[Trial]) -> Iterator[dict[str, Any]]:
        todo = iter(trials)
        flight: list[Trial] = []
        while True:
            for trial in todo:
                flight.append(trial)
                self.handed += 1
                if len(flight) >= self.ahead:
                    break
            if not flight:
                return
            yield execute(fn, flight.pop(self.rng.randrange(len(flight))))


def _probes(tmp_path: Path) -> list[list[Trial]]:
    out = []
    for name in ("a", "b", "c"):
        path = tmp_path / f"{name}.etr"
        path.write_text(f"strategy {name}\n", encoding="utf-8")
        out.append(make_trials(path, 10))
    return out


def test_a_round_stops_handing_out_a_decided_probes_trials(tmp_path: Path) -> None:
    probes = _probes(tmp_path)
    fns = {"a": fail_from_one, "b": clear_all, "c": fail_from_one}

    def fn(trial: Trial) -> dict[str, Any]:
        return fns[Path(trial.strategy).stem](trial)

    with ProbeRunner(LocalExecutor(1), 10, 0.9, fn=fn) as runner:
        firsts = runner.run(probes)
    # a and c fail at trial 2 (two failures of ten decide), b passes at trial 8
    assert [len(f) for f in firsts] == [3, 9, 3]
    assert runner.ran == 3 + 9 + 3  # one worker in turn: not one trial more


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 6))
def test_the_first_records_do_not_depend_on_the_order_they_came_back(tmp_path_factory: Any,
                                                                      seed: int, ahead: int) -> None:
    probes = _probes(tmp_path_factory.mktemp("p"))
    fns = {"a": fail_from_one, "b": clear_all, "c": fail_from_one}

    def fn(trial: Trial) -> dict[str, Any]:
        return fns[Path(trial.strategy).stem](trial)

    engine = Shuffled(seed, ahead)
    with ProbeRunner(engine, 10, 0.9, fn=fn) as runner:
        firsts = runner.run(probes)
    # more records than decide may be there (a later trial came back first): the probe
    # is judged on the fewest that decide it, the same whatever the order
    judged = [[r["trial"] for r in f[:decisive(f, 10, 0.9)]] for f in firsts]
    assert judged == [[0, 1, 2], list(range(9)), [0, 1, 2]]
    assert runner.ran <= 15 + 3 * ahead  # never the 30 trials of three whole probes and more


def test_resume_reads_the_file_once_and_runs_only_what_is_missing(tmp_path: Path) -> None:
    probes = _probes(tmp_path)
    out = tmp_path / "r.jsonl"
    with ProbeRunner(LocalExecutor(1), 10, 0.9, out=out, fn=fail_from_one) as runner:
        runner.run(probes[:2])
    assert runner.ran == 6 and len(out.read_text().splitlines()) == 6
    # an error record of a trial and a line that is not a record: run again, passed over
    with out.open("a", encoding="utf-8") as fh:
        fh.write(json.dumps(error_record(probes[0][1], RuntimeError("lost"))) + "\nnot json\n")
    assert set(index_results(out)) == {t.key for p in probes[:2] for t in p[:3]} - {probes[0][1].key}
    with ProbeRunner(LocalExecutor(1), 10, 0.9, out=out, resume=True, fn=fail_from_one) as again:
        firsts = again.run(probes)
    assert [[r["trial"] for r in f] for f in firsts] == [[0, 1, 2]] * 3
    assert again.ran == 1 + 3  # the errored trial of a, and c's three


def test_a_setting_linted_by_the_report_is_not_linted_again_by_its_trials(
        tmp_path: Path, monkeypatch: Any) -> None:
    import etrobo_dsl.simulate as simulate
    from etrobo_dsl.cli.cmd_robustness import Prober
    from etrobo_dsl.lang import load_text
    from etrobo_dsl.trials import spec

    path = tmp_path / "lap.etr"
    path.write_text(STRATEGY.replace("LIMIT", "0"), encoding="utf-8")
    (tmp_path / "tmp").mkdir()
    args = argparse.Namespace(trials=2, seed=0, course=None, target=0.9)
    prober = Prober(args, path, [], (), None, tmp_path / "tmp", None)
    strategy = load_text(path.read_text(), str(path)).strategy
    item = next(it for it in collect_items(strategy, str(path)) if it.kind == "literal" and it.value == 0)
    trials = prober._prepare(item, 5.0, *prober._setting(item, 5.0))  # lap_end + 5 mm
    assert [t.index for t in trials] == [0, 1] and trials[0].strategy != str(path)
    calls: list[str] = []
    original = simulate.load_checked
    monkeypatch.setattr(simulate, "load_checked", lambda *a, **k: calls.append("lint") or original(*a, **k))
    report = spec.linted(trials[1].strategy, trials[1])
    assert calls == [] and report.strategy is not None
    assert "5 mm" in report.source  # the rewritten setting's lint, not the strategy's


def test_a_lint_of_another_text_is_not_kept_for_a_trial(tmp_path: Path) -> None:
    from etrobo_dsl.trials import spec
    from etrobo_dsl.trials.runner import check_strategy

    path, other = tmp_path / "a.etr", tmp_path / "b.etr"
    path.write_text(STRATEGY.replace("LIMIT", "0"), encoding="utf-8")
    other.write_text(STRATEGY.replace("LIMIT", "5"), encoding="utf-8")
    trial = make_trials(path, 1)[0]
    spec.keep_lint(str(path), trial, check_strategy(other))
    assert spec.linted(str(path), trial).source == path.read_text(encoding="utf-8")
