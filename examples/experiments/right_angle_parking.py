"""Right-angle parking: the seed's turn 67 deg → back up → turn manoeuvre.

    python examples/experiments/right_angle_parking.py [--n 30] [--workers N]

30 randomized trials of the manoeuvre as the seed wrote it (REQ01-20/21: 27/30).
"""

from _harness import HERE, Experiment, run_experiment

EXPERIMENT = Experiment(
    name="right_angle_parking",
    title="Right-angle parking (REQ01-21)",
    strategy=HERE / "parking.etr",
    course=str(HERE / "courses" / "parking.yaml"),
    section="right_angle_parking",
    seed_result={"*": "27/30"},
    seed_summary="the right-angle parking manoeuvre succeeded 27/30.",
)

if __name__ == "__main__":
    raise SystemExit(run_experiment(EXPERIMENT))
