"""A requirement spec of the requirements file is tagged by no element.

Each spec should be realised somewhere: a section, a machine, a state, a param.
When several strategy files are linted together (`etrobo-dsl lint strategies/`),
coverage is counted over all of them, so specs realised on the other course are not
reported. The finding points into the requirements file.

Example: with a requirements file defining REQ01-11 and REQ01-12 and a strategy
tagging only `req REQ01-11`, REQ01-12 is reported; tag the state that realises it
(`state turn { ... req REQ01-12 }`) and the warning goes away.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Iterator, Sequence

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.rules.unknown_requirement import tagged

if TYPE_CHECKING:
    from etrobo_dsl.requirements import Requirements

CODE = "W602"
NAME = "uncovered-requirement"
SEVERITY = Severity.WARNING


def check_project(contexts: Sequence[LintContext]) -> Iterator[Diagnostic]:
    by_file: dict[str, tuple[Requirements, set[str]]] = {}
    for ctx in contexts:
        if ctx.requirements is None:
            continue
        _reqs, covered = by_file.setdefault(ctx.requirements.path, (ctx.requirements, set()))
        covered.update(rid for rid, _span in tagged(ctx))
    for reqs, covered in by_file.values():
        for spec in reqs.specs:
            if spec.id not in covered:
                yield Diagnostic(CODE, NAME, SEVERITY, f"requirement spec {spec.id} is not "
                                 "realised by any element of the linted strategies", spec.span,
                                 f"tag the element that realises it: `req {spec.id}`")
