"""Physics oracles of the plant: energy, buoyancy, signs of the aerodynamic moments, wind."""

import math

import numpy as np
import pytest

from airshipsim.model.aerodynamics import aerodynamic_wrench
from airshipsim.model.atmosphere import isa_density
from airshipsim.model.dynamics import make_workspace, plant_derivative
from airshipsim.model.frames import earth_to_body
from airshipsim.model.inputs import WRENCH_MODE
from airshipsim.model.kinodynamics import coupling_correction, gravity_wrench, kinetic_energy
from airshipsim.sim.integrate import fly_open_loop
from airshipsim.sim.open_loop import initial_state


def inviscid_weightless(airship, fins=True, **changes):
    """No gravity or buoyancy and no aerodynamics (``F_a1`` off): the airship, its virtual masses
    and (``fins``) the fins' added mass in an ideal fluid.  The potential-flow (Munk) moment of the
    whole hull, ``(m_z' - m_x') u w`` at the reference density, is kept: it is the hull's share of
    the ideal fluid's kinetics, which ``F_a1`` holds."""
    v = airship.virtual
    M = airship.M if fins else airship.M - airship.M_fins
    fin_added_mass = airship.params.fin_added_mass if fins else 0.0
    return airship.plant(gravity=0.0, drag_area=0.0, crossflow_area=0.0, crossflow_moment=0.0,
                         fin_lift=0.0, fin_crossflow=0.0, fin_added_volume=0.0, fin_added_mass=fin_added_mass,
                         potential_area=0.0, potential_volume=(v.m_z - v.m_x) / airship.rho_ref, M=M,
                         M_inv=np.linalg.inv(M), **changes)


NO_WRENCH, STILL_AIR = np.zeros(6), np.zeros(3)  # read-only defaults


class _Plant:
    def __init__(self, airship, P):
        self.airship, self.P = airship, P

    def __call__(self, X, f=NO_WRENCH, wind=STILL_AIR, wind_rate=STILL_AIR, air_mass_rate=STILL_AIR):
        Xdot = np.empty(13)
        plant_derivative(self.P, X, f, wind, wind_rate, air_mass_rate, Xdot, make_workspace())
        return Xdot


def _fly_unforced(P, X0, n, dt=0.01):
    X_out = np.zeros((n + 1, 13))
    fly_open_loop(P, X0.copy(), np.zeros((n, 6)), WRENCH_MODE, np.zeros(6), np.full(6, -1e9), np.full(6, 1e9),
                  np.zeros(6), np.zeros(6, dtype=np.int64), np.full(6, np.inf), np.zeros((n + 1, 6)), dt, X_out,
                  np.zeros((n, 6)), 100.0, 20.0, make_workspace())
    return X_out


def _munk_density_work(airship, P, X_out, dt):
    """Work (J) of the one term of the ideal fluid that is not conservative here: the hull's Munk
    moment follows the flight density while ``M`` stays at the reference one (the paper's
    constant ``M``), ``(rho(h) - rho_ref) V_m u (w q - v r)``, by the trapezoidal rule."""
    rho = np.array([isa_density(-D, 0.0) for D in X_out[:, 8]])
    u, v, w, q, r = X_out[:, 0], X_out[:, 1], X_out[:, 2], X_out[:, 4], X_out[:, 5]
    power = (rho - airship.rho_ref) * P.potential_volume * u * (w * q - v * r)
    return np.concatenate([[0.0], np.cumsum(0.5 * dt * (power[1:] + power[:-1]))])


def _tumble(airship, P, seconds=60.0, dt=0.01):
    X0 = initial_state(phi=0.3, theta=-0.2, psi=1.0, ground_velocity_ned=(3.0, -1.0, 0.5),
                       omega=(0.4, -0.3, 0.25))
    X_out = _fly_unforced(P, X0, int(round(seconds / dt)), dt)
    energy = np.array([kinetic_energy(P.M, X[0:6]) for X in X_out])
    return X_out, energy - energy[0] - _munk_density_work(airship, P, X_out, dt), energy[0]


