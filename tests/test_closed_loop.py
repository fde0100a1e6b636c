"""Closed-loop oracles on the airship: the ideal-BS linear error law, Lyapunov, sliding, dual
behaviour, the wind estimator, saturation, determinism, and the result's contents."""

import numpy as np
import pytest
from scipy.linalg import expm

import airshipsim
from airshipsim.model.airship import load_airship

HOLD = dict(mission={"kind": "hold", "target": [0.0, 0.0, 50.0]}, controller__model_error__weighting_mass=0.0,
            simulation__duration=40.0)


@pytest.fixture(scope="module")
def ideal_runs():
    return {c: airshipsim.simulate("positioning-ideal", controller=c, **HOLD) for c in ("bs", "smc", "bsmc")}


def test_ideal_bs_position_error_follows_the_linear_law(ideal_runs):
    """Exact model, known wind, reference independent of the state: z'' + (K1 + Lambda2) z' +
    (Lambda2 K1 + Lambda1) z = 0 on every position axis (to the RK4 error, 1e-6)."""
    ds = ideal_runs["bs"]
    K1, L1, L2 = 0.2, 0.05, 0.5
    A = np.array([[0.0, 1.0], [-(L2 * K1 + L1), -(K1 + L2)]])
    t = ds.time.values
    for axis in ("N", "E", "D"):
        z = ds.z1.sel(eta=axis).values
        z0 = np.array([z[0], 0.0])  # starts hovering: zero ground velocity
        predicted = np.array([(expm(A * ti) @ z0)[0] for ti in t[::100]])
        assert np.abs(z[::100] - predicted).max() < 1e-6
    assert abs(ds.z1.sel(eta="N").values[0]) == pytest.approx(15.0)


@pytest.mark.parametrize("controller", ["bs", "bsmc"])
def test_lyapunov_derivative_is_negative_along_ideal_runs(ideal_runs, controller):
    ds = ideal_runs[controller]
    assert ds.lyapunov.values[0] > 1.0
    assert ds.lyapunov_dot.values.max() <= 1e-9
    assert ds.lyapunov.values[-1] < 1e-2 * ds.lyapunov.values[0]


def _held_from(ds, band):
    s = np.abs(ds.sigma.sel(eta="N").values)
    outside = np.nonzero(s >= band)[0]
    return outside[-1] + 1 if len(outside) else 0


def test_ideal_smc_reaches_the_surface_in_finite_time_and_stays_in_a_band(ideal_runs):
    ds = ideal_runs["smc"]
    band = 5 * 0.1 * 0.01  # a few switching-gain steps: Lambda_s dt
    k = _held_from(ds, band)
    assert 1.0 < ds.time.values[k] < 10.0
    assert abs(ds.z1.sel(eta="N").values[k]) > 5.0  # reached far from the target, then slides


def test_bsmc_dual_behaviour_and_the_variable_gain(ideal_runs):
    """Fixed gain: BSMC holds the surface only once the critical gain Lambda1 |z1| falls below
    Lambda_s (|z1_N| < 0.1 / 0.05 = 2 m); with rho(z) = max|Lambda1 z1| + rho0 it slides early."""
    band = 1e-2
    fixed = ideal_runs["bsmc"]
    k = _held_from(fixed, band)
    z_at = abs(fixed.z1.sel(eta="N").values[k])
    assert 0.2 < z_at < 2.0
    s = fixed.sigma.sel(eta="N").values
    assert np.abs(s[: k - 10]).min() < band  # it crossed the surface before, without staying
    variable = airshipsim.simulate("positioning-ideal", controller="bsmc", controller__variable_gain=True, **HOLD)
    k_var = _held_from(variable, band)
    assert abs(variable.z1.sel(eta="N").values[k_var]) > 10.0
    assert variable.time.values[k_var] < 0.3 * fixed.time.values[k]


