"""Line return: swing left and right to find the line again, from random offsets.

    python examples/experiments/line_return.py [--n 30] [--workers N]

Veers off the line to the right by a varying amount (two opposite 30 deg-steer arcs of
40–200 mm of travel each, so the robot ends up beside the line; the randomized battery,
motors, light and start pose scatter the offset further), then swings 60 deg left and
right to find the line and traces on, 30 trials per veer. The seed found the line
within one back-and-forth with a 60 deg swing, 30/30 (REQ01-04, REQ01-08).
"""

from _checks import line_return_trial
from _harness import HERE, Experiment, run_experiment

EXPERIMENT = Experiment(
    name="line_return",
    title="Line return by swinging (REQ01-04, REQ01-08)",
    strategy=HERE / "line_return.etr",
    section="line_return",
    grid=["veer=40mm..200mm:40mm"],
    sets=[("swing", "60 deg")],
    trial_fn=line_return_trial,
    seed_result={"*": "30/30 (offsets not reported)"},
    seed_summary="a 60 deg swing found the line within one back-and-forth 30/30.",
)

if __name__ == "__main__":
    raise SystemExit(run_experiment(EXPERIMENT))