def test_the_whole_airship_conserves_energy_in_an_ideal_fluid_fins_included(airship):
    """Kirchhoff: with gravity and F_a1 off, ``1/2 x^T M x`` of the airship, its virtual masses
    and the fins' added mass changes only by the work of the Munk moment's density excess, to
    1e-6 of itself over 60 s of tumbling."""
    P = inviscid_weightless(airship)
    X_out, drift, energy = _tumble(airship, P)
    assert np.abs(drift).max() / energy < 1e-6
    assert np.ptp(X_out[:, 3:6]) > 0.1  # the body really tumbled
    assert np.abs(X_out[:, 1] * X_out[:, 4]).max() > 0.1  # the fins' heave-pitch and sway-yaw terms took part


def test_the_fins_added_mass_without_its_kirchhoff_couple_drifts(airship):
    """The oracle can fail: ``M_fins`` in M without the couple ``-v_a x P_f`` gains or loses percents."""
    P = inviscid_weightless(airship)._replace(fin_added_mass=0.0)
    _, drift, energy = _tumble(airship, P, seconds=30.0)
    assert np.abs(drift).max() / energy > 0.01


def test_the_fins_couple_is_counted_once_the_lift_holding_it_at_the_reference_density(airship):
    """The lift at the centre of pressure holds the couple of the fin's added mass: at the reference
    density ``F_c`` adds nothing of the fins in any motion (its moment is the rigid-body term
    alone); with ``F_a1`` off it is the whole couple, ``2 m_f u w`` nose-up at ``alpha > 0``; at
    another density the difference in proportion."""
    P, rho = airship.params, airship.rho_ref
    rigid = P._replace(fin_added_mass=0.0, fin_added_volume=0.0)
    rng = np.random.default_rng(3)
    for x in rng.normal(0.0, [4.0, 1.0, 1.0, 0.3, 0.3, 0.3], (20, 6)):
        np.testing.assert_allclose(coupling_correction(P, x, rho), coupling_correction(rigid, x, rho),
                                   rtol=0, atol=1e-12)
    x = np.array([5.0, 0.0, 0.4, 0.0, 0.0, 0.0])
    alone = coupling_correction(P._replace(mass=0.0, fin_added_volume=0.0), x, rho)
    assert alone[4] == pytest.approx(2 * P.fin_added_mass * 5.0 * 0.4, rel=1e-12) and alone[4] > 0
    thinner = coupling_correction(P._replace(mass=0.0), x, 0.9 * rho)
    assert thinner[4] == pytest.approx(0.1 * alone[4], rel=1e-9)


def test_paper_omega6_alone_does_not_conserve_energy_with_a_cg_offset(airship):
    """The rigid-body coupling correction F_c is needed: without it the ideal fluid gains or
    loses energy (the paper's block-diagonal Omega6 is exact only with the origin at the CG)."""
    X = initial_state(ground_velocity_ned=(3.0, -1.0, 0.5), omega=(0.4, -0.3, 0.25))
    for coupling, should_vanish in ((1.0, True), (0.0, False)):
        P = inviscid_weightless(airship, coupling=coupling)
        Xdot = _Plant(airship, P)(X)
        power = float(X[0:6] @ P.M @ Xdot[0:6])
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
        out = gravity_wrench(P.mass, P.volume, P.cg, airship.rho_ref, S, (0.0, 0.0, 9.80665))
        assert np.sign(out[4]) == -np.sign(theta)
        assert out[4] == pytest.approx(-P.mass * 9.80665 * P.cg[2] * math.sin(theta), rel=1e-12)
        assert out[2] == pytest.approx(airship.weighting_mass * 9.80665 * math.cos(theta), rel=1e-9)


def _pitch_moment(P, alpha, V=5.0, q=0.0):
    x = np.array([V * math.cos(alpha), 0.0, V * math.sin(alpha), 0.0, q, 0.0])
    out = aerodynamic_wrench(P, x, 1.2)
    return out


