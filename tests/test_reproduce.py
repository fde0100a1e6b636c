"""``airshipsim reproduce --quick``: every output, claims derived from the runs, figures with their traces."""

import copy
import csv
import re
import subprocess
import sys

import matplotlib.pyplot as plt
import numpy as np
import pytest

from airshipsim.metrics.run import run_metrics
from airshipsim.model.airship import load_airship
from airshipsim.reproduce import figures as F
from airshipsim.reproduce import main
from airshipsim.reproduce.cases import CONTROLLERS, FIGURE_ONLY, Draw, all_cases, draw_cases, turbulent_groups
from airshipsim.reproduce.claims import evaluate_group
from airshipsim.reproduce.main import DEFAULT_SEEDS, FIGURE_CLAIMS, QUICK_SEEDS, figure_seed, seed_bands
from airshipsim.reproduce.statistics import VERDICTS


def test_every_output_is_written(quick):
    out, stdout, runs = quick
    cases = all_cases(quick=True)
    assert set(runs) == {c.name for c in cases}  # the deterministic cases and every figure-seed run
    seeded = {p.stem.rsplit("-seed", 1)[0] for p in (out / "runs").glob("*-seed*.nc")}
    assert seeded == {c.name for c in cases if c.group in turbulent_groups(cases)}
    for name in F.FIGURES:
        assert (out / "figures" / f"{name}.png").stat().st_size > 5_000
        assert (out / "figures" / f"{name}.pdf").stat().st_size > 5_000
    metrics = list(csv.DictReader(open(out / "metrics.csv")))
    groups = turbulent_groups(cases)
    deterministic = [c for c in cases if c.group not in groups]
    figure_only = [c for c in cases if c.group in groups and c.controller in FIGURE_ONLY]  # figures' seeds only
    assert len(metrics) >= len(deterministic) + len(groups) * 2 * QUICK_SEEDS * len(CONTROLLERS) + len(figure_only)
    assert {"actual-pid", "mission-lqr"} <= {r["case"] for r in metrics}
    assert {r["draw"] for r in metrics} == {"deterministic"} | {f"{calm}seed {s}" for s in range(1, QUICK_SEEDS + 1)
                                                               for calm in ("", "calm, ")}
    for column in ("rms_distance_m", "max_distance_m", "final_distance_m", "overshoot_N_m", "overshoot_N_s",
                   "rise_time_s", "settling_time_s", "steady_altitude_error_m", "rms_velocity_error_m_s",
                   "effort_Fx", "saturated_Fy_s", "saturation_episodes_Fy", "chattering_index", "sliding_reached_s"):
        assert column in metrics[0]
    claims = list(csv.DictReader(open(out / "claims.csv")))
    assert [int(r["id"]) for r in claims] == list(range(1, 25))
    assert list(claims[0]) == ["id", "section", "claim", "metric", "seeds", "verdict", "deciding_part", "unit", "effect",
                               "ci_low", "ci_high", "relevance", "share_holds", "share_low", "share_high",
                               "verdict_calm", "share_holds_calm", "seed_dependent", "verdict_halves",
                               "depends_on_interval", "note"]
    parts = list(csv.DictReader(open(out / "claim_parts.csv")))
    for row in claims:
        assert row["verdict"] in VERDICTS and row["verdict_calm"] in VERDICTS and row["note"]
        assert int(row["seeds"]) == (1 if row["section"] == "IV.A" else QUICK_SEEDS)
        assert float(row["share_low"]) <= float(row["share_holds"]) <= float(row["share_high"])
        assert 0.0 <= float(row["share_holds_calm"]) <= 1.0
        assert float(row["ci_low"]) <= float(row["effect"]) <= float(row["ci_high"])
        own = [p for p in parts if p["id"] == row["id"]]
        assert row["deciding_part"] in {p["part"] for p in own} and all(float(p["relevance"]) >= 0 for p in own)
    html = (out / "report.html").read_text()
    assert "<a href='metrics.csv'>" in html and html.count("<tr>") < 40 + 2 * len(parts)  # no metrics table
    assert html.count("<img src='data:image/png;base64,") == len(F.FIGURES)
    assert not re.search(r"<script[^>]*\bsrc\s*=", html)  # plotly's JavaScript is inline
    outside_images = re.sub(r"data:image/png;base64,[A-Za-z0-9+/=]+", "", html)
    markup = re.sub(r"<script[^>]*>.*?</script>", "", outside_images, flags=re.S)  # the inline library's code
    assert not re.search(r"(src|href)\s*=\s*['\"]?https?:|url\(", markup)  # self-contained: nothing to fetch
    counts = {v: sum(r["verdict"] == v for r in claims) for v in VERDICTS}
    assert (f"{counts['holds']} of 24 claims hold, {counts['no effect']} no effect, {counts['indeterminate']} "
            f"indeterminate, {counts['contradicted']} contradicted (over {QUICK_SEEDS} seeds;") in stdout
    if "compiling the simulation loop" in stdout:  # a cold cache: the total follows the announcement
        assert re.search(r"compiled (the \d kinds of flight|\d+ functions) in \d+ s", stdout)


