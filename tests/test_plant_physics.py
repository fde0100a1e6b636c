"""Physics oracles of the plant: energy, buoyancy, signs of the aerodynamic moments, wind."""

import math

import numpy as np
import pytest

from airshipsim.model.aerodynamics import aerodynamic_wrench
from airshipsim.model.dynamics import make_workspace, plant_derivative
from airshipsim.model.frames import earth_to_body
from airshipsim.model.kinodynamics import gravity_wrench, kinetic_energy
from airshipsim.sim.integrate import WRENCH_MODE, fly_open_loop
from airshipsim.sim.open_loop import initial_state


def inviscid_weightless(airship, **changes):
    """No gravity or buoyancy, no viscous aerodynamics; the potential-flow (Munk) moment of the
    full virtual masses is kept: it is the kinetic part of the ideal fluid."""
    v = airship.virtual
    return airship.plant(gravity=0.0, drag_area=0.0, crossflow_area=0.0, crossflow_moment=0.0,
                         fin_lift=0.0, fin_crossflow=0.0, munk_xz=v.m_z - v.m_x, munk_xy=v.m_y - v.m_x,
                         **changes)


class _Plant:
    def __init__(self, airship, P):
        self.airship, self.P = airship, P

    def __call__(self, X, f=np.zeros(6), wind=np.zeros(3), wind_rate=np.zeros(3)):
        Xdot = np.empty(13)
        plant_derivative(self.P, X, f, wind, wind_rate, Xdot, make_workspace())
        return Xdot


def _fly_unforced(P, X0, n, dt=0.01):
    X_out = np.zeros((n + 1, 13))
    fly_open_loop(P, X0.copy(), np.zeros((n, 6)), WRENCH_MODE, np.zeros(6), np.full(6, -1e9), np.full(6, 1e9),
                  np.zeros(6), np.zeros((n + 1, 3)), dt, X_out, np.zeros((n, 6)), 100.0, 20.0, make_workspace())
    return X_out


def test_kinetic_energy_is_conserved_in_an_ideal_fluid_without_weight(airship):
    P = inviscid_weightless(airship)
    X0 = initial_state(phi=0.3, theta=-0.2, psi=1.0, ground_velocity_ned=(3.0, -1.0, 0.5),
                       omega=(0.4, -0.3, 0.25))
    X_out = _fly_unforced(P, X0, 6000)
    energy = np.array([kinetic_energy(airship.M, X[0:6]) for X in X_out])
    assert np.ptp(energy) / energy[0] < 1e-8
    assert np.ptp(X_out[:, 3:6]) > 0.1  # the body really tumbled


def test_paper_omega6_alone_does_not_conserve_energy_with_a_cg_offset(airship):
    """The rigid-body coupling correction F_c is needed: without it the ideal fluid gains or
    loses energy (the paper's block-diagonal Omega6 is exact only with the origin at the CG)."""
    X = initial_state(ground_velocity_ned=(3.0, -1.0, 0.5), omega=(0.4, -0.3, 0.25))
    for coupling, should_vanish in ((1.0, True), (0.0, False)):
        Xdot = _Plant(airship, inviscid_weightless(airship, coupling=coupling))(X)
        power = float(X[0:6] @ airship.M @ Xdot[0:6])
        assert (abs(power) < 1e-10) is should_vanish


def test_neutral_buoyancy_with_cg_below_cb_holds_position_and_levels_the_attitude(airship):
    rho = 1.2191427484803534  # ISA at 50 m
    P = airship.plant(volume=airship.mass / rho)
    X0 = initial_state(altitude=50.0, phi=math.radians(10), theta=math.radians(10))
    X_out = _fly_unforced(P, X0, 30000)
    horizontal = np.hypot(*(X_out[:, 6:8] - X0[6:8]).T).max()
    vertical = np.abs(X_out[:, 8] - X0[8]).max()
    assert horizontal < 1.0  # the swing exchanges momentum with the air, but no force pushes it away
    assert vertical < 1.5  # the slow buoyancy (heave) mode, period about 280 s
    tilt = 2 * np.arcsin(np.clip(np.hypot(X_out[:, 10], X_out[:, 11]), 0, 1))
    assert tilt[0] > math.radians(14)
    assert tilt[-3000:].max() < 0.1 * tilt[0]  # the pendulum is damped out: the attitude levels


def test_pendulum_moment_restores_and_buoyancy_has_no_moment(airship, P):
    S = np.empty((3, 3))
    for theta in (0.1, -0.1):
        q = np.array([math.cos(theta / 2), 0.0, math.sin(theta / 2), 0.0])
        earth_to_body(q, S)
        out = np.empty(6)
        gravity_wrench(P.mass, P.volume, P.cg, airship.rho_ref, S, np.array([0.0, 0.0, 9.80665]), out)
        assert np.sign(out[4]) == -np.sign(theta)
        assert out[4] == pytest.approx(-P.mass * 9.80665 * P.cg[2] * math.sin(theta), rel=1e-12)
        assert out[2] == pytest.approx(airship.weighting_mass * 9.80665 * math.cos(theta), rel=1e-9)