def test_munk_moment_destabilises_and_fins_stabilise(P):
    hull_only = P._replace(fin_lift=0.0, fin_crossflow=0.0, crossflow_area=0.0)  # potential flow alone
    fins_only = P._replace(potential_area=0.0, potential_volume=0.0, crossflow_area=0.0, crossflow_moment=0.0,
                           drag_area=0.0)
    alpha = math.radians(10)
    assert _pitch_moment(hull_only, alpha)[4] > 0  # nose-up moment grows with alpha
    assert _pitch_moment(hull_only, alpha)[4] == pytest.approx(
        1.2 * P.potential_volume * 25 * math.sin(alpha) * math.cos(alpha))
    assert _pitch_moment(fins_only, alpha)[4] < 0
    x = np.array([5.0, 5.0 * math.sin(0.1), 0.0, 0.0, 0.0, 0.0])  # positive sideslip
    yaw = {}
    for name, params in (("hull", hull_only), ("fins", fins_only)):
        out = aerodynamic_wrench(params, x, 1.2)
        yaw[name] = out[5]
    assert yaw["hull"] < 0 < yaw["fins"]  # Munk turns the nose away from the wind, fins into it
    crossflow_only = P._replace(fin_lift=0.0, fin_crossflow=0.0, potential_area=0.0, potential_volume=0.0)
    assert P.crossflow_arm < 0  # separated cross flow on the aft hull
    assert _pitch_moment(crossflow_only, math.radians(20))[4] < 0


def test_hull_potential_flow_is_munk_for_the_whole_hull_and_lifts_ahead_of_separation(airship):
    """Slender-body theory: with the separation station at the tail the potential flow gives no
    force and exactly Munk's moment (k2 - k1) rho V u w; ahead of separation it gives a normal force
    -(k2 - k1) eta_k rho A(xi_0) |u| w, a lift slope at alpha = 0 that cross flow (sin^2) lacks."""
    from airshipsim.io.errors import read_toml
    from airshipsim.model.airship import _derive, ellipsoid_section, ellipsoid_volume_ahead
    from airshipsim.model.schema import AirshipFile

    a, b = airship.semi_axes
    assert ellipsoid_volume_ahead(a, b, -a) == pytest.approx(airship.volume, rel=1e-12)
    assert ellipsoid_section(a, b, 0.0) == pytest.approx(math.pi * b * b)
    data = read_toml(airship.source)
    data["aerodynamics"]["separation_station"]["value"] = -a * (1 - 1e-12)
    data["aerodynamics"]["munk_efficiency"]["value"] = 1.0
    whole = _derive(AirshipFile.model_validate(data), "test").params
    v = airship.virtual
    assert airship.rho_ref * whole.potential_volume == pytest.approx(v.m_z - v.m_x, rel=1e-9)
    assert whole.potential_area == pytest.approx(0.0, abs=1e-9)
    P = airship.params
    for sign in (1.0, -1.0):  # reversed flow: the force keeps its sense, the moment stays destabilising
        x = np.array([sign * 5.0 * math.cos(0.03), 0.0, 5.0 * math.sin(0.03), 0.0, 0.0, 0.0])
        out = aerodynamic_wrench(P._replace(fin_lift=0.0, fin_crossflow=0.0), x, 1.2)
        assert out[2] < 0 and sign * out[4] > 0
        lift_slope = -out[2] / (0.5 * 1.2 * 25.0 * airship.volume ** (2 / 3)) / 0.03
        assert 0.2 < lift_slope < 0.5  # per rad, on V^(2/3); ZLT-NT's hull: about 0.31 at 2 deg


def test_hull_normal_force_is_within_a_factor_two_of_zlt_nt():
    """physics.md 8: ZLT-NT's hull C_Z = -0.011 / -0.033 / -0.088 at alpha = 2 / 5 / 10 deg
    (on qbar V^(2/3)); the hull alone here, at 20 m/s, lies within a factor of 2 at each angle."""
    from airshipsim.model.airship import load_airship
    from airshipsim.model.coefficients import static_coefficients

    table = static_coefficients(load_airship(), airspeed=20.0, alphas_deg=[2.0, 5.0, 10.0], betas_deg=[0.0])
    hull = [row for row in table if row["part"] == "hull"]
    for row, zlt in zip(hull, (-0.011, -0.033, -0.088)):
        assert 0.5 < row["CZ"] / zlt < 2.0


def test_fin_and_hull_damping_oppose_the_rates(P):
    for axis in (3, 4, 5):
        for rate in (0.2, -0.2):
            x = np.array([5.0, 0, 0, 0, 0, 0])
            x[axis] = rate
            out = aerodynamic_wrench(P, x, 1.2)
            assert out[axis] * rate < 0


