"""A primitive needs a sensor the robot profile does not list.

Each catalog primitive names the sensors it reads (`line_trace` the light sensor,
`train_passed` the sonar); each robot profile lists the sensors the robot carries
(`sensors:` in the profile YAML). A strategy for a robot without a sonar cannot
watch for the train.

Example (etr), for a robot profile `no_sonar` whose `sensors:` list lacks `sonar`:

    strategy demo
    robot no_sonar
    plan {
      section wait_train { do stop() until train_passed }
    }

The same strategy with `robot nxtrike` passes. In YAML: `robot: no_sonar`. A profile
file of your own is checked the same way when the lint is given it, e.g. from Python
`lint_file("s.etr", robot="my_robot.yaml")` (a shipped name works there too); the
finding is at the use of the primitive that needs the missing sensor.
"""

from __future__ import annotations

from typing import Iterator

from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.lint.context import LintContext

CODE = "E108"
NAME = "missing-sensor"
SEVERITY = Severity.ERROR


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    robot = ctx.robot
    if robot is None:
        return
    have, drive = set(robot.sensors), robot.drive
    for node, prim, _machine in ctx.primitive_nodes:
        if drive not in prim.drives:
            continue  # a primitive of another drive: wrong-drive reports it
        missing = [s for s in prim.sensors if s not in have]
        if missing:
            yield Diagnostic(CODE, NAME, SEVERITY,
                             f"{prim.name} needs the {', '.join(missing)} sensor(s), which "
                             f"robot '{robot.name}' does not have", node.span,
                             f"robot '{robot.name}' has: {', '.join(sorted(have)) or 'none'}")
