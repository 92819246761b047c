"""Ctrl-C and SIGTERM during a run: stop at once, keep what finished, exit 130.

Inside :func:`stop_on_signals` the first SIGINT or SIGTERM raises
:exc:`KeyboardInterrupt` in the main thread, so the run unwinds as for Ctrl-C: the
executor ends its workers and the results file is closed with every finished record.
That clean-up takes about a second (a Dask cluster's the longest); a second signal in
it only says so, instead of raising in the middle of the clean-up or of the
interpreter's exit hooks (a traceback, and a pool left half shut); a third ends the
process at once with the same status (every record written so far is already in the
file: each line is flushed as it is written).
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
from typing import Any, Iterator

#: the exit status of an interrupted run (128 + SIGINT, what shells report for Ctrl-C)
EXIT_INTERRUPTED = 130

_SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def stop_on_signals() -> Iterator[None]:
    """Turn SIGINT/SIGTERM into one :exc:`KeyboardInterrupt`; a second is noted, a third
    exits at once. Outside the main thread it does nothing (signals are only
    delivered there)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    seen = 0

    def handler(signum: int, _frame: Any) -> None:
        nonlocal seen
        seen += 1
        if seen == 1:
            raise KeyboardInterrupt
        if seen == 2:
            os.write(2, b"etrobo-dsl: still stopping the workers (once more to quit at once)\n")
            return
        os.write(2, b"etrobo-dsl: interrupted again: quitting now\n")
        os._exit(EXIT_INTERRUPTED)

    old = {sig: signal.signal(sig, handler) for sig in _SIGNALS}
    try:
        yield
    finally:
        if not seen:  # after a signal the handler stays, for the exit hooks too
            for sig, previous in old.items():
                signal.signal(sig, previous)
