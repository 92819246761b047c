"""Trial functions for the interruption tests: a few quick trials, then ones that take
far longer than any test waits, so a run that is still there after Ctrl-C is caught."""

from __future__ import annotations

import os
import time
from typing import Any

from etrobo_dsl.trials.spec import Trial
from trial_fakes import fake_sim

#: how many trials finish at once; every later one sleeps STUCK_S
QUICK = int(os.environ.get("STUCK_QUICK", "4"))
STUCK_S = 600.0


def stuck_sim(trial: Trial) -> dict[str, Any]:
    if trial.index >= QUICK:
        time.sleep(STUCK_S)
    return fake_sim(trial)
