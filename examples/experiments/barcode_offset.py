"""Barcode: reading against the error of the reading start position.

    python examples/experiments/barcode_offset.py [--n 30] [--workers N]

Starts the 30 mm-per-bit read 0–25 mm late in 5 mm steps (the read believes the start
bit is nearer than it is), 30 randomized trials each; a trial succeeds when the layout
read is the one the barcode encodes. The seed read correctly while the position error
was under half a bit, 15 mm (REQ01-05).
"""

from _checks import barcode_trial
from _harness import HERE, Experiment, run_experiment

EXPERIMENT = Experiment(
    name="barcode_offset",
    title="Barcode reading against start-position error (REQ01-05)",
    strategy=HERE / "barcode.etr",
    section="barcode",
    grid=["start_error=0mm..25mm:5mm"],
    trial_fn=barcode_trial,
    seed_result={"0 mm": "correct", "5 mm": "correct", "10 mm": "correct",
                 "15 mm": "limit (half a bit)", "20 mm": "wrong", "25 mm": "wrong"},
    seed_summary="correct while the reading position error is under half a bit (15 mm).",
)

if __name__ == "__main__":
    raise SystemExit(run_experiment(EXPERIMENT))
