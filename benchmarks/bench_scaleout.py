"""Scale-out check: a long sweep on the Dask engine against the local pool, memory and resume.

    python benchmarks/bench_scaleout.py [--n 2000] [--workers 2] [STRATEGY]

Runs ``etrobo-dsl trials STRATEGY -n N --out FILE`` as a user does, three times, each
in a new process:

1. the local process pool with ``--workers`` workers (the reference);
2. the Dask engine (a LocalCluster with ``--workers`` workers), killed (SIGKILL to its
   process group, no clean-up) once half the trials are in its ``--out`` file;
3. the same Dask command with ``--resume``, which must run only the missing trials.

While 2 and 3 run, the client process's resident memory (``VmRSS``) is sampled every
0.5 s. Prints: trials per second of each run, the Dask/local throughput ratio (target:
within 15 %), the client's RSS samples in each Dask run and its growth per 1,000 trials
(target: flat, i.e. records streamed to the file and nothing kept per trial, as
``memory_flat.py`` defines it: the fitted slope after each run's first 25 % below a
tenth of what keeping every record would add, measured on the local pool's records),
and whether the resumed file holds every trial exactly once with records equal
to the local pool's. Throughput is wall time (the workers are other processes); on a
shared machine it measures the neighbours too, so the CPU seconds of each run (the
process and its reaped children) are printed beside it.

``--leak`` runs the Dask client with every record kept (``run_trials(keep_records=True)``),
which the memory check must report as NOT met; with a small ``--n`` it shows the check
can fail without the hour the default size takes.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from memory_flat import dask_missing, leak_mb_per_1000, rss_mb, verdict

ROOT = Path(__file__).resolve().parents[1]
CLI = [sys.executable, "-m", "etrobo_dsl", "trials"]
# --leak: the same CLI, with run_trials keeping every record in the client
LEAKY_CLI = [sys.executable, "-c", (
    "import sys\n"
    "import etrobo_dsl.trials.runner as runner\n"
    "real = runner.run_trials\n"
    "runner.run_trials = lambda *a, **k: real(*a, **{**k, 'keep_records': True})\n"
    "from etrobo_dsl.cli.main import main\n"
    "raise SystemExit(main(sys.argv[1:]))\n"), "trials"]


def lines(path: Path) -> int:
    try:
        with open(path, "rb") as fh:
            return sum(1 for _ in fh)
    except OSError:
        return 0


def children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run(argv: list[str], out: Path, n: int, kill_at: int | None = None,
        cli: list[str] = CLI) -> dict[str, Any]:
    """Run one ``trials`` command; sample its RSS; kill it at ``kill_at`` records."""
    cpu0, t0 = children_cpu(), time.perf_counter()
    start_lines = lines(out)
    proc = subprocess.Popen(cli + argv + ["--out", str(out)], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, start_new_session=True)
    samples: list[tuple[int, float]] = []  # (records this run wrote, client RSS MB)
    killed = False
    try:
        while proc.poll() is None:
            done = lines(out) - start_lines
            mem = rss_mb(proc.pid)
            if mem is not None:
                samples.append((done, mem))
            if kill_at is not None and done + start_lines >= kill_at:
                os.killpg(proc.pid, signal.SIGKILL)  # the CLI and its cluster: no clean-up
                killed = True
                break
            time.sleep(0.5)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    if killed:
        time.sleep(1.0)  # let the killed cluster's processes go before counting
    wall = time.perf_counter() - t0
    ran = lines(out) - start_lines
    if not killed and proc.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} failed ({proc.returncode}):\n{stderr.decode()[-2000:]}")
    return {"wall": wall, "cpu": children_cpu() - cpu0, "ran": ran, "samples": samples,
            "killed": killed, "n": n}


def records(path: Path) -> dict[str, dict[str, Any]]:
    from etrobo_dsl.trials.spec import comparable

    out: dict[str, dict[str, Any]] = {}
    dup = 0
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.strip():
            continue
        r = json.loads(line)
        if r["key"] in out:
            dup += 1
        out[r["key"]] = comparable(r)
    if dup:
        print(f"  {path.name}: {dup} trial(s) recorded twice")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("strategy", nargs="?", default=str(ROOT / "strategies" / "r_course.etr"))
    ap.add_argument("--n", type=int, default=2000, help="trials (default 2000)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--leak", action="store_true",
                    help="keep every record in the Dask client (the memory check must say NOT met)")
    args = ap.parse_args(argv)
    if dask_missing():
        return 1
    work = Path(tempfile.mkdtemp(prefix="bench-scaleout-"))
    common = [args.strategy, "-n", str(args.n), "--workers", str(args.workers), "--json"]
    print(f"{args.n} trials of {Path(args.strategy).name}, {args.workers} workers, "
          f"{os.cpu_count()} cores; load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}",
          flush=True)
    local = run(common, work / "local.jsonl", args.n)
    print(f"  local pool        : {local['ran']} trials in {local['wall']:.1f} s wall "
          f"({local['ran'] / local['wall']:.2f} trials/s), {local['cpu']:.1f} s CPU", flush=True)
    dask_out = work / "dask.jsonl"
    cli = LEAKY_CLI if args.leak else CLI
    first = run(common + ["--engine", "dask"], dask_out, args.n, kill_at=args.n // 2, cli=cli)
    print(f"  dask, killed      : {first['ran']} trials in {first['wall']:.1f} s wall "
          f"({first['ran'] / first['wall']:.2f} trials/s), {first['cpu']:.1f} s CPU, "
          f"killed: {first['killed']}", flush=True)
    second = run(common + ["--engine", "dask", "--resume"], dask_out, args.n, cli=cli)
    print(f"  dask, --resume    : {second['ran']} more trials in {second['wall']:.1f} s wall "
          f"({second['ran'] / second['wall']:.2f} trials/s), {second['cpu']:.1f} s CPU", flush=True)
    quarters = []  # the client's RSS when the file held 25/50/75/100 % of the trials
    for part, (r, offset) in ((1, (first, 0)), (2, (first, 0)), (3, (second, first["ran"])),
                              (4, (second, first["ran"]))):
        due = part * args.n // 4 - offset
        mem = next((m for d, m in r["samples"] if d >= due), r["samples"][-1][1] if r["samples"] else 0.0)
        quarters.append(f"{25 * part} % {mem:.0f} MB")
    print("  client RSS at " + ", ".join(quarters) + " of the trials (a new client from 50 %: --resume)")
    ref, got = records(work / "local.jsonl"), records(dask_out)
    complete = len(got) == args.n and set(got) == set(ref)
    same = complete and all(got[k] == ref[k] for k in ref)
    dask_rate = (first["ran"] + second["ran"]) / (first["wall"] + second["wall"])
    local_rate = local["ran"] / local["wall"]
    ratio = dask_rate / local_rate
    print(f"throughput dask / local pool: {ratio:.2f} (target >= 0.85): {'met' if ratio >= 0.85 else 'NOT met'}")
    with open(work / "local.jsonl", encoding="utf-8") as fh:  # a whole record, as the client holds it
        one = json.loads(fh.readline() or "{}")
    flat = verdict("RSS", [("dask, killed", first["samples"]), ("dask, --resume", second["samples"])],
                   leak_mb_per_1000(one))
    print(f"resume after a kill at half way: {len(got)} of {args.n} trials, each once; "
          f"records equal to the local pool's: {same}: {'met' if same else 'NOT met'}")
    print(f"(files in {work})")
    return 0 if same and flat else 1


if __name__ == "__main__":
    sys.exit(main())
