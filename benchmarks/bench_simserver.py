"""sim-server speed: a whole lap through the real etrobo-python library, beside
`etrobo-dsl sim` of the same strategy in the same run.

    python benchmarks/bench_simserver.py

Runs tutorial 7 (hackev, one lap of the oval) twice: in-process with `etrobo-dsl sim`
(the closed loop alone), and as `etrobo-dsl run --device etrobo-python` against
`etrobo-dsl sim-server` in lockstep (both processes on this machine). Prints the
simulated-to-wall ratio of each and the protocol's cost per tick (UDP round trip,
the library's threads, packing), i.e. (lap wall time through the protocol − sim's
run time) / ticks. The official simulator runs in real time (1x).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = "examples/07_official_simulator.etr"


def main() -> int:
    from etrobo_dsl.simulate import simulate

    sim = simulate(ROOT / EXAMPLE)
    sim_ticks, sim_s, sim_wall = sim["ticks"], sim["sim_time_s"], sim["run_wall_s"]
    server = subprocess.Popen([sys.executable, "-m", "etrobo_dsl", "sim-server", "--course", "oval",
                               "--once", "--idle", "1", "--http-port", "0"], cwd=ROOT,
                              stdout=subprocess.PIPE, text=True)
    time.sleep(2.0)  # the server's start-up (course raster from the cache)
    t0 = time.perf_counter()
    run = subprocess.run([sys.executable, "-m", "etrobo_dsl", "run", EXAMPLE, "--device",
                          "etrobo-python", "--yes"], cwd=ROOT, capture_output=True, text=True)
    run_wall = time.perf_counter() - t0
    out, _ = server.communicate(timeout=60)
    if run.returncode != 0:
        print(run.stderr)
        return 1
    m = re.search(r"(\d+) periods, ([\d.]+) s simulated in ([\d.]+) s wall", out)
    assert m, out
    periods, lap_s, lap_wall = int(m.group(1)), float(m.group(2)), float(m.group(3))
    print(f"sim-server bench ({os.cpu_count()} cores), {EXAMPLE}: one lap of the oval")
    print(f"  etrobo-dsl sim           {sim_s:6.2f} s simulated in {sim_wall:6.3f} s "
          f"({sim_s / sim_wall:7.1f}x real time, {sim_wall / sim_ticks * 1e6:7.1f} us/tick)")
    print(f"  run via sim-server       {lap_s:6.2f} s simulated in {lap_wall:6.3f} s "
          f"({lap_s / lap_wall:7.1f}x real time, {lap_wall / periods * 1e6:7.1f} us/tick); "
          f"whole run command {run_wall:.2f} s")
    print(f"  protocol cost per tick   {(lap_wall - sim_wall) / periods * 1e6:7.1f} us "
          f"(UDP both ways, etrobo-python's threads, packing)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
