"""``etrobo-dsl sim STRATEGY...``: simulate strategies and print their score.

Each strategy runs on its course (``--course`` overrides it for all of them); with
several (the L and R strategies) the combined L + R result follows. A strategy with
lint errors is refused with the lint output (exit 1).
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterator, Mapping, Sequence

from etrobo_dsl.errors import StrategyError

if TYPE_CHECKING:  # rich is imported by the human output only (``--json`` needs none)
    from rich.console import Console


def seed_value(text: str) -> int:
    """``--seed``: a whole number 0 or more (the simulator's random generator takes no other)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid int value: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more, got {value}")
    return value


def add_color(parser: argparse.ArgumentParser) -> None:
    """``--color``, as ``lint`` has it."""
    parser.add_argument("--color", choices=("auto", "always", "never"), default="auto",
                        help="colour the output (auto: only on a terminal)")


def add_common(parser: argparse.ArgumentParser) -> None:
    """Options ``sim`` and ``score`` share."""
    add_color(parser)
    parser.add_argument("--seed", type=seed_value, default=0, metavar="N",
                        help="simulator seed, 0 or more (default 0)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                        help="override a param, e.g. --set back_up=20mm (repeatable)")
    parser.add_argument("--randomize", action="append", default=[], metavar="KEYS",
                        help="comma-separated: battery,light,noise,motor,pose,train,layout; or all "
                        "or none (default: none, one nominal run; trials and sweep default to all)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("strategies", nargs="*", metavar="STRATEGY", help="strategy files (.etr/.yaml)")
    parser.add_argument("--trial", metavar="FILE.jsonl:K",
                        help="replay trial K of a trials results file (its strategy, seed, "
                        "randomization and settings); the trace goes to --trace or FILE.trialK.npz")
    parser.add_argument("--course", metavar="COURSE", help="course to run on (default: the strategy's `course`)")
    add_common(parser)
    parser.add_argument("--trace", metavar="FILE",
                        help="write a trace of the run to exactly FILE (an .npz archive, for "
                        "'etrobo-dsl plot'); with several strategies, one each: FILE's name with "
                        "-STRATEGY_STEM before its suffix (run-r_course.npz), each printed")
    parser.add_argument("--plot", metavar="FILE.png",
                        help="draw the run (course, path, signals) to FILE.png; with several "
                        "strategies named like --trace's files")
    parser.add_argument("--events", action="store_true",
                        help="list the event log (with --json: in the object)")
    add_start_arguments(parser)


def add_start_arguments(parser: argparse.ArgumentParser) -> None:
    """``--start`` and ``--from-item`` (sim, trials, sweep)."""
    parser.add_argument("--start", metavar="WHERE",
                        help="start there instead of at the course's start: s=14250mm (the rear "
                        "axle on the line at that course distance) or X,Y,HEADING (1200mm,800mm,90deg)")
    parser.add_argument("--from-item", metavar="NAME",
                        help="start the plan at this item, skipping the ones before it (with --start)")


def per_run_path(path: str | None, index: int, count: int, name: str) -> str | None:
    """``run.npz`` for one strategy; ``run-r_course.npz`` ... for several."""
    if path is None or count == 1:
        return path
    p = Path(path)
    return str(p.with_name(f"{p.stem}-{name}{p.suffix}"))


def _scratch(needed: bool) -> Any:
    """A temporary folder for the traces a plot needs (none, and no import, otherwise)."""
    if not needed:
        import contextlib

        return contextlib.nullcontext("")
    import tempfile

    return tempfile.TemporaryDirectory(prefix="etrobo-dsl-")


def simulate_all(args: argparse.Namespace, paths: Sequence[str], course: str | None,
                 trace: str | None = None, plot: str | None = None) -> list[dict[str, Any]]:
    """Run each strategy; lint errors print like ``lint`` and raise :class:`Refused`."""
    from etrobo_dsl.simulate import simulate

    from etrobo_dsl.sim.plot import check_image_path
    from etrobo_dsl.fileio import refuse_same_file
    from etrobo_dsl.tracefile import check_output_path

    # every output path is checked before the first run: a typo costs no simulation
    seen: dict[str, str] = {}
    for i, path in enumerate(paths):
        name = Path(path).stem
        trace_i = per_run_path(trace, i, len(paths), name)
        plot_i = per_run_path(plot, i, len(paths), name)
        if trace_i:
            check_output_path(trace_i, "trace")
        if plot_i:
            check_image_path(plot_i)
        refuse_same_file(trace_i, *paths)  # `--trace r.etr` would destroy the strategy
        refuse_same_file(plot_i, *paths)
        for out in (trace_i, plot_i):
            if out and out in seen:  # a/x.etr and b/x.etr: the second run would overwrite the first's
                from etrobo_dsl.errors import UsageError

                raise UsageError(f"{seen[out]} and {path} would both write {out}",
                                 hint="simulate them one at a time, or rename one of the files")
            if out:
                seen[out] = path
    runs = []
    with _scratch(bool(plot and not trace)) as scratch:
        for i, path in enumerate(paths):
            name = Path(path).stem
            trace_i = per_run_path(trace, i, len(paths), name)
            plot_i = per_run_path(plot, i, len(paths), name)
            if plot_i and not trace_i:  # a plot needs a trace; not kept unless asked for
                trace_i = str(Path(scratch) / f"{i}-{name}.npz")
            try:
                run = simulate(path, course=course, seed=args.seed, overrides=args.overrides,
                               randomize=args.randomize, trace_path=trace_i,
                               events=bool(getattr(args, "events", False)),
                               start=getattr(args, "start", None),
                               from_item=getattr(args, "from_item", None))
            except StrategyError as err:
                print_refusal(path, err)
                raise Refused() from None
            if plot_i:
                run["plot"] = str(draw(run["trace"], plot_i, f"{run['strategy']} on {run['course']}"))
                if not trace:
                    del run["trace"]
            runs.append(run)
    return runs


def draw(trace_path: str, out: str, title: str) -> Path:
    """The simulator's picture of a run (course, path by state, signals)."""
    from etrobo_dsl.sim.plot import course_of, plot_run
    from etrobo_dsl.tracefile import load_trace

    trace = load_trace(trace_path)
    return plot_run(trace, course_of(trace), out, title=title)


class Refused(Exception):
    """A strategy had lint errors (already printed)."""


def print_refusal(path: str, err: StrategyError) -> None:
    """Lint findings as ``lint`` prints them; an error found while running, located."""
    from etrobo_dsl.lint import LintReport, format_diagnostics

    if not err.diagnostics:
        print(f"etrobo-dsl sim: error: {err}")
        return

    try:
        source = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        source = ""
    report = LintReport(path, source, tuple(err.diagnostics))  # type: ignore[arg-type]
    print(format_diagnostics([report], "text"))
    print(f"etrobo-dsl sim: {path}: not simulated (fix the errors above)")


def replay_trial(results: str, index: int, *, strategy: str | None = None, trace: str | None = None,
                 as_json: bool = False, events: bool = False) -> int:
    """Replay trial ``index`` of ``results``, print it as ``sim`` does, keep its trace."""
    from etrobo_dsl.tracefile import check_output_path
    from etrobo_dsl.trials.replay import default_trace_path, find_trial, replay

    record = find_trial(results, index)
    trace = trace or default_trace_path(results, index)
    check_output_path(trace, "trace")
    try:
        run = replay(record, strategy=strategy, trace_path=trace, events=events)
    except StrategyError as err:
        print_refusal(strategy or str(record["path"]), err)
        return 1
    if as_json:
        print(json.dumps(run, indent=2, default=str))
    else:
        print(f"trial {index} of {results}:")
        print_run(run, events=events)
    return 0


@contextlib.contextmanager
def _collector_paused() -> Iterator[None]:
    """Python's cyclic garbage collector off while the command simulates. The set-up
    allocates the long-lived objects of a run (modules, the IR, the course), which every
    older-generation collection walks again for nothing. A run leaves only a few
    objects in reference cycles (tests/sim/test_collector_pause.py keeps it far from one
    a tick), so keeping them until the command ends costs little memory; the trials
    engine, which runs thousands of trials in one process, keeps the collector."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.errors import UsageError
    from etrobo_dsl.simulate import combine

    COLOR["mode"] = args.color
    if args.trial:
        from etrobo_dsl.trials.replay import parse_trial_ref

        if len(args.strategies) > 1 or args.course or args.overrides or args.randomize \
                or args.seed or args.plot:
            raise UsageError("--trial replays the trial's own setting: give no --course, --seed, "
                             "--set, --randomize or --plot, and at most the strategy file")
        results, index = parse_trial_ref(args.trial)
        return replay_trial(results, index, strategy=args.strategies[0] if args.strategies else None,
                            trace=args.trace, as_json=args.json, events=bool(args.events))
    if not args.strategies:
        raise UsageError("give a strategy file (or --trial FILE.jsonl:K)")
    try:
        with _collector_paused():
            runs = simulate_all(args, args.strategies, args.course, args.trace, args.plot)
    except Refused:
        return 1
    combined = combine(runs) if len(runs) > 1 else None
    if args.json:
        obj: Any = runs[0] if combined is None else {"runs": runs, "combined": combined}
        print(json.dumps(obj, indent=2, default=str))
        return 0
    for r in runs:
        print_run(r, events=bool(args.events))
    if combined is not None:
        print_combined(runs, combined)
    return 0



# ---------------------------------------------------------------------- human output
def _s(value: Any, signed: bool = False) -> str:
    if value is None:
        return "–"
    return f"{float(value):+.2f} s" if signed else f"{float(value):.2f} s"


#: ``--color`` of the command that is printing (auto: colour only on a terminal)
COLOR = {"mode": "auto"}


def _console() -> Console:
    from rich.console import Console

    class _PipeConsole(Console):
        """rich's Console, but a closed pipe (``sim ... | head``) ends the command the way
        the CLI ends it everywhere (exit 0), not with rich's own ``SystemExit(1)``."""

        def on_broken_pipe(self) -> None:
            import os
            import sys

            self.quiet = True
            try:  # nothing more reaches the closed pipe, not even the flush at exit
                os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            except (OSError, ValueError):  # stdout is not a file descriptor (captured)
                pass
            raise BrokenPipeError

    mode = COLOR["mode"]
    force = True if mode == "always" else (False if mode == "never" else None)
    con = _PipeConsole(highlight=False, force_terminal=force)
    if not con.is_terminal or mode == "always" and not _stdout_tty():
        # piped or captured: wide enough for the tables, no wrapping
        con = _PipeConsole(highlight=False, width=120, force_terminal=force)
    return con


def _stdout_tty() -> bool:
    import sys

    return bool(getattr(sys.stdout, "isatty", lambda: False)())


def print_run(r: Mapping[str, Any], *, events: bool = False) -> None:
    """The human summary of one run: score, plan items against budgets, difficult
    sections cleared or not and why, the failure."""
    from rich.markup import escape
    from rich.table import Table

    from etrobo_dsl.textsafe import escape_controls

    def user(text: Any) -> str:  # a path or --set text: no markup, no terminal controls
        return escape(escape_controls(str(text)))

    con = _console()

    def line(text: str, **kw: Any) -> None:  # one line of text: a path in it is never broken
        con.print(text, soft_wrap=True, **kw)

    done = "[green]completed[/]" if r["completed"] else "[red]not completed[/]"
    line(f"[bold]{user(r['strategy'])}[/] ({user(r['path'])}) on course [bold]{user(r['course'])}[/], "
         f"seed {r['seed']}: {done}")
    if r.get("overrides"):
        line("  overrides: " + ", ".join(user(o) for o in r["overrides"]))
    line(f"  run time {_s(r['run_time_s'])}   bonus {_s(r['bonus_s'])}   "
         f"[bold]result {_s(r['result_time_s'], signed=True)}[/]")
    if r.get("reason"):
        line("  why: " + escape(r["reason"]))
    plan = [s for s in r["sections"] if s.get("kind") == "plan"]
    if plan:
        t = Table(title="plan", title_justify="left", show_edge=False, pad_edge=False)
        for col in ("item", "start", "end", "time", "checkpoint", "budget", ""):
            t.add_column(col, justify="left" if col in ("item", "") else "right")
        for s in plan:
            verdict = {True: "[green]met[/]", False: "[red]missed[/]", None: ""}[s.get("budget_met")]
            if s.get("end_s") is None:
                verdict = ("[red]not finished[/]" if s.get("start_s") is not None else "[dim]not reached[/]")
                if s.get("budget_met") is False:
                    verdict += " [red](budget missed)[/]"
            t.add_row(s["name"], _s(s.get("start_s")), _s(s.get("end_s")), _s(s.get("time_s")),
                      _s(s.get("checkpoint_s")), _s(s.get("budget_s")), verdict)
        con.print(t)
    difficult = [s for s in r["sections"] if s.get("kind") == "difficult"]
    if difficult:
        t = Table(title="difficult sections", title_justify="left", show_edge=False, pad_edge=False)
        for col in ("section", "", "bonus", "why"):
            t.add_column(col, justify="right" if col == "bonus" else "left")
        for s in difficult:
            ok = "[green]cleared[/]" if s["cleared"] else "[red]not cleared[/]"
            t.add_row(s["name"], ok, _s(s["bonus_s"]), escape(str(s.get("reason") or s.get("why") or "")))
        con.print(t)
    f = r.get("failure")
    if f:
        parts = [f"[red]failure: {f.get('kind')}[/]"]
        if f.get("t_s") is not None:
            parts.append(f"at {float(f['t_s']):.2f} s")
        for key in ("section", "state"):
            if f.get(key):
                parts.append(f"{key} {f[key]}")
        if f.get("source"):
            parts.append(f"({user(f['source'])})")
        if f.get("detail"):
            parts.append(f"— {user(f['detail'])}")
        line("  " + " ".join(parts))
    line(f"  [dim]{timing(r)}[/]")
    if r.get("trace"):
        line(f"  trace: {user(r['trace'])}")
    if r.get("plot"):
        line(f"  plot: {user(r['plot'])}")
    if events and isinstance(r["events"], list):
        for e in r["events"]:
            where = f"  ({e['where']})" if e["where"] else ""
            detail = f" {e['detail']}" if e["detail"] else ""
            line(f"    {e['t_s']:8.3f} s  {e['kind']:<13} {e['name']}{detail}{where}", markup=False)
    con.print()


#: how the summary names where the course raster came from (``raster`` in the object)
RASTER_NOTE = {"drawn, cached": "course drawn; cached for next time",
               "drawn": "course drawn; not cached",
               "disk cache": "course from cache", "memory": "course already drawn"}


def timing(r: Mapping[str, Any]) -> str:
    """"simulated 16.60 s in 0.06 s (277x real time); set-up 0.68 s (...)": the closed
    loop's speed apart from the one-off set-up (older objects: the whole wall time)."""
    count = r["events"] if isinstance(r["events"], int) else len(r["events"])
    run_s = r.get("run_wall_s")
    if run_s is None:
        wall = r.get("wall_time_s") or 0.0
        speed = r["sim_time_s"] / wall if wall else 0.0
        return (f"simulated {r['sim_time_s']:.2f} s in {wall:.2f} s wall "
                f"({speed:.0f}x real time), {count} events")
    speed = r["sim_time_s"] / run_s if run_s else 0.0
    text = f"simulated {r['sim_time_s']:.2f} s in {run_s:.2f} s ({speed:.0f}x real time)"
    if r.get("setup_s") is not None:
        text += f"; set-up {float(r['setup_s']):.2f} s"
        note = RASTER_NOTE.get(str(r.get("raster", "")))
        if note:
            text += f" ({note})"
    return f"{text}; {count} events"


def course_label(run: Mapping[str, Any]) -> str:
    """``R`` for a shipped course, the file's stem for a course file."""
    from etrobo_dsl.locate import is_path

    course = str(run.get("course"))
    return Path(course).stem if is_path(course) else course


def combined_title(runs: Sequence[Mapping[str, Any]]) -> str:
    """What the table adds up: the team result only for one L and one R run."""
    courses = [course_label(r) for r in runs]
    if len(courses) == 1:
        return f"result ({courses[0]})"
    if sorted(courses) == ["L", "R"]:
        return "combined result (L + R)"
    return (f"combined result ({' + '.join(courses)}): not a team result, which is one L "
            "and one R run")


def print_combined(runs: Sequence[Mapping[str, Any]], combined: Mapping[str, Any]) -> None:
    """The team result: each course's run time, bonus and result, and their sum."""
    from rich.table import Table

    con = _console()
    t = Table(title=combined_title(runs), title_justify="left", show_edge=False, pad_edge=False)
    for col in ("course", "strategy", "run time", "bonus", "result", "sections", "budgets"):
        t.add_column(col, justify="left" if col in ("course", "strategy") else "right")
    for r in runs:
        diff = [s for s in r["sections"] if s.get("kind") == "difficult"]
        cleared = sum(1 for s in diff if s["cleared"])
        b = r.get("budgets", {})
        t.add_row(str(r["course"]), str(r["strategy"]), _s(r["run_time_s"]), _s(r["bonus_s"]),
                  _s(r["result_time_s"], signed=True), f"{cleared}/{len(diff)}",
                  f"{b.get('met', 0)}/{b.get('met', 0) + b.get('missed', 0)}")
    t.add_row("[bold]total[/]", "", _s(combined["run_time_s"]), _s(combined["bonus_s"]),
              f"[bold]{_s(combined['result_time_s'], signed=True)}[/]",
              f"{combined['sections_cleared']}/{combined['sections_total']}",
              f"{combined['budgets_met']}/{combined['budgets_met'] + combined['budgets_missed']}")
    con.print(t)
