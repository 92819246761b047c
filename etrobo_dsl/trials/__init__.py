"""Trials: many randomized simulated runs, their success rates, sweeps and engines.

Public API (also what ``etrobo-dsl trials`` and ``sweep`` use)::

    from etrobo_dsl.trials import make_trials, run_trials, summarize, make_executor

    trials = make_trials("strategies/r_course.etr", 30, randomize=["all"])
    with make_executor("local", workers=2) as engine:
        report = run_trials(trials, executor=engine, out="results.jsonl")
    print(report.summary()["sections"])   # run_trials(..., keep_records=True).records: each record
"""

from etrobo_dsl.trials.executor import DaskExecutor, Executor, LocalExecutor, make_executor
from etrobo_dsl.trials.runner import RunReport, check_setting, check_strategy, run_trials
from etrobo_dsl.trials.spec import Trial, comparable, execute, make_trials, simulate_trial, trial_seed
from etrobo_dsl.trials.store import ResultStore, check_results_path, load_results
from etrobo_dsl.trials.summary import format_summary, summarize, wilson_interval
from etrobo_dsl.trials.sweep import Grid, grid_points, parse_grid

__all__ = [
    "DaskExecutor", "Executor", "Grid", "LocalExecutor", "ResultStore", "RunReport", "Trial",
    "check_results_path", "check_setting", "check_strategy", "comparable", "execute", "format_summary", "grid_points", "load_results",
    "make_executor", "make_trials", "parse_grid", "run_trials", "simulate_trial", "summarize",
    "trial_seed", "wilson_interval",
]
