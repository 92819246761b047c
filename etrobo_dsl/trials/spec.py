"""What one trial is, how its seed is chosen, and the record it produces.

A trial is (strategy, parameter overrides, seed, course, randomization) → one result
record: the ``sim --json`` object plus ``key``, ``trial`` (index), ``seed``,
``base_seed``, ``overrides`` (a name → value text mapping), ``randomize``, ``path`` and
``status`` (``ok``, or ``error`` with ``error: {type, message, where}`` instead of the
simulator's fields).  Seeds are derived from the base seed and the trial index by a
hash, so the records do not depend on which engine or how many workers ran them.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

from etrobo_dsl.errors import UsageError

#: a trial function: takes a Trial, returns the ``sim --json`` dict of that run
TrialFn = Callable[["Trial"], Mapping[str, Any]]

#: record fields that measure the machine, not the run: they differ between repeats
#: of the same trial and are left out when records are compared
WALL_CLOCK_FIELDS = ("wall_time_s", "worker",
                     # simulate()'s set-up/run split and where the course raster came from
                     "setup_s", "course_s", "run_wall_s", "raster")


#: most trials one run may plan (``-n`` times the settings of a sweep): the planned
#: trials are held in memory, so this bounds what a run can take
MAX_TRIALS = 50_000


def check_trial_count(n: int, settings: int = 1) -> int:
    """``n`` trials for each of ``settings`` settings, refused (a :class:`UsageError`)
    unless ``n`` is at least 1 and the run plans at most :data:`MAX_TRIALS` trials."""
    if n < 1:
        raise UsageError(f"-n must be at least 1, got {n}")
    if n * settings > MAX_TRIALS:
        many = f"-n {n}" if settings == 1 else f"-n {n} times {settings} settings"
        raise UsageError(f"{many} is more than {MAX_TRIALS} trials, the limit of one run",
                         hint="split the run: --seed gives each part other trials")
    return n


#: what ``--randomize`` accepts if the simulator does not publish its own list
FALLBACK_RANDOMIZE_KEYS = ("battery", "light", "noise", "motor", "pose", "train", "layout")


def randomize_keys() -> tuple[str, ...]:
    """The disturbances the simulator can randomize (``etrobo_dsl.sim.RANDOMIZE_KEYS``)."""
    try:
        from etrobo_dsl.sim import RANDOMIZE_KEYS  # type: ignore[attr-defined]
    except ImportError:
        return FALLBACK_RANDOMIZE_KEYS
    return tuple(RANDOMIZE_KEYS)


def resolve_randomize(words: Iterable[str]) -> tuple[str, ...]:
    """Randomization keys from user words: ``all`` is every key, ``none`` (or nothing)
    is none; an unknown word is a usage error with a "did you mean"."""
    known = randomize_keys()
    items = [w.strip() for w in words if w.strip()]
    if items in (["none"], []):
        return ()
    if "all" in items:
        return tuple(sorted(known))
    unknown = [w for w in items if w not in known]
    if unknown:
        import difflib

        close = difflib.get_close_matches(unknown[0], known, n=1)
        raise UsageError(f"--randomize: unknown key '{unknown[0]}'"
                         + (f" (did you mean '{close[0]}'?)" if close else ""),
                         hint="keys: " + ", ".join(known) + ", all, none")
    return tuple(sorted(set(items)))


def trial_seed(base_seed: int, index: int) -> int:
    """The simulator seed of trial ``index`` of a run with ``base_seed``.

    A hash rather than ``base_seed + index`` so that neighbouring base seeds do not
    share trials (seed 0 trial 1 would otherwise equal seed 1 trial 0).
    """
    digest = hashlib.blake2b(f"etrobo-dsl-trial:{base_seed}:{index}".encode(), digest_size=4)
    return int.from_bytes(digest.digest(), "big") & 0x7FFF_FFFF


@dataclass(frozen=True)
class Trial:
    """One simulated run to do. Picklable (it crosses process and network borders)."""

    strategy: str
    index: int
    base_seed: int
    seed: int
    course: str | None = None
    overrides: tuple[tuple[str, str], ...] = ()
    randomize: tuple[str, ...] = ()
    strategy_sha: str = ""
    #: values of the simulated robot's profile moved for this trial (dotted keys,
    #: ``("motor.time_constant_s", 0.08)``); the program keeps the profile as written
    robot_values: tuple[tuple[str, float], ...] = ()
    #: extra keyword arguments for the trial function (kept out of the key)
    options: tuple[tuple[str, Any], ...] = field(default=(), compare=False)
    #: the strategy text, for workers on other machines where the path does not exist
    source: str = field(default="", compare=False, repr=False)

    @property
    def key(self) -> str:
        """Identity of the trial in a results file (what ``--resume`` matches on)."""
        ident = [self.strategy_sha or Path(self.strategy).name, self.course, self.base_seed,
                 self.index, [list(o) for o in self.overrides], sorted(self.randomize)]
        if self.robot_values:  # only then: the keys of every other trial stay as they were
            ident.append([list(v) for v in self.robot_values])
        text = json.dumps(ident, separators=(",", ":"), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def override_strings(self) -> list[str]:
        """The overrides as ``--set`` strings: ``["back_up=15 mm"]``."""
        return [f"{name}={value}" for name, value in self.overrides]


def make_trials(
    strategy: str | Path,
    n: int,
    *,
    base_seed: int = 0,
    course: str | None = None,
    overrides: Sequence[tuple[str, str]] = (),
    randomize: Iterable[str] = (),
    first_index: int = 0,
    robot_values: Sequence[tuple[str, float]] = (),
) -> list[Trial]:
    """The ``n`` trials of one setting. Every setting of a sweep uses the same seeds
    (common random numbers), so settings are compared on the same disturbances.
    ``n`` is at most :data:`MAX_TRIALS`."""
    check_trial_count(n)
    path = str(strategy)
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise UsageError(f"cannot read strategy {path}: {exc.strerror}") from None
    sha = hashlib.sha256(data).hexdigest()[:12]
    source = data.decode("utf-8", errors="replace")
    rand = resolve_randomize(randomize)
    ovr = tuple((str(k), str(v)) for k, v in overrides)
    moved = tuple((str(k), float(v)) for k, v in robot_values)
    return [
        Trial(strategy=path, index=i, base_seed=base_seed, seed=trial_seed(base_seed, i),
              course=course, overrides=ovr, randomize=rand, strategy_sha=sha, source=source,
              robot_values=moved)
        for i in range(first_index, first_index + n)
    ]


def with_traces(trials: Sequence[Trial], folder: str | Path) -> list[Trial]:
    """The trials, each writing its trace to ``folder/<strategy>-<index>.npz`` (the
    folder is made if missing). A trace is a trial function option, not part of the
    trial's key: ``--resume`` still matches trials run without it."""
    root = Path(folder).resolve()
    if root.exists() and not root.is_dir():
        raise UsageError(f"--traces {folder}: is a file, not a folder", hint="give a folder for the traces")
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"--traces {folder}: cannot make the folder: {exc.strerror or exc}") from None
    return [dataclasses.replace(t, options=t.options + (
        ("trace_path", str(root / f"{Path(t.strategy).stem}-{t.index:03d}.npz")),)) for t in trials]