def test_estimator_converges_to_a_constant_wind_when_the_heading_changes(rng):
    """The Kalman filter alone, fed with noisy Pitot and GPS data of an airship turning at 5 m/s
    airspeed in a 2 m/s wind: the wind is observable through the heading change."""
    from airshipsim.model.frames import earth_to_body, quaternion_from_euler
    from airshipsim.wind.estimator import WindFilter, make_filter_work, wind_predict, wind_update

    wind = np.array([1.2, -1.6, 0.0])
    filt = WindFilter(gust_rates=np.zeros((3, 3)), convection_speed=np.zeros(1), q_horizontal=0.01,
                      q_vertical=0.01, r_pitot=0.1**2 + 0.1**2, r_vertical=0.25, air_data=0)
    w, P_cov, S, innovation, work = np.zeros(3), 4.0 * np.eye(3), np.empty((3, 3)), np.empty(2), make_filter_work()
    errors = []
    for k in range(1200):  # 60 s at 20 Hz, turning at 6 deg/s
        earth_to_body(quaternion_from_euler(0.0, 0.0, np.radians(6.0 * k / 20)), S)
        v_ground = S.T @ np.array([5.0, 0.0, 0.0]) + wind
        air = np.array([5.0 + rng.normal(0, 0.1), 0.0, 0.0])  # a Pitot: only the body-x airspeed
        wind_predict(P_cov, filt, k, 0.05)
        wind_update(w, P_cov, filt, S, v_ground + rng.normal(0, 0.1, 3), air, innovation, work)
        errors.append(np.linalg.norm(w - wind))
    assert errors[0] > 0.5 and np.median(errors[-400:]) < 0.08 and max(errors[-400:]) < 0.25
    assert np.isfinite(innovation).all() and innovation[1] > 0


def test_closed_loop_estimate_improves_on_a_wrong_start():
    ds = airshipsim.simulate("positioning-actual", controller="bsmc", wind__turbulence__sigma=0.0,
                             estimator__initial="zero", estimator__initial_sigma=2.0, sensors__air_data=False)
    error = np.linalg.norm((ds.wind_est - ds.wind).sel(ned=["N", "E"]).values, axis=1)
    assert error[0] > 1.0 and error[-1] < 0.3
    assert np.isfinite(ds.innovation.values).any()


def test_actual_configuration_never_exceeds_the_limits():
    P = load_airship().plant()
    ds = airshipsim.simulate("positioning-actual", controller="bsmc")
    assert np.all(np.abs(ds.force.values) <= P.wrench_max + 1e-9)
    assert np.abs(ds.force_cmd.values).max(axis=0)[1] > P.wrench_max[1]  # Fy asked for more


def test_actuator_mode_keeps_actuator_ranges_and_reports_allocation():
    P = load_airship().plant()
    ds = airshipsim.simulate("velocity-tracking", controller="bsmc", actuation__mode="actuator",
                             simulation__duration=10.0)
    assert ds.attrs["status"] == "completed"
    u = ds.actuator.values
    assert np.all(u >= P.u_min - 1e-9) and np.all(u <= P.u_max + 1e-9)
    assert "allocation_error" in ds and np.isfinite(ds.allocation_error.values).all()


def test_same_seed_bit_identical_and_seed_matters():
    a = airshipsim.simulate("windshift", controller="smc", simulation__duration=20.0)
    b = airshipsim.simulate("windshift", controller="smc", simulation__duration=20.0)
    c = airshipsim.simulate("windshift", controller="smc", simulation__duration=20.0, seed=7)
    assert a.equals(b) and a.attrs == b.attrs
    assert not np.array_equal(a.N.values, c.N.values)


def test_result_has_every_documented_variable_with_units(ideal_runs):
    ds = ideal_runs["bsmc"]
    for name in ("N", "E", "D", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "airspeed", "alpha", "beta",
                 "N_ref", "E_ref", "D_ref", "psi_ref", "force_cmd", "force", "z1", "z2", "sigma", "lyapunov",
                 "lyapunov_dot", "wind", "wind_est"):
        assert name in ds, name
        assert (ds[name].attrs.get("units") or ds[name].attrs.get("component_units")) and ds[name].attrs["long_name"]
    assert list(ds.force.axis.values) == ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    assert ds.z1.sizes["eta"] == 7
    for key in ("controller", "config", "seed", "airshipsim_version", "scenario"):
        assert key in ds.attrs
    rerun = airshipsim.simulate(_scenario_from_text(ds.attrs["scenario"]), controller="bsmc")
    assert np.array_equal(rerun.N.values, ds.N.values)


