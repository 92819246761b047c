"""Running a set of trials: skip what a results file already holds, stream the rest.

``run_trials`` is what ``etrobo-dsl trials`` and ``sweep`` call; it is also the API for
scripts (``examples/experiments/``).  It validates the strategy and the overrides with
the linter before any trial runs, so a typo in ``--set`` costs nothing.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

from etrobo_dsl.errors import StrategyError, UsageError
from etrobo_dsl.trials.executor import Executor, LocalExecutor
from etrobo_dsl.trials.spec import Trial, TrialFn, simulate_trial
from etrobo_dsl.trials.store import BadLine, ResultStore, iter_results
from etrobo_dsl.trials.tally import Tally

#: called after each finished trial with (finished so far, total to run)
ProgressFn = Callable[[int, int], None]


class RecordsNotKept(RuntimeError):
    """``report.records`` of a run that kept only its summary."""


@dataclass
class RunReport:
    """What a call of :func:`run_trials` did.

    ``tally`` summarizes every planned trial that has a record (from the file and from
    this run): :meth:`summary`. The records themselves are kept only when the caller
    asked for them (``keep_records=True``); otherwise each went to the results file and
    to the tally as it arrived, so a long run's memory does not grow with its trials."""

    ran: int = 0
    skipped: int = 0
    #: the run stopped before its last trial because ``until`` said the records decide it
    stopped: bool = False
    bad_lines: list[BadLine] = field(default_factory=list)
    tally: Tally = field(default_factory=Tally)
    kept: list[dict[str, Any]] | None = None

    @property
    def records(self) -> list[dict[str, Any]]:
        """The planned trials' records in trial order (``keep_records=True`` only)."""
        if self.kept is None:
            raise RecordsNotKept("this run kept only its summary (report.summary()); "
                                 "pass keep_records=True to run_trials for the records")
        return self.kept

    def summary(self) -> dict[str, Any]:
        """:func:`etrobo_dsl.trials.summary.summarize` of the planned trials' records."""
        return self.tally.summary()


def check_strategy(path: str | Path, overrides: Sequence[str] = ()) -> Any:
    """Lint the strategy with the overrides and return the lint report; raise
    :class:`StrategyError` carrying the linter's text output when it has errors (an
    unknown param, a wrong unit, …)."""
    from etrobo_dsl.diagnostics import has_errors
    from etrobo_dsl.lint import format_diagnostics, lint_file

    report = lint_file(str(path), overrides=list(overrides))
    if has_errors(list(report.diagnostics)):
        text = format_diagnostics([report], "text")
        raise StrategyError(str(text).rstrip(), diagnostics=tuple(report.diagnostics))
    return report


def check_setting(strategy: Any, course: str | None = None, robot: str | None = None,
                  *, where: str | Path = "strategy") -> str:
    """Load the course and the robot profile the trials will run with and return the
    course name: ``course``, else the strategy's; ``robot``, else the strategy's, else
    ``nxtrike`` (as :func:`etrobo_dsl.simulate.simulate` chooses them).

    ``strategy`` is the IR of the linted strategy (``check_strategy(...).strategy``);
    ``where`` names it in the message.  Called before the first trial: an unknown
    course would otherwise make every trial an error record.  Raises the simulator's
    :class:`~etrobo_dsl.errors.CourseError` ("unknown course 'X' (known: …)", "unknown
    robot profile …") or a :class:`UsageError` when there is no course at all.
    """
    from etrobo_dsl.locate import strategy_course, strategy_robot
    from etrobo_dsl.robot import load_robot
    from etrobo_dsl.sim import load_course

    name = strategy_course(strategy, where, course)
    if not name:
        raise UsageError(f"{where}: no course to run on",
                         hint="give --course R|L, or `course R` in the strategy")
    load_course(name)
    load_robot(strategy_robot(strategy, where, robot))
    return str(name)


