"""airshipsim tune: the search space's constraints, the stated cost, reproducibility for a fixed
sampler seed, resuming after SIGKILL without losing a finished trial, a Dask LocalCluster, the
outputs (tuned.toml flies as any scenario), bad input in one line."""

import json
import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest

import airshipsim
from airshipsim.io.errors import InputError
from airshipsim.sim import search_space
from airshipsim.studies.tune import PENALTY_COST, default_cost, parse_seeds, tune

SHORT = {"simulation.duration": 8.0}  # a trial of two seeds flies 1600 steps


def _tune(out, **kw):
    args = dict(scenario="positioning-actual", controller="bsmc", trials=3, seeds=[1, 2], out=out, workers=1,
                overrides=SHORT, progress=False, say=lambda *_: None)
    return tune(**{**args, **kw})


def test_the_default_cost_is_the_rms_distance_plus_a_metre_per_unit_of_command_over_limits():
    row = {"status": "completed", "rms_distance_m": 2.5, "rms_command_over_limits": 0.7}
    assert default_cost(row) == pytest.approx(3.2)
    assert default_cost({**row, "status": "diverged"}) == PENALTY_COST
    assert default_cost({**row, "rms_distance_m": float("nan")}) == PENALTY_COST


def test_the_metric_the_cost_reads_is_the_rms_command_over_its_limits():
    from airshipsim.metrics.run import run_metrics

    ds = airshipsim.simulate("positioning-actual", simulation__duration=5.0)
    limits = np.asarray(ds.attrs["wrench_limits"])
    expected = np.sum(np.sqrt(np.mean((ds.force_cmd.values / limits) ** 2, axis=0)))
    assert run_metrics(ds, limits)["rms_command_over_limits"] == pytest.approx(expected, rel=1e-12)


def test_the_search_spaces_respect_the_laws_theory():
    """Positive gains on every law; BS has no switching gain, SMC no Lambda1; the switching gain's
    range starts above the disturbance bound (0.3 kg of buoyancy error: 0.031 m/s^2)."""
    scenario = airshipsim.load_scenario("positioning-actual")
    bound = search_space.disturbance_bound(scenario, airshipsim.load_airship())
    assert bound == pytest.approx(0.3 * 9.80665 / 94.38, rel=1e-3)
    names = {c: {g.name for g in search_space.space(c, bound=bound)} for c in ("bs", "smc", "bsmc")}
    assert not any(n.startswith("Lambda_s") for n in names["bs"]) and "epsilon" not in names["bs"]
    assert not any(n.startswith("Lambda1") for n in names["smc"])
    assert names["bsmc"] == names["bs"] | names["smc"]
    for c in search_space.SPACES:
        gains = search_space.space(c, bound=bound)
        search_space.check_ranges(c, gains, bound)
        assert all(g.low > 0 for g in gains)
    switching = {g.name: g for g in search_space.space("bsmc", bound=bound)}["Lambda_s_position"]
    assert switching.low == pytest.approx(1.5 * bound)
    with pytest.raises(InputError, match="disturbance bound"):
        search_space.check_ranges("bsmc", search_space.space("bsmc", {"Lambda_s_position": (0.01, 1.0)}), bound)
    with pytest.raises(InputError, match="positive definite"):
        search_space.check_ranges("bs", search_space.space("bs", {"K1_position": (0.0, 1.0)}), bound)


def test_the_gains_set_the_scenario_keys_they_name():
    keys = search_space.overrides("bsmc", {"K1_position": 0.3, "K1_attitude": 0.5, "epsilon": 0.2})
    assert keys == {"controller.K1": [0.3] * 3 + [0.5] * 4, "controller.epsilon": 0.2}
    keys = search_space.overrides("pid", {"attitude_scale": 2.0, "position_gain": 0.4})
    assert keys == {"controller.pid.position_gain": 0.4, "controller.pid.attitude_gain": [40.0, 400.0, 120.0]}
    paper = search_space.current("bsmc", airshipsim.load_scenario("positioning-actual"))
    assert paper["K1_position"] == 0.2 and paper["Lambda1_position"] == 0.05 and paper["Lambda_s_attitude"] == 0.2