def _scenario_from_text(text):
    import tomllib

    from airshipsim.sim.scenario import Scenario

    return Scenario.model_validate(tomllib.loads(text))


def test_ground_velocity_and_airspeed_are_consistent(ideal_runs):
    ds = ideal_runs["bs"]
    assert ds.airspeed.values[0] == pytest.approx(1.0)  # hovering in 1 m/s
    assert np.abs(np.hypot(ds.u, np.hypot(ds.v, ds.w)).values[0]) < 1e-12


def test_simulate_command_writes_netcdf_and_reports_bad_keys(tmp_path, capsys):
    import xarray as xr

    from airshipsim.cli import main

    out = tmp_path / "run.nc"
    assert main(["simulate", "positioning-ideal", "--controller", "bs", "--set", "simulation.duration=5",
                 "--out", str(out)]) == 0
    ds = xr.open_dataset(out)
    assert ds.attrs["controller"] == "bs" and float(ds.time[-1]) == pytest.approx(5.0)
    capsys.readouterr()
    assert main(["simulate", "positioning-ideal", "--set", "controller.epsilon=-1"]) == 2
    err = capsys.readouterr().err
    assert "controller.epsilon" in err and "Traceback" not in err


def test_overrides_of_a_scenario_object_keep_the_other_keys():
    scenario = airshipsim.load_scenario("windshift")
    ds = airshipsim.simulate(scenario, controller="bs", wind__speed=3.0, simulation__duration=2.0)
    import tomllib

    resolved = tomllib.loads(ds.attrs["scenario"])
    assert resolved["wind"]["speed"] == 3.0 and resolved["wind"]["shift"]["speed"] == 3.0
    assert resolved["wind"]["turbulence"]["sigma"] == 1.0


def test_diagnostics_off_drops_only_the_lyapunov_outputs():
    full = airshipsim.simulate("windshift", controller="bsmc", simulation__duration=5.0)
    lean = airshipsim.simulate("windshift", controller="bsmc", simulation__duration=5.0, simulation__diagnostics=False)
    assert "lyapunov" in full and "lyapunov" not in lean and "lyapunov_dot" not in lean
    assert np.array_equal(full.N.values, lean.N.values) and np.array_equal(full.force.values, lean.force.values)


def test_scenarios_lists_the_bundled_ones(capsys):
    from airshipsim.cli import main

    assert main(["scenarios"]) == 0
    out = capsys.readouterr().out
    for name in ("positioning-ideal", "positioning-actual", "windshift", "mission-3d", "velocity-tracking"):
        assert name in out


def test_uncompiled_run_gives_the_same_flight():
    """NUMBA_DISABLE_JIT=1 runs the very same functions as plain Python (debugging, coverage),
    the paper's law and a baseline (a ``CompiledLaw``, stepped from Python there)."""
    import os
    import subprocess
    import sys

    code = ("import airshipsim\nfor law in ('bsmc', 'pid'):\n"
            "    ds = airshipsim.simulate('positioning-actual', controller=law, simulation__duration=0.3)\n"
            "    print(repr(float(ds.N[-1])), repr(float(ds.force[-1, 1])))")
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    plain = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert plain.returncode == 0, plain.stderr[-2000:]
    for law, line in zip(("bsmc", "pid"), plain.stdout.splitlines()):  # the PID: a CompiledLaw, stepped
        ds = airshipsim.simulate("positioning-actual", controller=law, simulation__duration=0.3)
        N, Fy = (float(v) for v in line.split())
        assert N == pytest.approx(float(ds.N[-1]), abs=1e-9) and Fy == pytest.approx(float(ds.force[-1, 1]), abs=1e-7)


def test_a_diverging_flight_stops_with_time_and_state_and_keeps_its_data(tmp_path, capsys):
    """Gains far beyond what a 0.01 s step can integrate: the run stops, says when and where,
    the command exits 1 and the file holds what was computed."""
    import xarray as xr

    from airshipsim.cli import main

    out = tmp_path / "diverged.nc"
    assert main(["simulate", "positioning-ideal", "--controller", "bs", "--set", "controller.K1=40.0",
                 "--set", "controller.Lambda2=40.0", "--out", str(out)]) == 1
    printed = capsys.readouterr()
    assert "Traceback" not in printed.err and "diverged at t =" in printed.out and "u_a=" in printed.out
    ds = xr.open_dataset(out)
    assert ds.attrs["status"] == "diverged" and 1 <= ds.sizes["time"] < 8001