def _no_aerodynamics_no_cg(airship):
    """c = 0, no gravity, no aerodynamics: only inertia, added mass and the wind terms remain."""
    P = inviscid_weightless(airship, fins=False, cg=np.zeros(3))._replace(potential_volume=0.0)
    M = P.M.copy()
    M[0:3, 3:6] = M[3:6, 0:3] = 0.0
    return P._replace(M=M, M_inv=np.linalg.inv(M))


def test_body_in_accelerating_air_follows_the_added_mass_law(airship):
    """Air-mass form: a wind accelerating as a whole at a_w drags the hull along at
    (rho V + m_A) / (m + m_A) a_w (Froude-Krylov plus added mass)."""
    P = _no_aerodynamics_no_cg(airship)
    rate = np.array([0.3, 0.0, 0.0])
    Xdot = _Plant(airship, P)(initial_state(), wind_rate=rate, air_mass_rate=rate)
    inertial = Xdot[0] + rate[0]  # d/dt of the ground speed = u_a_dot + w_dot at level attitude
    rho = 1.2191427484803534
    expected = (rho * P.volume + airship.virtual.m_x) / (airship.mass + airship.virtual.m_x) * 0.3
    assert inertial == pytest.approx(expected, rel=1e-6)
    assert Xdot[4] == 0.0


def test_neutrally_buoyant_body_moves_with_a_uniformly_accelerating_air_mass(airship):
    """Air-mass form with m_w = 0: the hull keeps its air velocity (it moves with the air) while
    the wind ramps from 0 to 3 m/s in 10 s."""
    from airshipsim.sim.open_loop import fly

    rho = 1.2191427484803534
    P = _no_aerodynamics_no_cg(airship)._replace(gravity=9.80665)
    ship = _Airship(airship, P._replace(volume=airship.mass / rho))
    t = 0.01 * np.arange(1001)
    wind = np.column_stack([np.minimum(t, 10.0) * 0.3, np.zeros_like(t), np.zeros_like(t)])
    air = fly(initial_state(), np.zeros((1000, 6)), airship=ship, wind_ned=wind, lag=False, saturate=False,
              gust_form="air-mass")
    assert np.abs(air.X[:, 0:3]).max() < 1e-9
    frozen = fly(initial_state(), np.zeros((1000, 6)), airship=ship, wind_ned=wind, lag=False, saturate=False)
    assert frozen.X[-1, 0] == pytest.approx(-3.0, rel=1e-9)  # a frozen field: the air overtakes the hull


def test_crossing_a_frozen_wind_step_keeps_the_ground_momentum(airship):
    """Frozen form: crossing a 2 m/s step of wind (over one 0.01 s step) with everything else off
    leaves the ground velocity unchanged and moves the air velocity by the step; with the
    aerodynamic forces on, the ground momentum changes only by their impulse."""
    from airshipsim.sim.open_loop import fly

    P = _no_aerodynamics_no_cg(airship)
    ship = _Airship(airship, P)
    wind = np.zeros((51, 3))
    wind[26:, 1] = 2.0  # East wind appears between steps 25 and 26
    X0 = initial_state(ground_velocity_ned=(4.0, 0.0, 0.0))
    flight = fly(X0, np.zeros((50, 6)), airship=ship, wind_ned=wind, lag=False, saturate=False)
    ground = flight.X[:, 0:3] + wind  # level attitude, heading North: S = I
    assert np.abs(ground - ground[0]).max() < 1e-12
    assert flight.X[-1, 1] == pytest.approx(-2.0, abs=1e-12)
    real = _Airship(airship, airship.plant())
    flight = fly(X0, np.zeros((50, 6)), airship=real, wind_ned=wind, lag=False, saturate=False)
    momentum = np.array([airship.M[0:3, 0:3] @ (X[0:3] + w) for X, w in zip(flight.X, wind)])
    jump = momentum[26] - momentum[25]
    assert np.linalg.norm(jump) < 0.05 * airship.M[1, 1] * 2.0  # no jump: only the aerodynamic impulse


class _Airship:
    """An airship whose plant parameters are replaced (for the open-loop front door)."""

    def __init__(self, airship, P):
        self._airship, self._P = airship, P

    def plant(self):
        return self._P

