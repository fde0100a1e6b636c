"""The plant as a python-control NonlinearIOSystem, and the linearize command."""

import warnings

import control
import numpy as np
import pytest

import airshipsim
from airshipsim.analysis.linearize import chart_jacobian, chart_to_state, linearize
from airshipsim.analysis.trim import trim
from airshipsim.cli import main
from airshipsim.sim.open_loop import fly


def _chart_derivative(point, h=1e-6):
    """``dX/dz`` (13, 12) of the linearisation's chart at the trim point."""
    T = np.empty((13, 12))
    for j in range(12):
        dz = np.zeros(12)
        dz[j] = h
        T[:, j] = (chart_to_state(point, dz) - chart_to_state(point, -dz)) / (2 * h)
    return T


def test_it_has_named_states_inputs_outputs_and_parameters():
    sys = airshipsim.to_nlsys()
    assert sys.state_labels[:3] == ["u_a", "v_a", "w_a"] and sys.state_labels[-4:] == ["q0", "q1", "q2", "q3"]
    assert sys.input_labels == ["Fx", "Fy", "Fz", "Mx", "My", "Mz"] and sys.output_labels == sys.state_labels
    assert {"plant", "wind_N", "wind_E", "wind_D"} <= set(sys.params)
    assert airshipsim.to_nlsys(mode="actuator").input_labels[0] == "delta_e"


@pytest.mark.parametrize("airspeed, mode", [(5.0, "wrench"), (None, "wrench"), (4.0, "actuator")])
def test_python_controls_linearisation_is_airshipsims(airspeed, mode):
    """control.linearize of the 13-state system, mapped through the 12-state chart, equals
    airshipsim.linearize (both are central differences: to 1e-5 of the largest entry)."""
    lin = linearize(airspeed=airspeed, mode=mode)
    point = lin.trim
    u = point.actuators if mode == "actuator" else point.wrench
    full = control.linearize(airshipsim.to_nlsys(mode=mode), point.X, u)
    T, T_plus = chart_jacobian(point.X[9:13])
    np.testing.assert_allclose(T, _chart_derivative(point), atol=1e-9)  # the chart's Jacobian, closed form
    np.testing.assert_allclose(T_plus @ T, np.eye(12), atol=1e-12)
    np.testing.assert_allclose(T_plus @ full.A @ T, lin.A, atol=1e-5 * np.abs(lin.A).max())
    np.testing.assert_allclose(T_plus @ full.B, lin.B, atol=1e-6 * np.abs(lin.B).max())


@pytest.mark.parametrize("airspeed", [None, 5.0])
def test_find_operating_point_finds_the_trim_wrench(airspeed):
    point = trim(airspeed=airspeed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # python-control counts the fixed states' outputs too
        op = control.find_operating_point(airshipsim.to_nlsys(), point.X, np.zeros(6), ix=list(range(13)),
                                          idx=list(range(6)), return_result=True)
    assert op.result.success
    np.testing.assert_allclose(op.inputs, point.wrench, atol=1e-9)


@pytest.mark.parametrize("airspeed, mode", [(None, "wrench"), (5.0, "wrench"), (4.0, "actuator")])
def test_operating_point_is_python_controls_own_at_the_trim(airspeed, mode):
    """``airshipsim.operating_point`` is what ``control.find_operating_point`` returns, solved on the
    13-state system: a unit quaternion at the trim's altitude, the velocity and rates steady, and
    python-control's linearisation there is airshipsim's 12-state one through the chart."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the false alarm on the constraints' count is the function's to silence
        op = airshipsim.operating_point(airspeed=airspeed, wind_speed=2.0, wind_from_deg=40.0, mode=mode)
    assert isinstance(op, control.OperatingPoint) and op.result.success
    assert np.linalg.norm(op.states[9:13]) == pytest.approx(1.0, abs=1e-12)
    assert -op.states[8] == pytest.approx(op.trim.airship.reference_altitude)
    xdot = op.system.dynamics(0.0, op.states, op.inputs)
    assert np.abs(xdot[0:6]).max() < 1e-9 and np.abs(xdot[9:13]).max() < 1e-12
    expected = op.trim.actuators if mode == "actuator" else op.trim.wrench
    np.testing.assert_allclose(op.inputs, expected, atol=1e-6 * max(1.0, np.abs(expected).max()))
    lin = airshipsim.linearize(airspeed=airspeed, wind_speed=2.0, wind_from_deg=40.0, mode=mode)
    full = control.linearize(op.system, op.states, op.inputs)
    T, T_plus = chart_jacobian(op.states[9:13])
    np.testing.assert_allclose(T_plus @ full.A @ T, lin.A, atol=1e-5 * np.abs(lin.A).max())


def test_input_output_response_matches_the_projects_integrator():
    """A wrench step from trim, in a steady wind: solve_ivp (python-control) against the project's
    RK4 at 0.01 s, to the RK4's truncation error."""
    point = trim(airspeed=4.0, wind_speed=2.0, wind_from_deg=30.0)
    dt, n = 0.01, 2000
    wrench = np.tile(point.wrench + np.array([20.0, 5.0, -5.0, 0.5, 2.0, 3.0]), (n, 1))
    flight = fly(point.X, wrench, dt=dt, wind_ned=point.wind_ned, lag=False, saturate=False)
    sys = airshipsim.to_nlsys(wind_ned=point.wind_ned)
    t = dt * np.arange(n + 1)
    response = control.input_output_response(sys, t, np.vstack([wrench, wrench[-1:]]).T, point.X,
                                             solve_ivp_kwargs={"rtol": 1e-10, "atol": 1e-10})
    assert flight.completed
    np.testing.assert_allclose(response.states.T, flight.X, atol=1e-6)
    assert np.abs(flight.X[-1, 6:9] - point.X[6:9]).max() > 10.0  # it did move


def test_the_linearize_command_prints_modes_and_saves_named_matrices(tmp_path, capsys):
    out = tmp_path / "lin.npz"
    assert main(["linearize", "--airspeed", "5", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "pitch pendulum" in text and "damping" in text and "period (s)" in text and "theta, q" in text
    saved = np.load(out)
    lin = linearize(airspeed=5.0)
    np.testing.assert_array_equal(saved["A"], lin.A)
    assert list(saved["states"]) == lin.state_labels and list(saved["inputs"]) == lin.input_labels
    from scipy.io import loadmat

    assert main(["linearize", "--airspeed", "5", "--out", str(tmp_path / "lin.mat")]) == 0
    np.testing.assert_array_equal(loadmat(tmp_path / "lin.mat")["B"], lin.B)
    assert main(["linearize", "--out", str(tmp_path / "lin.txt")]) == 2
