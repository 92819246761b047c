"""The summary of many trials, kept up to date as their records arrive.

``run_trials`` feeds each record to a :class:`Tally` the moment it comes back and then
lets it go (the record itself is in the results file), so a run of thousands of trials
holds counts, per-section tallies and the few numbers the quantiles need, not the
records: per trial, about one 8-byte float per timed value (result and run time, each
cleared section's time, each plan item's times) and the trial number of a run that
failed (the summary lists those).

Records may arrive in any order (workers finish when they finish); each comes with its
position in the planned order, and everything the summary lists "in order" (sections,
plan items, ties between groups of equal size, the first error) follows that position,
so the summary equals :func:`etrobo_dsl.trials.summary.summarize` of the records in
trial order, whichever engine ran them.
"""

from __future__ import annotations

from array import array
from typing import Any, Mapping

from etrobo_dsl.trials.summary import distribution, failure_place, rate


class _Group:
    """Trials sharing a key (a failure reason): their numbers and the first example."""

    __slots__ = ("first", "trials", "example")

    def __init__(self, first: tuple[int, int]) -> None:
        self.first = first  # (position, index in the record): ties are broken by it
        self.trials: list[int] = []
        self.example: tuple[int, str] | None = None

    def add(self, trial: int, reason: str = "") -> None:
        self.trials.append(trial)
        if self.example is None or (trial, reason) < self.example:
            self.example = (trial, reason)


def _group(table: dict[Any, _Group], key: Any, at: tuple[int, int]) -> _Group:
    """The group of ``key`` in ``table`` (made if new), which now also covers ``at``."""
    group = table.get(key)
    if group is None:
        group = table[key] = _Group(at)
    group.first = min(group.first, at)
    return group


def _grouped(groups: Mapping[str, _Group]) -> list[dict[str, Any]]:
    """Most frequent first, then by the smallest trial (``summary._grouped``'s order)."""
    out = []
    for key, g in sorted(groups.items(), key=lambda i: (-len(i[1].trials), min(i[1].trials))):
        assert g.example is not None
        out.append({"key": key, "count": len(g.trials), "trials": sorted(g.trials),
                    "example": {"trial": g.example[0], "reason": g.example[1]}})
    return out


class _Difficult:
    __slots__ = ("first", "wins", "times", "reasons")

    def __init__(self, first: tuple[int, int]) -> None:
        self.first = first
        self.wins = 0
        self.times = array("d")
        self.reasons: dict[str, _Group] = {}


class _Plan:
    __slots__ = ("first", "reached", "budget", "met", "unjudged", "times", "checkpoints")

    def __init__(self, first: tuple[int, int]) -> None:
        self.first = first
        self.reached = 0
        self.budget: tuple[int, float] | None = None  # (position, budget_s) of the first record giving one
        self.met = 0  # records whose own verdict (budget_met) is true
        self.unjudged = array("d")  # the times of records without a verdict, judged at the end
        self.times = array("d")
        self.checkpoints = array("d")


def _put(values: array, value: Any) -> None:
    if value is not None:
        values.append(float(value))