def _header(trial: Trial) -> dict[str, Any]:
    """The trial's identity in its record. ``path`` is the path the run was asked for
    (a cluster worker may run a copy elsewhere); ``course`` is only set here when the
    trial chose one, so the simulator's resolved course name stays."""
    header: dict[str, Any] = {
        "key": trial.key,
        "trial": trial.index,
        "seed": trial.seed,
        "base_seed": trial.base_seed,
        "overrides": dict(trial.overrides),
        "randomize": list(trial.randomize),
        "path": trial.strategy,
    }
    if trial.course is not None:
        header["course"] = trial.course
    if trial.robot_values:
        header["robot_values"] = dict(trial.robot_values)
    return header


def ok_record(trial: Trial, result: Mapping[str, Any]) -> dict[str, Any]:
    """The record of a trial that ran: the simulate dict plus the trial's identity."""
    record = dict(result)
    record.update(_header(trial))
    record["status"] = "ok"
    return record


def error_record(trial: Trial, exc: BaseException) -> dict[str, Any]:
    """The record of a trial whose function raised: the cause, and where it came from."""
    record = _header(trial)
    record["status"] = "error"
    frames = traceback.extract_tb(exc.__traceback__)
    where = f"{frames[-1].filename}:{frames[-1].lineno}" if frames else None
    record["error"] = {"type": type(exc).__name__, "message": str(exc), "where": where}
    return record


def execute(fn: TrialFn, trial: Trial) -> dict[str, Any]:
    """Run ``fn(trial)`` and always return a record: an exception becomes an error
    record, so one bad trial never stops the run (it is the executor's unit of work)."""
    start = time.perf_counter()
    try:
        result = fn(trial)
        record = ok_record(trial, result)
    except Exception as exc:  # noqa: BLE001 - recorded with its cause, the run goes on
        record = error_record(trial, exc)
    record.setdefault("wall_time_s", time.perf_counter() - start)
    return record


def comparable(record: Mapping[str, Any]) -> dict[str, Any]:
    """The record without wall-clock fields: equal for equal trials on any engine."""
    return {k: v for k, v in record.items() if k not in WALL_CLOCK_FIELDS}


