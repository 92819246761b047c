"""The shape of a catalog entry: the single source of truth about a primitive.

The binder, the linter, the JSON Schema, ``etrobo-dsl primitives`` and the docs are
all generated from / checked against these records. The catalog never imports the
runtime or the mechanisms (implementations register against names), so ``lint``
stays light.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import Iterable

from etrobo_dsl.robot import DIFFERENTIAL, DRIVES, STEERED_TRIKE
from etrobo_dsl.units import Dim

#: a primitive or argument that only a steered trike has (a front steering angle)
TRIKE_ONLY: tuple[str, ...] = (STEERED_TRIKE,)
__all__ = ["Kind", "RobotLimit", "ParamSpec", "Primitive", "DRIVES", "TRIKE_ONLY", "DIFFERENTIAL"]


class Kind(str, Enum):
    ACTION = "action"  # something the robot does in a state / section (`do`)
    CONDITION = "condition"  # a detector or reading usable in `on`/`until`/guards
    CONTROLLER = "controller"  # a line-trace controller used in `profile`


#: a bound that comes from the robot profile, e.g. RobotLimit("steer_limit_deg")
@dataclass(frozen=True, slots=True)
class RobotLimit:
    key: str  # key in the robot profile's `limits:` mapping
    negate: bool = False  # True for a lower bound of -limit


Bound = float | RobotLimit | None


@dataclass(frozen=True, slots=True)
class ParamSpec:
    """One argument of a primitive.

    ``dim`` is the dimension the value must have; a value in any unit of that
    dimension is accepted (and converted to the canonical unit). ``choices`` makes it
    an enum of bare words (``edge=left``). ``kind="profile"`` / ``"value"`` mean the
    argument names a profile / a produced value.
    """

    name: str
    dim: Dim | None = None
    default: float | str | None = None
    required: bool = False
    min: Bound = None
    max: Bound = None
    choices: tuple[str, ...] = ()
    kind: str = "quantity"  # quantity | enum | profile | value | bool | string
    doc: str = ""
    #: the robot drives (``drive:`` of the profile) this argument applies to
    drives: tuple[str, ...] = DRIVES


@dataclass(frozen=True, slots=True)
class Primitive:
    name: str
    kind: Kind
    params: tuple[ParamSpec, ...] = ()
    doc: str = ""
    #: events the primitive can raise while active (usable as `on EVENT`)
    events: tuple[str, ...] = ()
    #: whether the action completes by itself (raises `done`)
    completes: bool = False
    #: when not empty, a completing action completes only if at least one of these
    #: arguments is given (`drive` without `distance` or `time` runs for ever)
    completes_when: tuple[str, ...] = ()
    #: for a condition: "bool" (a detector) or a Dim (a reading to compare: distance)
    value: Dim | str | None = None
    #: for an action: the type of the value it produces (`-> layout`), if any
    produces: str | None = None
    #: whether a condition waits on a sensor event that may never come (lint W-rule)
    sensor_event: bool = False
    #: sensors of the robot profile this primitive needs (checked against the profile)
    sensors: tuple[str, ...] = ()
    #: requirement ids / element technologies this primitive realises (traceability)
    technology: str = ""
    #: the robot drives (``drive:`` of the profile) this primitive works on
    drives: tuple[str, ...] = DRIVES

    def completes_with(self, given: Iterable[str]) -> bool:
        """Whether the action completes when called with the arguments named ``given``."""
        if not self.completes:
            return False
        return not self.completes_when or any(n in self.completes_when for n in given)

    def param(self, name: str) -> ParamSpec | None:
        for p in self.params:
            if p.name == name:
                return p
        return None
