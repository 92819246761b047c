"""What a trials worker keeps between trials (the lint report of a setting, the routes
it planned) changes no record: a trial run after others in a warm process gives the
record a fresh process gives."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from etrobo_dsl.mechanisms.running import route
from etrobo_dsl.trials.spec import comparable, execute, make_trials, simulate_trial
from trials_support import needs_sim

pytestmark = needs_sim

ROOT = Path(__file__).resolve().parents[2]
L_COURSE = ROOT / "strategies" / "l_course.etr"

FRESH = """
import json, sys
from etrobo_dsl.trials.spec import comparable, execute, make_trials, simulate_trial
trial = make_trials(sys.argv[1], 2)[0]
print(json.dumps(comparable(execute(simulate_trial, trial)), sort_keys=True))
"""


def _text(record: dict[str, Any]) -> str:
    return json.dumps(comparable(record), sort_keys=True)


def test_a_trial_in_a_warm_worker_gives_a_fresh_process_s_record(monkeypatch: pytest.MonkeyPatch) -> None:
    searches: list[tuple[int, ...]] = []
    real = route._search

    def counted(lay: tuple[int, ...], *rest: Any) -> Any:
        searches.append(lay)
        return real(lay, *rest)

    monkeypatch.setattr(route, "_search", counted)
    monkeypatch.setattr(route, "_PLANNED", {})
    first, second = make_trials(L_COURSE, 2)  # the course's own layout: one route for both
    warm = [execute(simulate_trial, second), execute(simulate_trial, first)]
    assert [r["status"] for r in warm] == ["ok", "ok"]
    assert len(searches) == 1  # the second trial's plan_route was the first one's route
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    fresh = subprocess.run([sys.executable, "-c", FRESH, str(L_COURSE)], capture_output=True, text=True,
                           env=env, timeout=120, check=True).stdout.strip()
    assert _text(warm[1]) == fresh
    assert json.loads(fresh)["trial"] == 0