def test_a_study_writes_its_outputs_and_its_tuned_scenario_flies(tmp_path):
    result = _tune(tmp_path, validate_seeds=[7])
    table = pd.read_parquet(tmp_path / "trials.parquet")
    assert len(table) == 3 and set(table.status) == {"complete"}
    assert np.allclose(table[["cost_seed_1", "cost_seed_2"]].mean(axis=1), table.cost)
    assert result["best_cost"] == table.cost.min()
    validation = pd.read_csv(tmp_path / "validation.csv")
    assert list(validation.seed) == [7] and (validation.improvement == validation.cost_scenario_gains
                                             - validation.cost_tuned).all()
    tuned = airshipsim.load_scenario(tmp_path / "tuned.toml")
    assert tuned.controller.K1[0] == pytest.approx(result["best"]["K1_position"])
    assert tuned.controller.Lambda_s[3] == pytest.approx(result["best"]["Lambda_s_attitude"])
    run = subprocess.run([sys.executable, "-m", "airshipsim", "simulate", str(tmp_path / "tuned.toml"),
                          "--controller", "bsmc", "--out", str(tmp_path / "tuned.nc")], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    html = (tmp_path / "report.html").read_text()
    assert "Optimisation history" in html and "On the validation seeds" in html


def test_a_fixed_sampler_seed_gives_the_same_study_with_one_worker_or_two(tmp_path):
    _tune(tmp_path / "a", sampler_seed=7)
    first = pd.read_parquet(tmp_path / "a" / "trials.parquet")
    _tune(tmp_path / "b", sampler_seed=7, workers=2)
    second = pd.read_parquet(tmp_path / "b" / "trials.parquet")
    columns = [c for c in first.columns if "seconds" not in c]
    pd.testing.assert_frame_equal(first[columns], second[columns])
    _tune(tmp_path / "c", sampler_seed=8)
    other = pd.read_parquet(tmp_path / "c" / "trials.parquet")
    assert not np.allclose(other.K1_position, first.K1_position)


def test_a_killed_study_resumes_without_losing_a_finished_trial(tmp_path):
    """SIGKILL the study once two trials are in its journal; --resume finishes it, the two
    trials kept as they were (their gains and costs), and the study has every trial it asked for."""
    command = [sys.executable, "-m", "airshipsim", "tune", "positioning-actual", "--controller", "bs",
               "--trials", "8", "--seeds", "1-2", "--out", str(tmp_path), "--workers", "1",
               "--set", "simulation.duration=8"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = tmp_path / "journal.log"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and process.poll() is None:
        if journal.exists() and _finished(journal) >= 2:
            break
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    before = _finished_trials(journal)
    assert 2 <= len(before) < 8
    run = subprocess.run(command + ["--resume"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    table = pd.read_parquet(tmp_path / "trials.parquet")
    complete = table[table.status == "complete"]
    assert len(complete) == 8
    for number, (params, value) in before.items():
        row = table[table.trial == number].iloc[0]
        assert row.cost == value and all(row[k] == v for k, v in params.items())


def _finished(journal):
    """Trials the journal has completed (state 1, Optuna's TrialState.COMPLETE)."""
    return len(re.findall(r'"state":\s*1\b', journal.read_text()))


def _finished_trials(journal):
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    study = optuna.load_study(study_name="tune", storage=JournalStorage(JournalFileBackend(str(journal))))
    return {t.number: (t.params, t.value) for t in study.get_trials(states=(optuna.trial.TrialState.COMPLETE,))}


def test_a_study_runs_on_a_dask_local_cluster(tmp_path):
    local = _tune(tmp_path / "local", trials=2)
    dask = _tune(tmp_path / "dask", trials=2, scheduler="local", workers=2)
    assert dask["best"] == local["best"] and dask["best_cost"] == local["best_cost"]


@pytest.mark.parametrize("kwargs, message", [
    ({"controller": "pd"}, "no search space"),
    ({"trials": 0}, "--trials 0: expected 1 to"),
    ({"trials": 10**6}, "expected 1 to 10000"),
    ({"ranges": {"Lambda_s_position": (0.001, 1.0)}}, "disturbance bound"),
    ({"ranges": {"K1_position": (1.0, 0.5)}}, "LOW < HIGH"),
    ({"ranges": {"K9": (1.0, 2.0)}}, "not a gain of bsmc"),
    ({"cost": "no_such_module:cost"}, "cannot import"),
    ({"cost": "math:pi"}, "not callable"),
    ({"cost": "math:sqrt"}, "--cost math:sqrt"),  # fails on the result: refused by the probe, before any trial
    ({"seeds": "3-x"}, "expected A-B"),
])
def test_bad_input_is_one_line_before_any_trial(tmp_path, kwargs, message):
    with pytest.raises(InputError, match=message):
        _tune(tmp_path, **kwargs)
    assert not (tmp_path / "journal.log").exists()


def test_a_non_finite_cost_is_refused_by_the_probe(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(tmp_path))
    (tmp_path / "nan_cost.py").write_text("def cost(result):\n    return float('nan')\n")
    with pytest.raises(InputError, match="returned nan"):
        _tune(tmp_path / "out", cost="nan_cost:cost")


def test_overlapping_seeds_warn_and_a_second_study_in_a_folder_is_refused(tmp_path):
    said = []
    _tune(tmp_path, trials=1, validate_seeds=[2, 3], say=said.append)
    assert any("both training and validation" in s for s in said)
    with pytest.raises(InputError, match="holds a tuning study already"):
        _tune(tmp_path, trials=1)
    with pytest.raises(InputError, match="--resume of another study: controller, "):
        _tune(tmp_path, trials=1, controller="bs", validate_seeds=[2, 3], resume=True)
    assert json.loads((tmp_path / "tune.json").read_text())["controller"] == "bsmc"
    assert parse_seeds("4-6") == [4, 5, 6] and parse_seeds("1,9") == [1, 9]