def test_ideal_record_holds_the_wrench_that_acts_over_each_step():
    """Continuous control with sign switching chatters between RK4 stages; the recorded wrench is
    their RK4-weighted mean, so the momentum balance closes step by step: M (x_{k+1} - x_k) / dt
    matches the plant's derivative under the recorded wrench, pitch row included (the first
    stage's wrench alone misses it by the switching amplitude, about 200 N m)."""
    from airshipsim.model.dynamics import make_workspace
    from airshipsim.model.inputs import WRENCH_MODE, held_input_derivative
    from airshipsim.sim.build import build_loop
    from airshipsim.sim.integrate import stage_wind

    loop = build_loop(airshipsim.load_scenario("positioning-ideal"), "smc")
    n = loop.fly()
    X, f, P = loop.record.X, loop.record.f, loop.spec.plant.params
    dt = loop.scenario.simulation.dt
    W, Xdot = make_workspace(), np.empty(13)
    residual = []
    for k in range(0, n - 1, 7):
        stage_wind(loop.wind[k], loop.wind[k + 1], 0.0, dt, W)
        held_input_derivative(P, X[k], f[k], WRENCH_MODE, W, Xdot)
        residual.append(P.M @ ((X[k + 1, 0:6] - X[k, 0:6]) / dt - Xdot[0:6]))
    residual = np.array(residual)
    pitch = residual[:, 4]
    assert np.sqrt(np.mean(pitch**2)) < 5.0  # N m
    assert np.abs(f[:n, 4]).max() > 50.0  # the switching really is there


def test_every_bundled_scenario_commands_less_than_ten_times_the_limits():
    """With continuous references the law never asks for an impulse: flown ideally (true state,
    no saturation, so that only the reference drives the law), every bundled mission commands
    less than 10 times the limits and completes; a heading jump once asked for 3e7 N m.  The
    wind shift is left out: its step in the wind is, by its definition, an impulse."""
    limits = load_airship().params.wrench_max
    for name in sorted(set(airshipsim.sim.scenario.bundled_scenarios()) - {"windshift"}):
        ds = airshipsim.simulate(name, controller="bsmc", config="ideal")
        expected = "touched down" if name == "mission-3d" else "completed"  # its landing ends on the ground
        assert ds.attrs["status"] == expected, (name, ds.attrs["message"])
        ratio = np.nanmax(np.abs(ds.force_cmd.values) / limits)
        assert ratio < 10.0, (name, ratio)


def test_wind_shift_form_decides_whether_the_step_drags_the_airship():
    """A 2 m/s step of wind: as an air mass accelerating as a whole (the default) it drags hull
    and virtual masses along, so the ground velocity jumps at the step; as a frozen front the
    airship crosses, the ground velocity is continuous and the air velocity jumps instead."""
    jumps = {}
    for form in ("air-mass", "frozen"):
        ds = airshipsim.simulate("windshift", controller="bsmc", config="ideal", wind__shift__form=form,
                                 wind__shift__duration=0.0, wind__turbulence__sigma=0.0)
        k = int(np.argmax(np.linalg.norm(np.diff(ds.wind.values, axis=0), axis=1)))
        ground = np.linalg.norm(ds.v_ground.values[k + 2] - ds.v_ground.values[k - 1])
        air = abs(ds.airspeed.values[k + 2] - ds.airspeed.values[k - 1])
        jumps[form] = ground, air
    assert jumps["air-mass"][0] > 1.0 and jumps["air-mass"][1] < 0.5
    assert jumps["frozen"][0] < 0.1 and jumps["frozen"][1] > 1.0


def test_the_record_keeps_what_the_law_saw(ideal_runs):
    """Ideal sensing: the law saw the true state; measured sensing: GPS-like errors of tenths of a metre."""
    ideal = ideal_runs["bsmc"]
    np.testing.assert_array_equal(ideal.eta_hat.sel(eta="N").values, ideal.N.values)
    np.testing.assert_allclose(np.linalg.norm(ideal.x_hat.values[:, :3], axis=1), ideal.airspeed.values, atol=1e-12)
    np.testing.assert_array_equal(ideal.x_hat.sel(body="r").values, ideal.r.values)
    actual = airshipsim.simulate("positioning-actual", controller="bsmc", simulation__duration=20.0)
    error = actual.eta_hat.sel(eta="N").values - actual.N.values
    assert 0.05 < np.sqrt(np.mean(error**2)) < 1.0  # 0.3 m GPS noise, dead-reckoned between fixes