def local_strategy_path(trial: Trial) -> str:
    """The strategy file to run here: the trial's path, or, on a worker that does not
    have that file (a cluster node), a copy of the trial's text in a cache directory."""
    path = Path(trial.strategy)
    if path.is_file() or not trial.source:
        return str(path)
    import tempfile

    cache = Path(tempfile.gettempdir()) / "etrobo-dsl-trials"
    cache.mkdir(parents=True, exist_ok=True)
    copy = cache / f"{trial.strategy_sha}-{path.name}"
    if not copy.is_file():
        tmp = copy.with_suffix(copy.suffix + f".{os.getpid()}.tmp")
        tmp.write_text(trial.source, encoding="utf-8")
        os.replace(tmp, copy)  # atomic: workers sharing the cache never see half a file
    return str(copy)


#: lint reports of the strategies this process ran trials of (:func:`linted`)
_LINTED: dict[tuple[str, str, tuple[tuple[str, str], ...], str | None], Any] = {}
#: most reports kept (a sweep lints one per setting)
_LINTED_MAX = 32


def linted(path: str, trial: Trial) -> Any:
    """The lint report of ``trial``'s strategy at ``path`` with its overrides and
    course (:func:`etrobo_dsl.simulate.load_checked`), linted once per process: a
    worker reuses it for every later trial of the same setting. Kept only when the
    file's SHA-256 is the one the trial was planned with (``strategy_sha``), so a
    report always describes the text the trial's key names; otherwise (a file edited
    since, a trial made by hand) the strategy is linted for each trial as before."""
    from etrobo_dsl.simulate import load_checked

    key = (path, trial.strategy_sha, trial.overrides, trial.course)
    report = _LINTED.get(key)
    if report is not None:
        return report
    report = load_checked(path, trial.override_strings(), course=trial.course)
    try:
        same = hashlib.sha256(Path(path).read_bytes()).hexdigest()[:12] == trial.strategy_sha
    except OSError:
        same = False
    if same and trial.strategy_sha:
        _remember(key, report)
    return report


def keep_lint(path: str, trial: Trial, report: Any) -> None:
    """Remember ``report`` as the lint of ``trial``'s setting at ``path`` (what
    :func:`linted` would make): a caller that has just linted the same file with the
    same overrides and course (and checked its SHA) saves the trials the same lint; a
    pool forked afterwards inherits it. Kept only when the report's text is the one
    the trial names (its SHA-256 is ``strategy_sha``)."""
    text = getattr(report, "source", None)
    if not trial.strategy_sha or not isinstance(text, str) or \
            hashlib.sha256(text.encode("utf-8")).hexdigest()[:12] != trial.strategy_sha:
        return
    _remember((path, trial.strategy_sha, trial.overrides, trial.course), report)


def _remember(key: tuple[str, str, tuple[tuple[str, str], ...], str | None], report: Any) -> None:
    if key not in _LINTED and len(_LINTED) >= _LINTED_MAX:
        _LINTED.pop(next(iter(_LINTED)))
    _LINTED[key] = report


def simulate_trial(trial: Trial) -> dict[str, Any]:
    """The default trial function: one run of the simulator (``etrobo-dsl sim --json``),
    with the strategy linted once per process (:func:`linted`)."""
    from etrobo_dsl.simulate import simulate  # lazy: workers import the simulator once

    path = local_strategy_path(trial)
    options = dict(trial.options)
    if trial.robot_values:  # the simulated robot only: the lint (and its report) is the same
        options["robot_values"] = dict(trial.robot_values)
    return dict(
        simulate(
            path,
            course=trial.course,
            seed=trial.seed,
            overrides=tuple(trial.override_strings()),
            randomize=trial.randomize,
            checked=linted(path, trial),
            **options,
        )
    )


def prepare_simulation(trials: Sequence[Trial]) -> None:
    """Warm this process before it forks workers, so no worker pays the one-time costs
    again: the imports, the parser tables and each trial setting's lint report (by
    linting each strategy) and each course's reflectance raster (built by a simulator
    for the course)."""
    from etrobo_dsl.locate import strategy_course, strategy_robot
    from etrobo_dsl.sim import Simulator

    seen: set[tuple[str, str | None]] = set()
    for trial in trials:
        local = local_strategy_path(trial)
        report = linted(local, trial)  # the forked workers inherit the reports too
        if (trial.strategy, trial.course) in seen:
            continue
        seen.add((trial.strategy, trial.course))
        course = strategy_course(report.strategy, local, trial.course)
        if course:
            Simulator(course=course, robot=strategy_robot(report.strategy, local), seed=0).close()


#: the executor calls ``fn.prepare(trials)`` (if present) before forking workers
simulate_trial.prepare = prepare_simulation  # type: ignore[attr-defined]
