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
from etrobo_dsl.trials.store import BadLine, ResultStore, load_results

#: called after each finished trial with (finished so far, total to run)
ProgressFn = Callable[[int, int], None]


@dataclass
class RunReport:
    """What a call of :func:`run_trials` did."""

    #: the planned trials' records in trial order (from the file and from this run)
    records: list[dict[str, Any]] = field(default_factory=list)
    ran: int = 0
    skipped: int = 0
    #: the run stopped before its last trial because ``until`` said the records decide it
    stopped: bool = False
    bad_lines: list[BadLine] = field(default_factory=list)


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
    until: Callable[[list[dict[str, Any]]], bool] | None = None,
) -> RunReport:
    """Run the trials not yet in ``out`` and return every planned trial's record.

    Each record is appended to ``out`` the moment it arrives; ``out`` is locked for
    the run (a second run on it is refused). On Ctrl-C the exception propagates after
    the file is closed; every finished record is in it. A full disk raises
    :class:`~etrobo_dsl.trials.store.ResultsWriteError` the same way.

    ``until(prefix)`` is called with the records of the first planned trials (in trial
    order, as far as every one of them has finished); when it returns True the run
    stops: trials not started are not run and running ones are given up (a results
    file holds only finished trials), and ``stopped`` is set.
    """
    planned = list(trials)
    report = RunReport()
    have: dict[str, dict[str, Any]] = {}
    # opened (and locked: another run on the same file is refused) before it is read
    store = ResultStore(out, resume=resume) if out is not None else None
    if out is not None and resume:
        try:
            loaded = load_results(out)
        except BaseException:
            store.close()  # type: ignore[union-attr]
            raise
        report.bad_lines = loaded.bad_lines
        done = loaded.done()
        have = {k: r for k, r in loaded.records.items() if k in done}
    todo = [t for t in planned if t.key not in have]
    report.skipped = len(planned) - len(todo)
    fresh: dict[str, dict[str, Any]] = {}
    prefix: list[dict[str, Any]] = []

    def decided() -> bool:
        while len(prefix) < len(planned):
            key = planned[len(prefix)].key
            record = fresh.get(key) or have.get(key)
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
            fresh[record["key"]] = record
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
    have.update(fresh)
    report.records = [have[t.key] for t in planned if t.key in have]
    return report
