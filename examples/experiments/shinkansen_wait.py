"""Shinkansen: how long to wait after the train has passed before crossing.

    python examples/experiments/shinkansen_wait.py [--n 30] [--workers N]

Waits 0, 0.5, 1 and 1.5 s, 30 trials each with the train's speed (25–40 cm/s, its
batteries), its phase and the robot's battery randomized. The seed waited 1 s and
crossed without touching the train 30/30 (REQ01-18).
"""

from _harness import HERE, Experiment, run_experiment

EXPERIMENT = Experiment(
    name="shinkansen_wait",
    title="Shinkansen: wait after the train has passed (REQ01-18)",
    strategy=HERE / "shinkansen.etr",
    section="shinkansen",
    grid=["train_wait=0s,0.5s,1s,1.5s"],
    seed_result={"1s": "30/30"},
    seed_summary="a 1 s wait after detection crossed without touching the train 30/30.",
)

if __name__ == "__main__":
    raise SystemExit(run_experiment(EXPERIMENT))
