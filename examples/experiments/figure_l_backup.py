"""Figure L: how far to back up after the T-junction before the 55 deg turn.

    python examples/experiments/figure_l_backup.py [--n 30] [--workers N]

Sweeps the back-up 0–40 mm in 5 mm steps, 30 randomized trials each, and prints our
success rate beside the seed's (REQ01-11: 0 mm and 30 mm gave 24/30, outside 0–30 mm
the robot fell off the board, 15 mm was best).
"""

from _harness import HERE, Experiment, run_experiment

EXPERIMENT = Experiment(
    name="figure_l_backup",
    title="Figure L back-up before the turn (REQ01-11)",
    strategy=HERE / "figure_l.etr",
    section="figure_l",
    grid=["back_up=0mm..40mm:5mm"],
    seed_result={"0 mm": "24/30", "15 mm": "best (chosen)", "30 mm": "24/30",
                 "35 mm": "fell off", "40 mm": "fell off"},
    seed_summary="0 mm → 24/30, 30 mm → 24/30, outside 0–30 mm the robot fell off the board, "
                 "15 mm best (30 runs each).",
)

if __name__ == "__main__":
    raise SystemExit(run_experiment(EXPERIMENT))
