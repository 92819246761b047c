"""The benchmarks' "client memory flat" check (benchmarks/memory_flat.py) passes a run that
only warms up and fails one that keeps a record per trial; the Dask benchmark's --leak
run, small, says NOT met."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))

from memory_flat import leak_mb_per_1000, slope_after_warmup, verdict  # noqa: E402

RECORD = {"completed": True, "sections": [{"name": f"s{i}", "t": i * 0.5, "why": "x" * 40} for i in range(30)]}


def _run(per_record_mb: float, n: int = 1000) -> list[tuple[int, float]]:
    """RSS-like samples: 3 MB of start-up over the first 10 % of the records, page-sized
    jitter, then ``per_record_mb`` for each further record."""
    out = []
    for done in range(0, n + 1, 5):
        warm = 3.0 * min(1.0, done / (0.1 * n))
        out.append((done, 66.0 + warm + (0.004 if done % 3 else 0.0) + per_record_mb * done))
    return out


def test_a_leak_costs_about_the_record_s_size() -> None:
    small = leak_mb_per_1000({"completed": True, "sections": []})
    big = leak_mb_per_1000(RECORD)
    assert big > 5.0 > 10 * small  # 30 sections: several MB per 1,000 kept records


def test_warm_up_is_not_growth_and_a_leak_is(capsys: pytest.CaptureFixture[str]) -> None:
    leak = leak_mb_per_1000(RECORD)
    assert abs(slope_after_warmup(_run(0.0))) < 0.05
    assert slope_after_warmup(_run(leak / 1000)) == pytest.approx(leak, rel=0.02)
    assert verdict("RSS", [("a", _run(0.0)), ("b", _run(0.0))], leak)
    # a twentieth of a record per trial in one of the runs is still under the bound; a fifth is not
    assert verdict("RSS", [("a", _run(0.0)), ("b", _run(leak / 20_000))], leak)
    assert not verdict("RSS", [("a", _run(0.0)), ("b", _run(leak / 5000))], leak)
    printed = capsys.readouterr().out
    assert printed.count(": met") == 2 and printed.count("NOT met") == 1
    assert "samples (records: MB) 100: " in printed  # the samples are printed


def test_the_dask_benchmark_s_leak_run_is_not_flat() -> None:
    pytest.importorskip("distributed")
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_dask_overhead.py"), "--idle-s", "0",
                           "--n", "100", "--workers", "1", "--leak"],
                          capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    verdict_line = next(line for line in proc.stdout.splitlines() if line.startswith("client memory flat"))
    assert verdict_line.endswith("NOT met")
