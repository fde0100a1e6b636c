"""Trim, linearisation and the airship's modes."""

import math

import control
import numpy as np
import pytest

import airshipsim
from airshipsim.analysis.linearize import EULER_STATE_NAMES, chart_to_state, linearize
from airshipsim.analysis.modes import classify
from airshipsim.analysis.trim import trim
from airshipsim.sim.open_loop import fly


@pytest.mark.parametrize("mode", ["wrench", "actuator"])
@pytest.mark.parametrize("airspeed", [0.0, 5.0, 10.0, 15.0])
def test_trim_residual_below_1e_8(airship, mode, airspeed):
    point = trim(airspeed=airspeed, mode=mode, airship=airship)
    assert point.residual < 1e-8
    assert point.airspeed == pytest.approx(airspeed)


def test_hover_in_wind_faces_the_wind_with_zero_ground_speed(airship):
    point = trim(wind_speed=3.0, wind_from_deg=90.0, airship=airship)
    assert point.airspeed == pytest.approx(3.0)
    psi = math.atan2(2 * (point.X[9] * point.X[12]), 1 - 2 * point.X[12] ** 2)
    assert math.degrees(psi) == pytest.approx(90.0)
    from airshipsim.model.frames import earth_to_body

    S = np.empty((3, 3))
    earth_to_body(point.X[9:13], S)
    np.testing.assert_allclose(S.T @ point.X[0:3] + point.wind_ned, 0.0, atol=1e-12)


def test_linearize_defaults_and_labels():
    sys = airshipsim.linearize(airspeed=5.0)
    assert isinstance(sys, control.StateSpace)
    assert sys.state_labels == list(EULER_STATE_NAMES)
    assert sys.input_labels == ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    actuator = airshipsim.linearize(airspeed=5.0, mode="actuator")
    assert actuator.input_labels[0] == "delta_e" and actuator.ninputs == 10


def test_linearisation_predicts_the_nonlinear_response_to_a_small_perturbation(airship):
    """Nonlinear flight from trim + dz against the linear response: the difference is second
    order (well under 2 % of the perturbation's effect)."""
    sys = linearize(airspeed=5.0, airship=airship)
    point = sys.trim
    dz = np.zeros(12)
    dz[[0, 2, 4, 9, 10]] = [0.05, 0.03, 0.01, 0.01, 0.01]
    n = 200
    inputs = np.tile(point.wrench, (n, 1))
    nominal = fly(point.X, inputs, airship=airship, wind_ned=point.wind_ned)
    perturbed = fly(chart_to_state(point, dz), inputs, airship=airship, wind_ned=point.wind_ned)
    t = perturbed.t
    linear = control.forced_response(sys, T=t, U=np.zeros((6, len(t))), X0=dz).states
    for k in (100, 200):
        nonlinear = perturbed.X[k, 0:9] - nominal.X[k, 0:9]
        assert np.abs(nonlinear - linear[0:9, k]).max() < 0.02 * np.abs(linear[0:9, k] - dz[0:9]).max()


def test_hover_pendulum_frequencies_match_the_mass_matrix_and_the_pendulum_stiffness(airship):
    """At hover (no air flow) the small oscillations solve det(K - w^2 M) = 0: pendulum
    stiffness m g c_z in roll and pitch, and the tilted weight excess m_w g pushing sideways and
    aft; the virtual masses and the CG coupling of M set the periods."""
    modes = {m.name: m for m in classify(linearize(airspeed=0.0, airship=airship), 0.0)}
    g = 9.80665
    K = np.diag([0, 0, 0, 1.0, 1.0, 0]) * airship.mass * g * airship.cg[2]
    K[0, 4], K[1, 3] = airship.weighting_mass * g, -airship.weighting_mass * g
    omega = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(airship.M, K)).real)[-2:])
    assert modes["pitch pendulum"].eigenvalue.imag == pytest.approx(omega[0], rel=1e-6)
    assert modes["roll pendulum"].eigenvalue.imag == pytest.approx(omega[1], rel=1e-6)
    assert 2.0 < modes["roll pendulum"].period < 5.0
    assert 5.0 < modes["pitch pendulum"].period < 12.0


def test_modes_are_the_non_rigid_airship_picture_and_gain_damping_with_airspeed(airship):
    """Cook, Lipscombe & Goineau: pendulum oscillations in pitch and roll, surge, heave and
    yaw-sideslip subsidences.  With the hull's potential force and the fins, every mode is stable
    from 2 to 15 m/s, the pendulums gain damping with airspeed, and oscillations are pendulums."""
    def modes(V):
        return classify(linearize(airspeed=V, airship=airship), V)

    slow, fast = ({m.name: m for m in modes(V)} for V in (2.0, 10.0))
    assert fast["pitch pendulum"].damping > slow["pitch pendulum"].damping > 0.05
    assert fast["roll pendulum"].damping > slow["roll pendulum"].damping > 0.03
    for V in (2.0, 10.0, 15.0):
        table = modes(V)
        assert max(m.eigenvalue.real for m in table) < 0
        assert {m.name for m in table if m.eigenvalue.imag != 0} <= {"pitch pendulum", "roll pendulum"}
    assert {"surge", "heave subsidence", "altitude", "yaw-sideslip"} <= set(fast)


def test_the_altitude_mode_and_the_heave_subsidence_keep_their_names_at_every_airspeed(airship):
    """One slow altitude mode (minutes) and one heave subsidence (w_a, pitch joining it with
    airspeed) at each airspeed from 2 to 15 m/s, the subsidence faster with airspeed; they were
    named surge and pitch subsidence at 15 m/s, heave below."""
    previous = 0.0
    for V in (2.0, 5.0, 8.0, 10.0, 12.0, 15.0):
        table = classify(linearize(airspeed=V, airship=airship), V)
        names = [m.name for m in table]
        assert names.count("altitude") == 1 and names.count("heave subsidence") == 1, (V, names)
        altitude = next(m for m in table if m.name == "altitude")
        heave = next(m for m in table if m.name == "heave subsidence")
        assert -1e-2 < altitude.eigenvalue.real < 0 and altitude.eigenvalue.imag == 0
        assert heave.eigenvalue.real < previous
        previous = heave.eigenvalue.real



def test_a_trim_point_prints_in_one_line_naming_the_airship():
    from airshipsim.analysis.trim import trim

    text = repr(trim(airspeed=5.0, mode="actuator"))
    assert "\n" not in text and len(text) < 400
    assert text.startswith("TrimPoint(NOAMAY, actuator, airspeed=5 m/s") and "actuators=" in text
