"""Contest scoring (docs/facts.md, 2015 Advanced class) from the simulator's ground truth.

- Gates are passed in file order by the rear-axle centre crossing them forwards.
- Run time = time at the goal gate; 120 s (the limit) if it is never reached (assumption).
- Bonus = sum of the bonuses of cleared sections, minus ``penalty_s`` of a section whose
  ``no_contact`` thing was touched at any time (Shinkansen: touching the train costs
  30 s). A contact before the section's exit also loses its bonus.
  Sections after the goal still count while the time limit lasts (docs/facts.md); a cleared
  section counts even when the goal was not reached (assumption).
- Result time = run time − bonus; the team result is L + R (:func:`combine_scores`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from etrobo_dsl.sim.course import Course, Gate, Section
from etrobo_dsl.sim.geometry import segments_cross


def _forward(gate: Gate, ax: float, ay: float, bx: float, by: float) -> bool:
    """Did the move A→B cross the gate in the line's direction?"""
    if not segments_cross(ax, ay, bx, by, gate.a[0], gate.a[1], gate.b[0], gate.b[1]):
        return False
    rx, ry = gate.b[0] - gate.a[0], gate.b[1] - gate.a[1]  # left end → right end
    return (bx - ax) * -ry + (by - ay) * rx > 0  # forward = right-vector turned left 90 deg


@dataclass
class SectionState:
    section: Section
    t_enter: float | None = None
    t_exit: float | None = None
    climbed: bool = False
    touched: str = ""
    touched_t: float | None = None
    still_since: float | None = None
    t_parked: float | None = None
    inside_still: bool = False


class Scorer:
    """Follows a run tick by tick; :meth:`result` gives the score dictionary."""

    def __init__(self, course: Course) -> None:
        self.course = course
        self.gates = course.gates
        self.next_gate = 0
        self.gate_t: dict[str, float] = {}
        self.states = [SectionState(s) for s in course.sections]
        self.train_touched_t: float | None = None
        self.obstacles_touched: list[str] = []
        self.start_s = 0.0  # the course distance the run started at (start_at)

    def start_at(self, s_mm: float) -> None:
        """A run that starts mid-course (``--start``): the gates behind ``s_mm`` are not
        waited for; the sections keep their own entry and exit."""
        while self.next_gate < len(self.gates) and self.gates[self.next_gate].s_mm <= s_mm:
            self.next_gate += 1
        self.start_s = s_mm

    @property
    def goal_t(self) -> float | None:
        for g in self.gates:
            if g.goal:
                return self.gate_t.get(g.name)
        return None

    def moved(self, t: float, ax: float, ay: float, bx: float, by: float) -> list[str]:
        """Rear axle moved A→B during the tick ending at ``t``; returns gate/section events."""
        events = []
        if self.next_gate < len(self.gates):
            g = self.gates[self.next_gate]
            if _forward(g, ax, ay, bx, by):
                self.gate_t[g.name] = t
                self.next_gate += 1
                events.append(f"gate {g.name}")
        for st in self.states:
            s = st.section
            if st.t_enter is None:
                if _forward(s.entry, ax, ay, bx, by):
                    st.t_enter = t
                    events.append(f"enter {s.name}")
            elif st.t_exit is None and s.exit is not None and _forward(s.exit, ax, ay, bx, by):
                st.t_exit = t
                events.append(f"exit {s.name}")
        return events

    def wheels(self, boards: tuple[str, str, str]) -> None:
        """The boards under the three wheels (\"\" = the mat)."""
        for st in self.states:
            if st.section.on_boards and not st.climbed and st.t_exit is None \
                    and all(b in st.section.on_boards for b in boards):
                st.climbed = True

    def contact(self, t: float, obstacles: list[str], train: bool) -> None:
        if train and self.train_touched_t is None:
            self.train_touched_t = t
        for name in obstacles:
            if name not in self.obstacles_touched:
                self.obstacles_touched.append(name)
        for st in self.states:
            if st.touched:
                continue
            nc = st.section.no_contact
            if train and "train" in nc:
                st.touched, st.touched_t = "touched the train", t
            elif obstacles and "obstacles" in nc:
                st.touched, st.touched_t = f"touched obstacle {obstacles[0]} (moved it)", t

    def parking(self, t: float, space: str, inside: bool, still: bool) -> None:
        for st in self.states:
            if st.section.parked_in != space or st.t_enter is None or st.t_parked is not None:
                continue
            st.inside_still = inside and still
            if st.inside_still:
                if st.still_since is None:
                    st.still_since = t
                if t - st.still_since >= st.section.stop_s:
                    st.t_parked = t
            else:
                st.still_since = None

    def _section(self, st: SectionState, failure: dict[str, Any] | None) -> dict[str, Any]:
        s = st.section
        why = "cleared"
        # a contact after the section was cleared does not undo it, but still costs the penalty
        touched_in = bool(st.touched) and (st.t_exit is None or st.touched_t is None
                                           or st.touched_t <= st.t_exit)
        if st.t_enter is None and not touched_in:
            why = "behind the start" if s.entry.s_mm < self.start_s else "not reached"
        elif touched_in:
            why = st.touched
        elif s.on_boards and not st.climbed:
            why = f"did not get all wheels onto {', '.join(s.on_boards)}"
        elif s.exit is not None and st.t_exit is None:
            why = "fell in the section" if failure and failure["kind"] == "fall" else "did not reach the exit"
        elif s.parked_in and st.t_parked is None and not st.inside_still:
            why = f"not stopped inside {s.parked_in}"
        cleared = why == "cleared"
        t_done = st.t_exit if s.exit is not None else st.t_parked
        earned = (s.bonus_s if cleared else 0.0) - (s.penalty_s if st.touched else 0.0)
        return {"name": s.name, "kind": s.kind, "cleared": cleared, "bonus_s": earned, "why": why,
                "time_s": (t_done - st.t_enter) if (t_done is not None and st.t_enter is not None) else None,
                "t_enter_s": st.t_enter, "t_exit_s": t_done, "bonus_value_s": s.bonus_s}

    def result(self, t_end: float, failure: dict[str, Any] | None) -> dict[str, Any]:
        goal = self.goal_t
        limit = self.course.time_limit_s
        run_time = goal if goal is not None else limit
        sections = [self._section(st, failure) for st in self.states]
        bonus = sum(s["bonus_s"] for s in sections)
        return {"course": self.course.name, "completed": goal is not None, "run_time_s": run_time,
                "bonus_s": bonus, "result_time_s": run_time - bonus,
                "gates": [{"name": g.name, "passed": g.name in self.gate_t, "t_s": self.gate_t.get(g.name),
                           "goal": g.goal} for g in self.gates],
                "sections": sections, "failure": failure, "sim_time_s": t_end,
                "contacts": {"train_t_s": self.train_touched_t, "obstacles": list(self.obstacles_touched)}}


def combine_scores(*scores: dict[str, Any]) -> dict[str, Any]:
    """The team result: the sum over courses (docs/facts.md: L + R)."""
    return {"result_time_s": sum(s["result_time_s"] for s in scores),
            "run_time_s": sum(s["run_time_s"] for s in scores),
            "bonus_s": sum(s["bonus_s"] for s in scores),
            "completed": all(s["completed"] for s in scores),
            "courses": {s.get("course", str(i)): s for i, s in enumerate(scores)}}
