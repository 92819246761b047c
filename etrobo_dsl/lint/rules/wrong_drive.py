"""A primitive or argument the robot's drive does not have.

A robot profile declares its drive (`drive:` in the profile YAML, docs/robots.md): a
`steered_trike` (the NXTrike: two driven rear wheels, a steered front wheel) or a
`differential` robot (two driven wheels and a caster, such as `spike`). The catalog
says which drives each primitive and argument work on (`etrobo-dsl primitives`). On a
differential robot `steer=` does not exist (it turns by wheel speeds) and the
`steering` reading neither; on a trike a `circle_turn` tighter than its steering
allows cannot be driven.

Failing example (etr):

    strategy demo
    robot spike
    plan {
      section turn { do drive(steer=55 deg, left=60 %, right=10 %, distance=50 mm) until done }
    }

Passing example (etr):

    strategy demo
    robot spike
    plan {
      section turn { do drive(left=60 %, right=10 %, distance=50 mm) until done }
    }

Failing example (yaml):

    strategy: demo
    robot: spike
    plan:
      - section: turn
        do: turn(angle=90 deg, steer=40 deg)
        until: done

Passing example (yaml):

    strategy: demo
    robot: spike
    plan:
      - section: turn
        do: turn(angle=90 deg)
        until: done
"""

from __future__ import annotations

import math
from typing import Iterator

from etrobo_dsl.catalog import ParamSpec, Primitive
from etrobo_dsl.diagnostics import Diagnostic, Severity
from etrobo_dsl.ir import Arg, Call, Machine, Span
from etrobo_dsl.lint.context import LintContext
from etrobo_dsl.lint.types import name_span
from etrobo_dsl.robot import RobotProfile

CODE = "E109"
NAME = "wrong-drive"
SEVERITY = Severity.ERROR

_KIND = {"steered_trike": "a steered trike", "differential": "a differential drive"}


def check(ctx: LintContext) -> Iterator[Diagnostic]:
    robot = ctx.robot
    if robot is None:
        return
    drive = robot.drive
    for node, prim, machine in ctx.primitive_nodes:
        if drive not in prim.drives:
            yield Diagnostic(CODE, NAME, SEVERITY,
                             f"{prim.name} is for {_KIND.get(prim.drives[0], prim.drives[0])}; robot "
                             f"'{robot.name}' is {_KIND.get(robot.drive, robot.drive)}",
                             name_span(node.span, prim.name), _primitive_hint(prim, robot))
        elif isinstance(node, Call):
            yield from _arguments(ctx, node, prim, robot, machine)


def _arguments(ctx: LintContext, call: Call, prim: Primitive, robot: RobotProfile,
               machine: Machine | None) -> Iterator[Diagnostic]:
    for index, arg in enumerate(call.args):
        spec = prim.param(arg.name) if arg.name is not None else (
            prim.params[index] if index < len(prim.params) else None)
        if spec is None:
            continue  # unknown-argument reports it
        if robot.drive not in spec.drives:
            yield Diagnostic(CODE, NAME, SEVERITY,
                             f"{prim.name}({spec.name}=...) does not apply to robot '{robot.name}' "
                             f"({_KIND.get(robot.drive, robot.drive)})", _arg_span(arg),
                             _argument_hint(prim, spec, robot))
        elif prim.name == "circle_turn" and spec.name == "radius" and not robot.differential:
            problem = _too_tight(ctx, arg, robot, machine)
            if problem is not None:
                yield Diagnostic(CODE, NAME, SEVERITY, problem[0], _arg_span(arg), problem[1])


def _arg_span(arg: Arg) -> Span | None:
    return name_span(arg.span, arg.name) if arg.name is not None else arg.span


def _primitive_hint(prim: Primitive, robot: RobotProfile) -> str:
    if robot.differential:
        return (f"{robot.name} has no steering to read; it turns by wheel speeds "
                "(heading, left_encoder and right_encoder show the turn)")
    return f"{prim.name} needs a robot whose profile says drive: {prim.drives[0]}"


def _argument_hint(prim: Primitive, spec: ParamSpec, robot: RobotProfile) -> str:
    if prim.name == "turn":
        return f"{robot.name} pivots on the spot: remove {spec.name}=, or use circle_turn(radius=...) for an arc"
    return (f"{robot.name} turns by wheel speeds: remove {spec.name}= and set left/right, "
            "or use turn(angle=...) / circle_turn(radius=...)")


def _too_tight(ctx: LintContext, arg: Arg, robot: RobotProfile,
               machine: Machine | None) -> tuple[str, str] | None:
    """(message, hint) when a trike cannot steer the radius, else None."""
    radius = ctx.analysis.const(arg.value, machine)
    limit = robot.limits.get("steer_limit_deg")
    wheelbase = robot.section("geometry").get("wheelbase_mm")
    if radius is None or not limit or not isinstance(wheelbase, (int, float)) or limit >= 90.0:
        return None
    tightest = float(wheelbase) / math.tan(math.radians(limit))
    if radius >= tightest - 1e-9:
        return None
    return (f"circle_turn(radius=...): {radius:g} mm is tighter than robot '{robot.name}' can "
            f"steer (at least {tightest:.0f} mm: steering +-{limit:g} deg, wheelbase {wheelbase:g} mm)",
            f"use radius >= {math.ceil(tightest)} mm, or turn(angle=...) for the tightest turn")