class Tally:
    """Counts and times of the trials added so far; :meth:`summary` is the summary."""

    def __init__(self) -> None:
        self.total = 0  # every record added, whatever its status
        self.n = 0  # records of trials that ran
        self.completed = 0
        self.errors = 0
        self.first_error: tuple[int, Mapping[str, Any]] | None = None
        self._result, self._run = array("d"), array("d")
        self._difficult: dict[Any, _Difficult] = {}
        self._plan: dict[Any, _Plan] = {}
        self._failures: dict[tuple[str, str], _Group] = {}
        self._reasons: dict[str, _Group] = {}
        self._causes: dict[tuple[str, str], _Group] = {}

    def add(self, record: Mapping[str, Any], position: int) -> None:
        """Count one record; ``position`` is its trial's place in the planned order."""
        self.total += 1
        status = record.get("status", "ok")
        if status == "error":
            self.errors += 1
            if self.first_error is None or position < self.first_error[0]:
                self.first_error = (position, record.get("error") or {})
            cause = (record["error"]["type"], record["error"]["message"])
            _group(self._causes, cause, (position, 0)).add(record["trial"])
            return
        if status != "ok":
            return
        self.n += 1
        self.completed += 1 if record.get("completed") else 0
        _put(self._result, record.get("result_time_s"))
        _put(self._run, record.get("run_time_s"))
        trial = record["trial"]
        failure = record.get("failure")
        if failure:
            where = (str(failure.get("kind", "?")), failure_place(failure))
            _group(self._failures, where, (position, 0)).add(trial)
        if record.get("reason_key") not in (None, "ok"):
            _group(self._reasons, str(record.get("reason_key")), (position, 0)).add(
                int(trial), str(record.get("reason")))
        seen: set[tuple[str, Any]] = set()
        for index, sec in enumerate(record.get("sections") or ()):
            kind, name = sec.get("kind", "difficult"), sec.get("name")
            if (kind, name) in seen or kind not in ("difficult", "plan"):
                continue  # a record's first section of a name and kind is the one counted
            seen.add((kind, name))
            if kind == "difficult":
                self._add_difficult(name, sec, trial, (position, index))
            else:
                self._add_plan(name, sec, (position, index))

    def _add_difficult(self, name: Any, sec: Mapping[str, Any], trial: int, at: tuple[int, int]) -> None:
        d = self._difficult.get(name)
        if d is None:
            d = self._difficult[name] = _Difficult(at)
        d.first = min(d.first, at)
        if sec.get("cleared"):
            d.wins += 1
            _put(d.times, sec.get("time_s"))
        else:
            why = sec.get("why")
            _group(d.reasons, str(why), at).add(int(trial), str(sec.get("reason") or why))

    def _add_plan(self, name: Any, sec: Mapping[str, Any], at: tuple[int, int]) -> None:
        p = self._plan.get(name)
        if p is None:
            p = self._plan[name] = _Plan(at)
        p.first = min(p.first, at)
        p.reached += 1 if sec.get("cleared") else 0
        budget = sec.get("budget_s")
        if budget is not None and (p.budget is None or at[0] < p.budget[0]):
            p.budget = (at[0], float(budget))
        if sec.get("budget_met") is not None:
            p.met += 1 if sec["budget_met"] else 0
        else:
            _put(p.unjudged, sec.get("checkpoint_s", sec.get("time_s")))
        _put(p.times, sec.get("time_s"))
        _put(p.checkpoints, sec.get("checkpoint_s"))

    def summary(self) -> dict[str, Any]:
        """The summary object of ``trials --json`` (:func:`summary.summarize`'s)."""
        n = self.n
        order = lambda items: sorted(items, key=lambda i: i[1].first)  # noqa: E731
        sections = [{"name": name, **rate(d.wins, n), "time_s": distribution(d.times)}
                    for name, d in order(self._difficult.items())]
        plan = []
        for name, p in order(self._plan.items()):
            budget = None if p.budget is None else p.budget[1]
            within = None if budget is None else p.met + sum(1 for t in p.unjudged if t <= budget)
            plan.append({"name": name, "reached": p.reached, "n": n, "budget_s": budget,
                         "within_budget": within, "time_s": distribution(p.times),
                         "checkpoint_s": distribution(p.checkpoints)})
        by_size = lambda groups: sorted(groups.items(), key=lambda i: (-len(i[1].trials), i[1].first))  # noqa: E731
        return {
            "n": n,
            "completed": self.completed,
            "completion": rate(self.completed, n),
            "errors": self.errors,
            "sections": sections,
            "plan_sections": plan,
            "result_time_s": distribution(self._result),
            "run_time_s": distribution(self._run),
            "failures": [{"kind": k, "where": w, "count": len(g.trials), "trials": sorted(g.trials)}
                         for (k, w), g in by_size(self._failures)],
            "reasons": _grouped(self._reasons),
            "section_reasons": [{"section": name, **g} for name, d in order(self._difficult.items())
                                for g in _grouped(d.reasons)],
            "error_causes": [{"type": t, "message": m, "count": len(g.trials), "trials": sorted(g.trials)}
                             for (t, m), g in by_size(self._causes)],
        }
