"""``airshipsim reproduce --quick``: every output, claims derived from the runs, figures with their traces."""

import copy
import csv
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from airshipsim.model.airship import load_airship
from airshipsim.plots import figures as F
from airshipsim.reproduce.cases import all_cases
from airshipsim.reproduce.claims import evaluate
from airshipsim.reproduce.metrics import run_metrics


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    run = subprocess.run([sys.executable, "-m", "airshipsim.cli", "reproduce", "--quick", "--out", str(out),
                          "--workers", "2"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-3000:]
    runs = {p.stem: xr.load_dataset(p) for p in (out / "runs").glob("*.nc")}
    return out, run.stdout, runs


def test_every_output_is_written(quick):
    out, stdout, runs = quick
    cases = all_cases(quick=True)
    assert set(runs) == {c.name for c in cases}
    for name in F.FIGURES:
        assert (out / "figures" / f"{name}.png").stat().st_size > 5_000
        assert (out / "figures" / f"{name}.pdf").stat().st_size > 5_000
    metrics = list(csv.DictReader(open(out / "metrics.csv")))
    assert len(metrics) == len(cases)
    for column in ("rms_distance_m", "max_distance_m", "final_distance_m", "overshoot_N_m", "overshoot_N_s",
                   "rise_time_s", "settling_time_s", "steady_altitude_error_m", "rms_velocity_error_m_s",
                   "effort_Fx", "saturated_Fy_s", "chattering_index", "sliding_reached_s"):
        assert column in metrics[0]
    claims = list(csv.DictReader(open(out / "claims.csv")))
    assert [int(r["id"]) for r in claims] == list(range(1, 25))
    assert set(claims[0]) == {"id", "section", "claim", "metric", "values", "verdict", "note"}
    assert {r["verdict"] for r in claims} <= {"holds", "does not hold"}
    assert all(r["note"] for r in claims if r["verdict"] == "does not hold")
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") == len(F.FIGURES)
    assert "http" not in html.replace("http-equiv", "")  # self-contained: nothing to fetch
    holds = sum(r["verdict"] == "holds" for r in claims)
    assert f"{holds} of 24 claims hold" in stdout


def test_claims_follow_the_data(quick):
    """Perturb one run: the verdict it feeds changes (claim 6, BS's altitude offset)."""
    _, _, runs = quick
    limits = load_airship().plant().wrench_max
    metrics = {name: run_metrics(ds, limits) for name, ds in runs.items()}
    before = {v.id: v.holds for v in evaluate(runs, metrics)}
    perturbed = dict(runs)
    bs = copy.deepcopy(runs["ideal-bs"])
    bs["D"] = bs.D_ref.copy()  # no altitude offset left
    perturbed["ideal-bs"] = bs
    metrics["ideal-bs"] = run_metrics(bs, limits)
    after = {v.id: v.holds for v in evaluate(perturbed, metrics)}
    assert before[6] and not after[6]
    assert {k: v for k, v in before.items() if k != 6} == {k: v for k, v in after.items() if k != 6}


def _lines(fig):
    return [line for ax in fig.axes for line in ax.get_lines()]


def test_figures_carry_the_traces_they_promise(quick):
    _, _, runs = quick
    fig = F.ideal_responses(runs)
    axes = fig.axes
    assert len(axes) == 3 and all(len(ax.get_lines()) == 3 for ax in axes)
    np.testing.assert_array_equal(axes[0].get_lines()[2].get_ydata(), runs["ideal-bsmc"].N.values)
    np.testing.assert_array_equal(axes[1].get_lines()[0].get_ydata(), -runs["ideal-bs"].D.values)
    fig = F.actual_forces(runs)
    assert len(fig.axes) == 6
    for ax, limit in zip(fig.axes, load_airship().plant().wrench_max):
        data = [line.get_ydata() for line in ax.get_lines()]
        assert len(data) == 5  # three controllers and the two limits
        assert np.isclose(np.max(np.abs(data[3])), limit)
    fig = F.ideal_trajectory(runs)
    phase = fig.axes[1]
    z1 = runs["ideal-smc"].z1.sel(eta="N").values  # ideal sensing: the law's z1 is the true error
    np.testing.assert_allclose(phase.get_lines()[1].get_xdata(), z1, atol=1e-12)
    fig = F.ideal_epsilon(runs)
    assert sum(1 for line in _lines(fig) if "epsilon" in line.get_label()) == 6
    fig = F.mission_3d(runs)
    assert len(_lines(fig)) >= 2 + 3 * 4


def test_cases_take_one_seed_and_the_quick_durations():
    cases = all_cases(quick=True, seed=5)
    assert all(c.overrides["simulation.seed"] == 5 for c in cases)
    assert all("simulation.duration" in c.overrides for c in cases)
    assert all("simulation.seed" not in c.overrides for c in all_cases())


@pytest.mark.slow
def test_full_reproduction(tmp_path):
    run = subprocess.run([sys.executable, "-m", "airshipsim.cli", "reproduce", "--out", str(tmp_path)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-3000:]
    assert len(list((tmp_path / "runs").glob("*.nc"))) == len(all_cases())
    assert "claims hold" in run.stdout
