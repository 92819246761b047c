"""Cheap stand-ins for the simulator, for tests where the simulator is not the point.

Each is deterministic in the trial's seed and overrides, like the real one, and
returns the shape of ``sim --json``.
"""

from __future__ import annotations

import os
import random
import time
from typing import Any

from etrobo_dsl.trials.spec import Trial


def _mm(text: str) -> float:
    return float(text.replace("mm", "").strip())


def fake_sim(trial: Trial) -> dict[str, Any]:
    """Figure L clears more often near back_up = 15 mm; a failed one is a fall."""
    rng = random.Random(trial.seed)
    back = _mm(dict(trial.overrides).get("back_up", "15 mm"))
    p = max(0.0, 0.95 - abs(back - 15.0) / 30.0)
    cleared = rng.random() < p
    run_time = 40.0 + 5.0 * rng.random()
    bonus = 10.0 if cleared else 0.0
    return {
        "completed": cleared,
        "run_time_s": run_time if cleared else 120.0,
        "bonus_s": bonus,
        "result_time_s": (run_time if cleared else 120.0) - bonus,
        "sections": [
            {"name": "first_straight", "kind": "plan", "cleared": True, "bonus_s": 0.0,
             "time_s": 18.0 + rng.random(), "budget_s": 20.0, "why": "reached"},
            {"name": "figure_l", "kind": "difficult", "cleared": cleared, "bonus_s": bonus,
             "time_s": 12.0 + rng.random() if cleared else None, "budget_s": 30.0,
             "why": "cleared" if cleared else "fell off the board"},
        ],
        "failure": None if cleared else {"kind": "fall", "t_s": 31.5,
                                         "where": {"section": "figure_l", "state": "turn"}},
        "sim_time_s": run_time,
        "wall_time_s": 0.001,
    }


def flaky_sim(trial: Trial) -> dict[str, Any]:
    """Raises on every third trial."""
    if trial.index % 3 == 1:
        raise RuntimeError(f"simulator exploded on trial {trial.index}")
    return fake_sim(trial)


def slow_sim(trial: Trial) -> dict[str, Any]:
    """Takes a while, so a test can kill the run in the middle."""
    time.sleep(float(os.environ.get("FAKE_SIM_SLEEP_S", "0.15")))
    return fake_sim(trial)


def crashing_sim(trial: Trial) -> dict[str, Any]:
    """Kills its worker process on trial 2 (a crash, not an exception)."""
    if trial.index == 2:
        os._exit(3)
    time.sleep(0.05)
    return fake_sim(trial)


def broken_sim(trial: Trial) -> dict[str, Any]:
    """Raises on every trial: nothing is ever measured."""
    raise RuntimeError(f"simulator exploded on trial {trial.index}")


def crashing_first_sim(trial: Trial) -> dict[str, Any]:
    """Kills its worker at once on trial 0, while the later trials wait to be submitted."""
    if trial.index == 0:
        os._exit(3)
    time.sleep(0.2)
    return fake_sim(trial)
