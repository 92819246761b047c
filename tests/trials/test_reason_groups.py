"""`trials` groups the runs that failed by their reason, and the uncleared sections by
why, and prints each group with one example in words."""

from __future__ import annotations

from etrobo_dsl.trials.summary import format_summary, summarize


def _record(i: int, key: str, reason: str, why: str | None = None) -> dict:
    section = {"name": "shinkansen", "kind": "difficult", "cleared": why is None, "time_s": 5.0}
    if why is not None:
        section.update(why=why, reason=f"{why} at {10 + i}.0 s in cross, x 1 y 2 mm")
    return {"key": f"k{i}", "trial": i, "status": "ok", "completed": key == "ok",
            "result_time_s": 30.0, "run_time_s": 30.0, "sections": [section], "failure": None,
            "reason": reason, "reason_key": key}


def test_failed_runs_are_grouped_by_reason_with_an_example() -> None:
    records = [
        _record(0, "ok", "completed in 30.00 s"),
        _record(1, "plan ended before the goal gate", "plan ended at 18.3 s at odometry 6000 mm "
                "(course s 5960 mm), 40 mm before the goal gate"),
        _record(2, "touched the train", "completed in 31.00 s; touched the train at 12.0 s",
                "touched the train"),
        _record(3, "plan ended before the goal gate", "plan ended at 19.0 s at odometry 6000 mm "
                "(course s 5900 mm), 100 mm before the goal gate"),
    ]
    s = summarize(records)
    assert [(g["key"], g["count"], g["trials"]) for g in s["reasons"]] == [
        ("plan ended before the goal gate", 2, [1, 3]), ("touched the train", 1, [2])]
    assert s["reasons"][0]["example"]["trial"] == 1
    assert s["section_reasons"] == [{"section": "shinkansen", "key": "touched the train", "count": 1,
                                     "trials": [2], "example": {
                                         "trial": 2, "reason": "touched the train at 12.0 s in cross, x 1 y 2 mm"}}]
    text = format_summary(s)
    assert "runs that failed, by reason" in text
    assert "  plan ended before the goal gate: 2  (trials 1, 3)\n    trial 1: plan ended at 18.3 s" in text
    assert "  shinkansen: touched the train: 1  (trials 2)\n" \
           "    trial 2: touched the train at 12.0 s in cross, x 1 y 2 mm" in text


def test_records_without_reasons_still_list_their_failures() -> None:
    old = _record(1, "x", "y")
    del old["reason"], old["reason_key"]
    old["failure"] = {"kind": "fall", "state": "figure_l/turn", "where": "front wheel fell off b"}
    text = format_summary(summarize([old]))
    assert "failures (cause at place" in text and "fall at figure_l/turn" in text
