"""Summaries: Wilson intervals against known values, rates, quantiles, failure groups."""

from __future__ import annotations

import pytest

from etrobo_dsl.trials.summary import format_summary, quantile, summarize, wilson_interval


@pytest.mark.parametrize(
    ("successes", "n", "low", "high"),
    [
        (24, 30, 0.6269, 0.9049),   # the seed's back-up 0 mm and 30 mm result
        (27, 30, 0.7438, 0.9654),   # the seed's right-angle parking
        (30, 30, 0.8865, 1.0),      # Shinkansen / line return: 30/30 is not "100 % sure"
        (0, 10, 0.0, 0.2775),
        (5, 10, 0.2366, 0.7634),
        (1, 1, 0.2065, 1.0),
    ],
)
def test_wilson_interval_matches_known_values(successes: int, n: int, low: float, high: float) -> None:
    got_low, got_high = wilson_interval(successes, n)
    assert got_low == pytest.approx(low, abs=1e-4)
    assert got_high == pytest.approx(high, abs=1e-4)


def test_wilson_interval_of_no_trials_is_everything() -> None:
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_wilson_interval_rejects_impossible_counts() -> None:
    with pytest.raises(ValueError):
        wilson_interval(4, 3)


def test_quantile_interpolates_like_numpy() -> None:
    vals = [1.0, 2.0, 3.0, 4.0]
    assert quantile(vals, 0.5) == 2.5
    assert quantile(vals, 0.25) == 1.75
    assert quantile([7.0], 0.75) == 7.0


def _record(i: int, cleared: bool, result: float, failure: dict | None = None) -> dict:
    return {
        "key": f"k{i}", "trial": i, "status": "ok", "completed": cleared,
        "result_time_s": result, "run_time_s": result + 10,
        "sections": [
            {"name": "lap", "kind": "plan", "cleared": True, "time_s": 10.0 + i, "budget_s": 12.0},
            {"name": "figure_l", "kind": "difficult", "cleared": cleared, "time_s": 5.0},
        ],
        "failure": failure,
    }


def test_summary_counts_sections_failures_and_errors() -> None:
    fall = {"kind": "fall", "t_s": 30.0, "where": {"section": "figure_l", "state": "turn"}}
    records = [
        _record(0, True, 30.0), _record(1, False, 120.0, fall), _record(2, True, 40.0),
        _record(3, False, 110.0, fall),
        {"key": "k4", "trial": 4, "status": "error", "error": {"type": "RuntimeError", "message": "boom"}},
    ]
    s = summarize(records)
    assert s["n"] == 4 and s["errors"] == 1 and s["completed"] == 2
    (fig,) = s["sections"]
    assert (fig["name"], fig["successes"], fig["n"]) == ("figure_l", 2, 4)
    assert (fig["ci_low"], fig["ci_high"]) == pytest.approx(wilson_interval(2, 4))
    assert s["result_time_s"] == {"median": 75.0, "p25": 37.5, "p75": 112.5, "min": 30.0, "max": 120.0}
    assert s["failures"] == [{"kind": "fall", "where": "figure_l/turn", "count": 2, "trials": [1, 3]}]
    assert s["error_causes"][0]["trials"] == [4]
    (lap,) = s["plan_sections"]
    assert (lap["within_budget"], lap["budget_s"]) == (3, 12.0)  # 10, 11 and 12 s; not 13 s
    text = format_summary(s)
    assert "figure_l" in text and "2/4" in text and "fall at figure_l/turn: 2" in text


def test_a_section_never_reached_counts_as_not_cleared() -> None:
    early = _record(1, False, 120.0)
    early["sections"] = early["sections"][:1]  # fell before figure_l
    s = summarize([_record(0, True, 30.0), early])
    assert (s["sections"][0]["successes"], s["sections"][0]["n"]) == (1, 2)


def test_a_plan_item_and_a_difficult_section_of_one_name_are_told_apart() -> None:
    record = _record(0, False, 120.0)
    # `run figure_l as figure_l`: the plan item ran to its end, the section was not cleared
    record["sections"].insert(0, {"name": "figure_l", "kind": "plan", "cleared": True, "time_s": 9.0})
    s = summarize([record])
    assert s["sections"][0]["successes"] == 0
    assert [p["name"] for p in s["plan_sections"]] == ["figure_l", "lap"]


@pytest.mark.parametrize(
    ("failure", "place"),
    [
        ({"kind": "fall", "where": "front wheel fell off figure_l (edge 5)", "state": "figure_l/find_t",
          "section": "figure_l"}, "figure_l/find_t: front wheel fell off figure_l (edge 5)"),
        ({"kind": "stuck", "section": "lap"}, "lap"),
        ({"kind": "fall", "where": {"section": "figure_l", "state": "turn"}}, "figure_l/turn"),
        ({"kind": "course_out"}, "?"),
    ],
)
def test_failure_place(failure: dict, place: str) -> None:
    from etrobo_dsl.trials.summary import failure_place

    assert failure_place(failure) == place