def test_claims_follow_the_data(quick):
    """Perturb one run: the margins it feeds change sign (claim 6, BS's altitude offset); only the
    claims that read BS's altitude (4 through the 3-D distance, 6 and 10) move."""
    _, _, runs = quick
    limits = load_airship().plant().wrench_max
    ideal = {name: ds for name, ds in runs.items() if ds.attrs["draw"] == "deterministic"}
    metrics = {name: run_metrics(ds, limits) for name, ds in ideal.items()}
    before = evaluate_group("ideal", ideal, metrics)
    perturbed = dict(ideal)
    bs = copy.deepcopy(ideal["ideal-bs"])
    bs["D"] = bs.D_ref.copy()  # no altitude offset left
    perturbed["ideal-bs"] = bs
    metrics["ideal-bs"] = run_metrics(bs, limits)
    after = evaluate_group("ideal", perturbed, metrics)
    offset_before, offset_after = before[6][1]["bs_offset"], after[6][1]["bs_offset"]
    assert offset_before.value > offset_before.relevance and offset_after.value == 0.0
    assert after[10][1]["smc_worse_0.5"].value > before[10][1]["smc_worse_0.5"].value
    assert {k: v[1] for k, v in before.items() if k not in (4, 6, 10)} == \
        {k: v[1] for k, v in after.items() if k not in (4, 6, 10)}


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
    np.testing.assert_allclose(phase.get_lines()[1].get_xdata(), z1, atol=1e-5)  # float32 run files
    fig = F.ideal_epsilon(runs)
    assert sum(1 for line in _lines(fig) if "epsilon" in line.get_label()) == 6
    fig = F.mission_3d(runs)
    assert len(_lines(fig)) >= 2 + 3 * 4


def test_a_draw_flies_every_controller_in_the_same_seed_and_calm_turns_turbulence_off():
    cases = all_cases(quick=True)
    assert all("simulation.duration" in c.overrides for c in cases)
    seeded = draw_cases(cases, Draw("actual", 5))
    assert sorted(c.controller for c in seeded) == sorted(CONTROLLERS)
    assert all(c.overrides["simulation.seed"] == 5 and c.scenario == "positioning-actual" for c in seeded)
    calm = draw_cases(cases, Draw("mission", 4, calm=True))
    assert all(c.overrides["wind.turbulence.sigma"] == 0.0 and c.overrides["simulation.seed"] == 4 for c in calm)
    assert "bsmc1" in {c.controller for c in draw_cases(cases, Draw("mission", 2, figure=True))}
    assert set(turbulent_groups(cases)) == {"actual", "windshift", "mission"}


def test_a_figure_draws_the_seed_median_on_the_margins_of_its_claims():
    """Two parts: seed 1 is the median of the first and the lowest of the second; seed 3 the median
    of the second and next to the median of the first: the closest to the median in both, drawn."""
    from airshipsim.reproduce.statistics import Margin

    a = {1: 3.0, 2: 1.0, 3: 4.0, 4: 2.0, 5: 5.0}  # ranks: 1 median
    b = {1: 1.0, 2: 5.0, 3: 3.0, 4: 2.0, 5: 4.0}  # ranks: 3 median
    results = {Draw("g", s): {"claims": {7: ({}, {"a": Margin(a[s], "m", 0, "t"), "b": Margin(b[s], "m", 0, "t")})}}
               for s in a}
    assert figure_seed(results, "g", (7,), list(a)) == 3
    assert set(FIGURE_CLAIMS) <= set(F.FIGURES)