def test_a_gps_fix_reads_its_own_row_of_the_fixes_noise():
    """The GPS noise table has one row per fix (every ``gps_every`` steps), and the position the
    law sees at a fix is the true one plus that fix's row: nothing is drawn for the steps between."""
    from airshipsim.sim.build import draw, prepare
    from airshipsim.sim.scenario import load_scenario
    from airshipsim.sim.simulate import label

    loop = draw(prepare(load_scenario("positioning-actual", {"simulation.duration": 20.0}), "bsmc"), 4)
    every, noise = loop.spec.sensors.params.gps_every, loop.spec.sensors.params.gps_noise
    assert every > 1 and noise.shape == (loop.spec.n // every + 1, 6)
    ds = label(loop, loop.fly(), "completed")
    seen = ds.eta_hat.sel(eta=["N", "E", "D"]).values[::every] - np.column_stack([ds.N, ds.E, ds.D])[::every]
    np.testing.assert_allclose(seen, noise[:, 0:3], rtol=0, atol=1e-11)  # (N + n) - N rounds
    assert 0.1 < np.std(noise[:, 0:3]) < 1.0


def test_sensor_noise_tables_are_the_generators_normals_scaled():
    """The compiled draw of a noise table gives ``rng.standard_normal((m, k)) * scale`` value for
    value, and leaves the generator where NumPy's draw would (the next table follows on)."""
    from airshipsim.sim.blocks.sensors import noise_table

    scale = np.array([0.3, 0.3, 0.5, 0.1, 0.1, 0.2])
    compiled, numpy_rng = np.random.default_rng(7), np.random.default_rng(7)
    for m in (1, 25, 20001):
        np.testing.assert_array_equal(noise_table(compiled, scale, np.empty((m, 6))),
                                      numpy_rng.standard_normal((m, 6)) * scale)
    assert compiled.standard_normal() == numpy_rng.standard_normal()


AT_UPDATES_ONLY = ("innovation", "innovation_var")  # the wind filter's, NaN between its updates


@pytest.mark.parametrize("scenario, controller, overrides", [
    ("positioning-ideal", "smc", {}), ("positioning-ideal", "bsmc", {}), ("positioning-ideal", "bs", {}),
    ("positioning-ideal", "smc", {"configuration__switching": "sat", "controller__epsilon": 0.5}),
    ("positioning-actual", "bsmc", {}), ("positioning-actual", "bsmc", {"actuation__mode": "actuator"}),
    ("mission-3d", "smc", {"mission__partial": True}), ("positioning-actual", "pid", {})])
def test_the_records_last_sample_is_the_same_kind_of_value_as_the_others(scenario, controller, overrides):
    """No recorded variable jumps at the end: the change into the last sample is no larger than
    the largest change between two samples before it (with sign switching, the ideal law's wrench
    at a single RK4 stage is a spike of the switching gain's size: 208 N m in My against 2 N m)."""
    ds = airshipsim.simulate(scenario, controller=controller, simulation__duration=20.0, **overrides)
    checked = 0
    for name, variable in ds.data_vars.items():
        if variable.dims[:1] != ("time",) or variable.dtype.kind != "f" or name in AT_UPDATES_ONLY:
            continue
        x = variable.values.reshape(ds.sizes["time"], -1)
        assert np.isfinite(x[-1]).all() == np.isfinite(x[-2]).all(), name
        steps = np.diff(x, axis=0)
        if name in ("actuator", "actuator_cmd"):  # the tilts turn through 360 deg: -pi and pi are one angle
            steps[:, 6:10] = np.angle(np.exp(1j * steps[:, 6:10]))
        steps = np.abs(steps)
        before = np.nanmax(steps[:-1], axis=0)
        assert np.all(~(steps[-1] > 1.5 * before + 1e-9)), (name, steps[-1], before)
        checked += 1
    assert checked >= 20
