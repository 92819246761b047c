"""The run's event log: every state change and event, with the DSL location behind it.

An event is recorded when something *changes* (a state is entered or left, a
transition fires, a plan item starts or ends, a value is produced, the watchdog
bites), never per tick, so logging costs nothing on the per-tick path.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterator

from etrobo_dsl.ir import Span

#: event kinds, in the order a reader meets them (docs/runtime.md)
KINDS = (
    "run_start",  # the run began (after calibration)
    "calibration",  # black/white/threshold in use
    "item_start",  # a plan item (section or run) began
    "item_end",  # a plan item ended (its `until` held, its machine finished)
    "budget",  # a budgeted plan item ended: its checkpoint time against the budget
    "machine_start",  # a machine (plan `run` or sub-machine) entered its initial state
    "state_enter",  # a state was entered (its entry actions follow)
    "state_exit",  # a state was left (its action stopped, exit actions run)
    "transition",  # a transition fired (the event that caused a state change)
    "timeout",  # a state's timeout fired
    "machine_done",  # a machine reached a final state
    "action",  # an instantaneous action ran (entry/exit/effect)
    "produce",  # an action produced a value (`-> layout`)
    "watchdog",  # the course time limit ended the run
    "device_end",  # the device ended the run (fall, course-out, stop button)
    "run_end",  # the run ended
)


@dataclass(frozen=True, slots=True)
class Event:
    """One entry of the event log. ``where`` is ``file:line:col`` or ``""``."""

    t_s: float
    kind: str
    name: str
    detail: str = ""
    where: str = ""

    def to_json(self) -> dict[str, object]:
        return {"t_s": round(self.t_s, 6), "kind": self.kind, "name": self.name,
                "detail": self.detail, "where": self.where}

    def __str__(self) -> str:
        at = f"  ({self.where})" if self.where else ""
        detail = f" {self.detail}" if self.detail else ""
        return f"{self.t_s:8.3f} s  {self.kind:<13} {self.name}{detail}{at}"


class EventLog:
    """Collects events; an optional listener (a trace recorder) sees each as it happens."""

    def __init__(self, listener: Callable[[Event], None] | None = None) -> None:
        self.events: list[Event] = []
        self.listener = listener
        #: the label of what is active now (``section`` or ``machine/state``), for traces
        self.label = ""
        #: the source span of what is active now (the watchdog reports it)
        self.where: Span | None = None

    def add(self, t_s: float, kind: str, name: str, detail: str = "",
            span: Span | None = None) -> Event:
        event = Event(t_s, kind, name, detail, str(span) if span is not None else "")
        self.events.append(event)
        if self.listener is not None:
            self.listener(event)
        return event

    def of_kind(self, kind: str) -> list[Event]:
        return [e for e in self.events if e.kind == kind]

    def __len__(self) -> int:
        return len(self.events)

    def __iter__(self) -> Iterator[Event]:
        return iter(self.events)