def run_trials(
    trials: Iterable[Trial],
    *,
    fn: TrialFn = simulate_trial,
    executor: Executor | None = None,
    out: str | Path | None = None,
    resume: bool = False,
    progress: ProgressFn | None = None,
    on_record: Callable[[dict[str, Any]], None] | None = None,
    keep_records: bool = False,
    tally: Tally | None = None,
    until: Callable[[list[dict[str, Any]]], bool] | None = None,
) -> RunReport:
    """Run the trials not yet in ``out``; the report summarizes every planned trial.

    Each record is appended to ``out`` the moment it arrives and counted in the
    report's tally; with ``keep_records`` the report also keeps the records (in trial
    order: ``report.records``). ``out`` is locked for the run (a second run on it is
    refused). With ``resume`` the trials ``out`` already holds are skipped and counted
    from the file, read line by line. On Ctrl-C the exception propagates after the
    file is closed; every finished record is in it. A full disk raises
    :class:`~etrobo_dsl.trials.store.ResultsWriteError` the same way. ``tally`` is the
    summary to fill (a sweep's keeps one per setting); a new :class:`Tally` by default.

    ``until(prefix)`` is called with the records of the first planned trials (in trial
    order, as far as every one of them has finished); when it returns True the run
    stops: trials not started are not run and running ones are given up (a results
    file holds only finished trials), and ``stopped`` is set. A run with ``until``
    keeps its records (the prefix is made of them).
    """
    planned = list(trials)
    keep_records = keep_records or until is not None
    position: dict[str, int] = {}
    for index, trial in enumerate(planned):
        position.setdefault(trial.key, index)
    report = RunReport(tally=tally if tally is not None else Tally())
    have: dict[str, dict[str, Any]] = {}
    # opened (and locked: another run on the same file is refused) before it is read
    store = ResultStore(out, resume=resume) if out is not None else None
    done: set[str] = set()
    if out is not None and resume:
        try:
            done = _resume_from(out, position, report, have if keep_records else None)
        except BaseException:
            store.close()  # type: ignore[union-attr]
            raise
    todo = [t for t in planned if t.key not in done]
    report.skipped = len(planned) - len(todo)
    prefix: list[dict[str, Any]] = []

    def decided() -> bool:
        while len(prefix) < len(planned):
            record = have.get(planned[len(prefix)].key)
            if record is None:
                break
            prefix.append(record)
        return until is not None and until(list(prefix))

    own = executor is None
    engine = executor if executor is not None else LocalExecutor()
    stream = None
    try:
        if progress is not None:
            progress(0, len(todo))
        if todo and until is not None and decided():
            todo, report.stopped = [], True
        stream = engine.run(fn, todo)
        for record in stream:
            if store is not None:
                store.append(record)
            report.tally.add(record, position.get(record["key"], len(planned)))
            if keep_records:
                have[record["key"]] = record
            report.ran += 1
            if on_record is not None:
                on_record(record)
            if progress is not None:
                progress(report.ran, len(todo))
            if until is not None and report.ran < len(todo) and decided():
                report.stopped = True
                break
    finally:
        close = getattr(stream, "close", None)
        if close is not None:
            close()  # an engine's generator ends its workers when it is closed
        if store is not None:
            store.close()
        if own:
            engine.close()
    if keep_records:
        report.kept = [have[t.key] for t in planned if t.key in have]
    return report


def _resume_from(out: str | Path, position: dict[str, int], report: RunReport,
                 keep: dict[str, dict[str, Any]] | None) -> set[str]:
    """The planned trials ``out`` holds a finished record of (the last record of a key
    wins; error records are run again), counted in ``report.tally`` (and kept in
    ``keep``). Two passes over the file, one line at a time: the first finds each key's
    last line, the second counts those records; neither holds the file's records."""
    last: dict[str, tuple[int, bool]] = {}
    for number, item in iter_results(out):
        if isinstance(item, BadLine):
            report.bad_lines.append(item)
        else:
            last[item["key"]] = (number, item.get("status") == "ok")
    done = {k for k, (_n, ok) in last.items() if ok and k in position}
    if done:
        for number, item in iter_results(out):
            if isinstance(item, dict) and item["key"] in done and last[item["key"]][0] == number:
                report.tally.add(item, position[item["key"]])
                if keep is not None:
                    keep[item["key"]] = item
    return done
