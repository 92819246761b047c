"""The trials engine on the real simulator (the tiny strategy on the oval test course)."""

from __future__ import annotations

import json
from typing import Any

import pytest

from etrobo_dsl.cli.main import main
from etrobo_dsl.trials.executor import DaskExecutor, LocalExecutor
from etrobo_dsl.trials.runner import run_trials
from etrobo_dsl.trials.spec import comparable, make_trials
from trials_support import TINY, needs_sim

pytestmark = needs_sim


def _trials() -> list[Any]:
    return make_trials(TINY, 4, base_seed=5, overrides=[("back_up", "25 mm")], randomize=["all"])


def _normal(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return sorted((json.loads(json.dumps(comparable(r))) for r in records), key=lambda r: r["trial"])


@pytest.fixture(scope="module")
def one_worker() -> list[dict[str, Any]]:
    return _normal(run_trials(_trials(), executor=LocalExecutor(1), keep_records=True).records)


def test_real_trials_ran_with_their_seeds(one_worker: list[dict[str, Any]]) -> None:
    assert [r["status"] for r in one_worker] == ["ok"] * 4
    assert [r["seed"] for r in one_worker] == [t.seed for t in _trials()]
    assert all(r["overrides"] == {"back_up": "25 mm"} and r["course"] == "oval" for r in one_worker)
    assert len({r["sim_time_s"] for r in one_worker}) > 1  # the randomization changes the runs


def test_real_trials_are_identical_on_two_workers(one_worker: list[dict[str, Any]]) -> None:
    assert _normal(run_trials(_trials(), executor=LocalExecutor(2), keep_records=True).records) == one_worker


def test_real_trials_are_identical_on_a_dask_local_cluster(one_worker: list[dict[str, Any]]) -> None:
    pytest.importorskip("distributed")
    with DaskExecutor(workers=2, processes=False) as engine:
        got = _normal(run_trials(_trials(), executor=engine, keep_records=True).records)
    assert got == one_worker


def test_cli_trials_on_the_simulator(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["trials", str(TINY), "-n", "3", "--workers", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["n"] == 3 and out["errors"] == 0
    assert [p["name"] for p in out["plan_sections"]] == ["lap", "back"]


def test_a_worker_lints_its_strategy_once_and_again_when_the_file_changed(
        tmp_path: Any, monkeypatch: pytest.MonkeyPatch) -> None:
    import etrobo_dsl.simulate as simulate_module
    from etrobo_dsl.trials import spec

    linted: list[str] = []
    real = simulate_module.load_checked

    def counting(path: Any, *args: Any, **kw: Any) -> Any:
        linted.append(str(path))
        return real(path, *args, **kw)

    monkeypatch.setattr(simulate_module, "load_checked", counting)
    monkeypatch.setattr(spec, "_LINTED", {})
    strategy = tmp_path / "tiny.etr"
    strategy.write_text(TINY.read_text(encoding="utf-8"), encoding="utf-8")
    trials = make_trials(strategy, 3, base_seed=5, overrides=[("back_up", "25 mm")])
    got = _normal(run_trials(trials, executor=LocalExecutor(1), keep_records=True).records)
    assert len(linted) == 1 and all(r["status"] == "ok" for r in got)
    later = make_trials(strategy, 3, base_seed=5, overrides=[("back_up", "20 mm")])
    strategy.write_text(strategy.read_text(encoding="utf-8").replace("300 mm", "200 mm"), encoding="utf-8")
    run_trials(later, executor=LocalExecutor(1))  # the file is not the text they were planned with
    assert len(linted) == 4 and spec.linted(str(strategy), later[0]) is not spec.linted(str(strategy), later[0])
