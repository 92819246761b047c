"""Line return: swing left and right to find the line again, from random offsets.

    python examples/experiments/line_return.py [--n 30] [--workers N]

Starts off the line (the start pose is randomized) and searches with a 30, 45 and
60 deg swing, 30 trials each. The seed found the line within one back-and-forth with
a 60 deg swing, 30/30 (REQ01-04, REQ01-08).
"""

from _harness import HERE, Experiment, run_experiment

EXPERIMENT = Experiment(
    name="line_return",
    title="Line return by swinging (REQ01-04, REQ01-08)",
    strategy=HERE / "line_return.etr",
    section="line_return",
    grid=["swing=30deg,45deg,60deg"],
    seed_result={"60deg": "30/30"},
    seed_summary="a 60 deg swing found the line within one back-and-forth 30/30.",
)

if __name__ == "__main__":
    raise SystemExit(run_experiment(EXPERIMENT))