@pytest.mark.slow
def test_full_reproduction(tmp_path):
    run = subprocess.run([sys.executable, "-m", "airshipsim", "reproduce", "--out", str(tmp_path)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-3000:]
    assert len(list((tmp_path / "runs").glob("*.nc"))) >= len(all_cases())
    assert f"over {DEFAULT_SEEDS} seeds" in run.stdout


def _overlaps(a, b, tolerance=1.0):
    return a.x0 < b.x1 - tolerance and b.x0 < a.x1 - tolerance and a.y0 < b.y1 - tolerance and b.y0 < a.y1 - tolerance


def test_figures_keep_legends_off_the_data(quick):
    """Every legend of a 2-D panel lies outside every panel's data area (the 3-D view's own excepted)."""
    _, _, runs = quick
    for name, (function, _, _) in F.FIGURES.items():
        fig = function(runs)
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        panels = [ax for ax in fig.axes if ax.name != "3d"]
        legends = [ax.get_legend() for ax in panels if ax.get_legend()] + list(fig.legends)
        assert legends or {ax.get_title() for ax in panels} >= {"BS", "SMC", "BSMC"}, name  # or titled columns
        for legend in legends:
            box = legend.get_window_extent(renderer)
            for ax in panels:
                assert not _overlaps(box, ax.get_window_extent(renderer)), (name, ax.get_ylabel())
        plt.close(fig)


def test_mission_figures_tell_the_controllers_apart(quick):
    _, _, runs = quick
    fig = F.mission_forces(runs)
    assert len(fig.axes) == 9
    for col, c in enumerate(CONTROLLERS):
        for row, axis in enumerate(("Fx", "Fy", "Fz")):
            line = fig.axes[3 * row + col].get_lines()[0]
            np.testing.assert_array_equal(line.get_ydata(), runs[f"mission-{c}"].force.sel(axis=axis).values)
    psi = F.mission_euler(runs).axes[2].get_lines()[0].get_ydata()
    assert np.abs(np.diff(psi)).max() < 90.0  # degrees, unwrapped: no jump of 360


def test_bands_are_the_5_to_95_percent_range_across_seeds(quick):
    seeds = list(range(1, 21))
    results = {Draw("g", s): {"series": {"g-bs": {"time": np.arange(3.0), "airspeed": np.full(3, float(s))}}}
               for s in seeds}
    t, low, high = seed_bands(results, ["g"], seeds)["g-bs"]["airspeed"]
    np.testing.assert_allclose(low, np.percentile(seeds, 5))
    np.testing.assert_allclose(high, np.percentile(seeds, 95))
    _, _, runs = quick
    t = runs["mission-bs"].time.values
    bands = {f"mission-{c}": {f"{a}_error": (t, np.full(t.size, -1.0), np.full(t.size, 1.0)) for a in "NED"}
             for c in CONTROLLERS}
    fig = F.mission_3d(runs, bands)
    assert sum(len(ax.collections) for ax in fig.axes[1:]) == 9  # a band per controller and panel


def test_every_sensitivity_prepares_every_scenario_it_changes():
    """Each variant's overrides make a valid run of every scenario of the reproduction: the 150 m
    turns lengthen the 3-D mission, which therefore flies longer, while the shortened 3-D mission
    of ``--quick`` stays short.  Before, that variant stopped the whole ``--sensitivity`` run: the
    495 s duration cut its 556.5 s mission."""
    from airshipsim.guidance.mission import MissionGeometry
    from airshipsim.reproduce.cases import QUICK_DURATION, turbulent_groups
    from airshipsim.sim.build import prepare
    from airshipsim.sim.scenario import load_scenario

    cases = all_cases()
    draws = [main.Draw(main.DETERMINISTIC)] + [main.Draw(g, 1) for g in turbulent_groups(cases)]
    for _, overrides in main.SENSITIVITIES.values():
        first = {}
        for d in draws:
            for case in main.draw_cases(cases, d, overrides):
                first.setdefault(case.scenario, case)
        assert len(first) == 4
        for case in first.values():
            prepare(load_scenario(case.scenario, case.overrides), "bsmc")
    turns = main.SENSITIVITIES["turns-150m"][1]
    quick = main.draw_cases(all_cases(quick=True), main.Draw("mission", 1), turns)[0].overrides
    full = main.draw_cases(cases, main.Draw("mission", 1), turns)[0].overrides
    assert quick["mission.turn_radius"] == full["mission.turn_radius"] == 150.0
    assert quick["simulation.duration"] == QUICK_DURATION["mission-3d"]
    assert full["simulation.duration"] == MissionGeometry(radius=150.0).duration > 495.0


def test_sensitivity_names_the_assumption_a_verdict_hangs_on(monkeypatch):
    """With the law's buoyancy exact, BS keeps no altitude offset the figure could show: claim 6
    shows no effect, and its note in claims.csv says so."""
    monkeypatch.setattr(main, "SENSITIVITIES", {"exact-buoyancy": main.SENSITIVITIES["exact-buoyancy"]})
    cases = all_cases(quick=True)
    baseline = main.claim_rows(main.fly_draws(main.draw_jobs(cases, [1], None), 1, False), [1])[0]
    rows = main.sensitivity_rows(cases, baseline, [1], 1, False)
    verdict = {(r["variant"], r["id"]): r["verdict"] for r in rows}
    assert verdict[("baseline", 6)] == "holds" and verdict[("exact-buoyancy", 6)] == "no effect"
    main._flips(baseline, rows)
    assert "exact-buoyancy" in baseline[5]["note"]


def _numpy_sums(run, limits):
    """The metrics' sums written as plain NumPy expressions (the oracle of :func:`flight_sums`)."""
    d = np.sqrt(sum((x - x_ref) ** 2 for x, x_ref in zip(run.position, run.position_ref)))
    tail = run.t >= 0.8 * run.t[-1]
    force = run.force
    return {"rms_distance_m": np.sqrt(np.mean(d**2)), "max_distance_m": d.max(), "final_distance_m": d[-1],
            "steady_altitude_error_m": np.mean(-(run.position[2] - run.position_ref[2])[tail]),
            "rms_velocity_error_m_s": np.sqrt(np.mean(np.sum((run.v_ground - run.v_ref) ** 2, axis=1))),
            "effort_over_limits_s": np.sum(np.abs(force) / limits) * (run.t[1] - run.t[0]),
            "chattering_index": np.mean(np.abs(np.diff(run.force_cmd, n=2, axis=0)) / limits) if len(run.t) > 2
            else np.nan,
            **{f"effort_{a}": np.sum(np.abs(force[:, i])) * (run.t[1] - run.t[0]) for i, a in enumerate("XYZ")},
            **{f"saturated_F{a}_s": np.sum(np.abs(run.force_demand[:, i]) > limits[i]) * (run.t[1] - run.t[0])
               for i, a in enumerate("xyz")}}


@pytest.mark.parametrize("scenario, controller, changes", [
    ("positioning-actual", "smc", {}),
    ("mission-3d", "bsmc", {"config": "actual", "simulation__duration": 60.0, "mission__partial": True}),
    ("positioning-actual", "bsmc", {"controller__K1": [1000.0] * 7, "configuration__saturation": False,
                                    "configuration__lag": False, "initial__north": -20.0, "simulation__duration": 5.0}),
])
def test_metrics_sums_are_numpys_bit_for_bit(scenario, controller, changes):
    """The compiled pass sums in NumPy's order: each metric equals its NumPy expression exactly,
    on a calm positioning, a turbulent mission and a run that diverges (steps of every length)."""
    import airshipsim
    from airshipsim.metrics.run import flown

    ds = airshipsim.simulate(scenario, controller, **changes)
    run, limits = flown(ds), np.asarray(ds.attrs["wrench_limits"], dtype=float)
    metrics = run_metrics(ds, limits)
    expected = _numpy_sums(run, limits)
    expected["effort_Fx"], expected["effort_Fy"], expected["effort_Fz"] = (
        expected.pop("effort_X"), expected.pop("effort_Y"), expected.pop("effort_Z"))
    for name, value in expected.items():
        assert metrics[name] == float(value) or (np.isnan(value) and np.isnan(metrics[name])), name


def test_metrics_rows_follow_the_draws_not_the_workers(quick):
    """metrics.csv lists the draws in the order they are defined (deterministic, then each turbulent
    group per seed, calm and turbulent, then the median-seed figure runs), whatever order two workers
    finished them in: a rerun writes the same file."""
    from airshipsim.reproduce.main import draw_jobs

    out, _, _ = quick
    rows = [(r["case"], r["draw"]) for r in csv.DictReader(open(out / "metrics.csv"))]
    jobs = draw_jobs(all_cases(quick=True), list(range(1, QUICK_SEEDS + 1)), None)
    expected = [(c.name, draw.label) for draw, cases, _ in jobs for c in cases]
    assert rows[: len(expected)] == expected
    assert {draw for _, draw in rows[len(expected):]} <= {f"seed {s}" for s in range(1, QUICK_SEEDS + 1)}


def test_the_tuned_gains_variant_gives_each_law_its_own_gains_and_leaves_the_ideal_cases():
    """The bundled tuned gains (airshipsim tune --study fair-comparison) reach each controller of
    the positioning, the wind shift and the 3-D mission; the ideal cases keep the paper's gains."""
    import tomllib

    tuned = tomllib.loads(main.TUNED_GAINS.read_text())
    _, overrides = main.SENSITIVITIES["tuned-gains"]
    cases = all_cases()
    for group, scenario in (("actual", "positioning-actual"), ("windshift", "positioning-actual"),
                            ("mission", "mission-3d")):
        for case in main.draw_cases(cases, Draw(group, 1), overrides):
            assert case.overrides["controller.K1"] == tuned[scenario][case.controller]["keys"]["controller.K1"]
    assert all("controller.K1" not in c.overrides for c in main.draw_cases(cases, Draw(main.DETERMINISTIC), overrides)
               if c.group == "ideal")
    bs, bsmc = (tuned["mission-3d"][c]["keys"]["controller.K1"] for c in ("bs", "bsmc"))
    assert bs != bsmc
