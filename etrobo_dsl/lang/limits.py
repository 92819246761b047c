"""Hard limits on input, so hostile or broken files end in a diagnostic, not a hang.

The numbers are far above anything a real strategy needs: the seed's largest
strategy (both courses, every section and machine) is a few hundred lines.
"""

from __future__ import annotations

#: bytes; a file above this is refused before it is parsed (E008). Lint time is linear
#: in size; measured with benchmarks/bench_lint_size.py, a strategy of ~10,000 states
#: fills 1 MB and lints in about 2 s CPU and 70 MB (5 MB would take ~10 s and 250 MB),
#: while the seed's largest strategy is a few KB: the limit refuses only wrong files.
MAX_INPUT_BYTES = 1_000_000

#: nesting of YAML mappings/lists. libyaml's scanner slows down quadratically with
#: flow nesting, so the reader stops at this depth while it streams the events.
MAX_YAML_DEPTH = 64

#: YAML nodes after expanding aliases (an "alias bomb" defines few nodes and refers to
#: them exponentially often)
MAX_YAML_NODES = 1_000_000

#: levels of one expression: every binary operator is one (``a + b + c`` is
#: ``(a + b) + c``, two levels), as are parentheses, calls, ``not`` and ``-``. The IR
#: is walked recursively by later layers, so it must stay far below Python's
#: recursion limit. Parsing stays linear in the length of a flat chain.
MAX_EXPR_DEPTH = 100

#: syntax errors reported per file before giving up
MAX_SYNTAX_ERRORS = 20

#: machines running one inside another (a state's ``do`` runs a sub-machine): the plan's
#: machine is level 1. The linter (E206) and the runtime refuse the same depth.
MAX_MACHINE_DEPTH = 16


def machine_depth_message(name: str, depth: int) -> tuple[str, str]:
    """The message and hint for a machine that would run ``depth`` levels deep."""
    return (f"machine '{name}' would run {depth} machines deep, one inside another; the limit is "
            f"{MAX_MACHINE_DEPTH}", "run some of them one after another (a state each) instead of nesting them")
