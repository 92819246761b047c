"""Watching runs: a self-contained HTML replay of traces, and the difference of two runs.

``build_replay(traces, course)`` turns traces into the page's data (decimated samples,
exact events, timelines per machine); ``write_replay`` inlines it with the page's own
script and style into one HTML file that needs no network and no etrobo-dsl to view.
``diff_traces(a, b)`` finds where two runs part (``etrobo-dsl diff``).

The course geometry is read from the simulator's course model when the page is built;
the page itself carries it as data.
"""

from etrobo_dsl.replay.diff import diff_traces, format_diff
from etrobo_dsl.replay.page import build_replay, write_replay

__all__ = ["build_replay", "write_replay", "diff_traces", "format_diff"]
