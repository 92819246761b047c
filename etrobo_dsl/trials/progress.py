"""A progress bar on a terminal, silence elsewhere (CI logs, pipes, tests)."""

from __future__ import annotations

import sys
from contextlib import contextmanager
from typing import Iterator, TextIO

from etrobo_dsl.trials.runner import ProgressFn


@contextmanager
def progress_bar(label: str, stream: TextIO | None = None,
                 enabled: bool | None = None, color: str = "auto") -> Iterator[ProgressFn]:
    """Yield a :data:`ProgressFn` that drives a rich bar on ``stream`` (stderr), or
    does nothing when the stream is not a terminal (or ``enabled`` is False);
    ``color="never"`` draws it without colour."""
    out = sys.stderr if stream is None else stream
    if enabled is None:
        enabled = bool(getattr(out, "isatty", lambda: False)())
    if not enabled:
        yield lambda done, total: None
        return
    from rich.console import Console
    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                               TimeElapsedColumn, TimeRemainingColumn)

    bar = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                   TimeElapsedColumn(), TimeRemainingColumn(),
                   console=Console(file=out, no_color=color == "never"), transient=True)
    task = bar.add_task(label, total=None)

    def update(done: int, total: int) -> None:
        bar.update(task, completed=done, total=total)

    # the bar starts at the first update, after the worker processes were forked,
    # so no child inherits the bar's refresh thread mid-write
    started = False

    def first(done: int, total: int) -> None:
        nonlocal started
        if not started and done > 0:
            bar.start()
            started = True
        update(done, total)

    try:
        yield first
    finally:
        if started:
            bar.stop()