def _pitch_moment(P, alpha, V=5.0, q=0.0):
    x = np.array([V * math.cos(alpha), 0.0, V * math.sin(alpha), 0.0, q, 0.0])
    out = np.empty(6)
    aerodynamic_wrench(P, x, 1.2, out)
    return out


def test_munk_moment_destabilises_and_fins_stabilise(P):
    hull_only = P._replace(fin_lift=0.0, fin_crossflow=0.0, crossflow_area=0.0)  # Munk alone
    fins_only = P._replace(munk_xz=0.0, munk_xy=0.0, crossflow_area=0.0, crossflow_moment=0.0, drag_area=0.0)
    alpha = math.radians(10)
    assert _pitch_moment(hull_only, alpha)[4] > 0  # nose-up moment grows with alpha
    assert _pitch_moment(hull_only, alpha)[4] == pytest.approx(P.munk_xz * 25 * math.sin(alpha) * math.cos(alpha))
    assert _pitch_moment(fins_only, alpha)[4] < 0
    x = np.array([5.0, 5.0 * math.sin(0.1), 0.0, 0.0, 0.0, 0.0])  # positive sideslip
    yaw = {}
    for name, params in (("hull", hull_only), ("fins", fins_only)):
        out = np.empty(6)
        aerodynamic_wrench(params, x, 1.2, out)
        yaw[name] = out[5]
    assert yaw["hull"] < 0 < yaw["fins"]  # Munk turns the nose away from the wind, fins into it
    crossflow_only = P._replace(fin_lift=0.0, fin_crossflow=0.0, munk_xz=0.0, munk_xy=0.0)
    assert P.crossflow_arm < 0  # separated cross flow on the aft hull
    assert _pitch_moment(crossflow_only, math.radians(20))[4] < 0


def test_fin_and_hull_damping_oppose_the_rates(P):
    for axis in (3, 4, 5):
        for rate in (0.2, -0.2):
            x = np.array([5.0, 0, 0, 0, 0, 0])
            x[axis] = rate
            out = np.empty(6)
            aerodynamic_wrench(P, x, 1.2, out)
            assert out[axis] * rate < 0


def test_body_in_accelerating_air_follows_the_added_mass_law(airship):
    """c = 0, no gravity, no aerodynamics: a wind accelerating at w_dot drags the hull along at
    (rho V + m_A) / (m + m_A) w_dot (Froude-Krylov plus added mass)."""
    P = inviscid_weightless(airship, cg=np.zeros(3))._replace(munk_xz=0.0, munk_xy=0.0)
    M = airship.M.copy()
    M[0:3, 3:6] = M[3:6, 0:3] = 0.0
    P = P._replace(M=M, M_inv=np.linalg.inv(M))
    wind_rate = np.array([0.3, 0.0, 0.0])
    Xdot = _Plant(airship, P)(initial_state(), wind_rate=wind_rate)
    inertial = Xdot[0] + wind_rate[0]  # d/dt of the ground speed = u_a_dot + w_dot at level attitude
    rho = 1.2191427484803534
    expected = (rho * P.volume + airship.virtual.m_x) / (airship.mass + airship.virtual.m_x) * 0.3
    assert inertial == pytest.approx(expected, rel=1e-6)
    assert Xdot[4] == 0.0


def test_wind_rate_term_size_for_the_paper_turbulence(P):
    """The wind-rate term -E_g S w_dot is kept in the model.  Its size for the paper's 1 m/s
    Dryden turbulence at 100 Hz: a white pendulum torque m c_z dw/dt whose RMS follows from the
    exact discretisation, sigma_u sqrt(2 (1 - exp(-V dt / L_u))) / dt per axis."""
    from airshipsim.wind import DrydenTurbulence

    dt = 0.01
    turbulence = DrydenTurbulence.at_altitude(50.0, sigma=1.0, convection_speed=2.0)
    gusts = turbulence.sample(200000, dt, np.random.default_rng(3), mean_from_deg=0.0)
    torque = P.mass * P.cg[2] * np.diff(gusts[:, 0]) / dt  # along-wind gust, wind from the North
    a = math.exp(-turbulence.speed * dt / turbulence.L[0])
    expected = P.mass * P.cg[2] * math.sqrt(2 * (1 - a)) / dt
    assert np.sqrt(np.mean(torque**2)) == pytest.approx(expected, rel=0.02)
    assert 30.0 < expected < 80.0  # N m: comparable to the My limit of 90 N m, but zero-mean
