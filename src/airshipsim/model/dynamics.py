"""The plant's right-hand side: eq. ``dinamica:airship:reformulada`` and the kinematics.

Full state ``X = [x; eta]`` (13,): ``x = [u_a, v_a, w_a, p, q, r]`` (air velocity in body axes,
m/s, and body rates, rad/s) and ``eta = [N, E, D, q0, q1, q2, q3]`` (m, unit quaternion).

    M x_dot = -Omega6 M x + E_g S (g - a_w) - M [S w_dot_f; 0] + F_a1(x) + F_c(x) + f
    p_dot   = S^T v_a + v_w,        q_dot = 1/2 Q(q) [0; omega]

The wind ``v_w`` met along the path changes at ``w_dot = a_w + w_dot_f`` in two ways
(docs/model.md, "gust forms"):

* ``a_w``, an *air mass accelerating as a whole* (a wind defined as a function of time alone,
  such as a wind shift): the air parcels accelerate, so the pressure gradient pushes the hull
  (Froude-Krylov, ``rho V a_w``) and the virtual masses are dragged along; in air velocity this
  leaves ``-E_g S a_w`` (a neutrally buoyant hull moves with the air);
* ``w_dot_f``, a *frozen field* the airship flies through (Dryden gusts, Taylor's hypothesis):
  the parcels do not accelerate, there is no pressure-gradient push, and the ground momentum of
  hull and virtual masses is kept: ``-M [S w_dot_f; 0]`` (a step in such a wind changes ``v_a``,
  not the ground velocity).

Air density ``rho(h)`` (ISA) is evaluated at the current altitude for buoyancy and
aerodynamics; ``M`` (virtual masses) is frozen at the reference altitude (modeling.tex: "M is
assumed constant or slowly varying with altitude").
"""

from typing import NamedTuple

import numpy as np

from airshipsim.jit import block, kernel
from airshipsim.model.aerodynamics import aerodynamic_wrench
from airshipsim.model.atmosphere import isa_density
from airshipsim.model.frames import earth_to_body, quaternion_rate
from airshipsim.model.kinodynamics import coupling_correction, gravity_wrench, mat6_vec, omega6_M_x, position_rate
from airshipsim.model.state import DOWN, N_STATE, POSITION, QUATERNION, RATES, VELOCITY


class Workspace(NamedTuple):
    """Scratch arrays of the compiled step, allocated once per simulation."""

    S: np.ndarray  # (3, 3) earth-to-body rotation
    wind: np.ndarray  # (3,) wind at the stage time, NED
    wind_rate: np.ndarray  # (3,) rate of the wind met along the path over the step, NED
    air_mass_rate: np.ndarray  # (3,) acceleration a_w of the air mass as a whole, NED (part of wind_rate)
    k1: np.ndarray  # (13,) RK4 stages
    k2: np.ndarray
    k3: np.ndarray
    k4: np.ndarray
    X_stage: np.ndarray  # (13,)
    B: np.ndarray  # (6, 10) actuator effectiveness
    nu: np.ndarray  # (10,) virtual actuator inputs
    f_stage: np.ndarray  # (6,) wrench at a stage
    anchor: np.ndarray  # (2,) altitude (m) and pressure (Pa) of the stages' densities (atmosphere.isa_density_anchored)


def make_workspace() -> Workspace:
    return Workspace(np.zeros((3, 3)), np.zeros(3), np.zeros(3), np.zeros(3),
                     np.zeros(N_STATE), np.zeros(N_STATE), np.zeros(N_STATE), np.zeros(N_STATE),
                     np.zeros(N_STATE), np.zeros((6, 10)), np.zeros(10), np.zeros(6), np.full(2, np.nan))


@block
def air_density(P, X):
    """ISA density (kg/m^3) at the altitude ``-D`` of state ``X``."""
    return isa_density(-X[DOWN], P.temperature_offset)


@block
def plant_derivative(P, X, f, wind_ned, wind_rate_ned, air_mass_rate_ned, Xdot, W):
    """``Xdot`` (13,) of the state ``X`` under the control wrench ``f`` (6,), in the wind
    ``wind_ned`` (m/s) met at the rate ``wind_rate_ned`` (m/s^2), of which ``air_mass_rate_ned``
    is the acceleration of the air mass as a whole and the rest a frozen field (NED)."""
    derivative_at_density(P, X, air_density(P, X), f, wind_ned, wind_rate_ned, air_mass_rate_ned, Xdot, W)


@block
def derivative_at_density(P, X, rho, f, wind_ned, wind_rate_ned, air_mass_rate_ned, Xdot, W):
    """``plant_derivative`` at the air density ``rho = air_density(P, X)`` (kg/m^3) already known.

    The right-hand side's terms are summed as numbers, in the order written above, and only
    ``M^-1`` of their sum is stored (``omega6_M_x`` says why)."""
    x = X[VELOCITY]
    q = X[QUATERNION]
    S = W.S
    earth_to_body(q, S)
    g_eff = (-air_mass_rate_ned[0], -air_mass_rate_ned[1], P.gravity - air_mass_rate_ned[2])
    terms = (omega6_M_x(P.M, x), gravity_wrench(P.mass, P.volume, P.cg, rho, S, g_eff),
             frozen_field_wrench(P.M, S, wind_rate_ned, air_mass_rate_ned), aerodynamic_wrench(P, x, rho),
             coupling_correction(P, x, rho))
    t0, t1, t2, t3, t4, t5 = _right_hand_side(f, *terms)
    for i in range(6):
        Xdot[i] = mat6_vec(P.M_inv, t0, t1, t2, t3, t4, t5, i)
    position_rate(S, x, wind_ned, Xdot[POSITION])
    quaternion_rate(q, X[RATES], Xdot[QUATERNION])


@kernel
def _right_hand_side(f, coriolis, gravity, frozen, aerodynamic, coupling):
    """``f - Omega6 M x + E_g S (g - a_w) - M [S w_dot_f; 0] + F_a1 + F_c`` (a 6-tuple) of the
    control wrench ``f`` (6,) and the terms (6-tuples), added one after another in this order."""
    c, g, w, a, k = coriolis, gravity, frozen, aerodynamic, coupling
    return (((((f[0] - c[0]) + g[0]) + w[0]) + a[0]) + k[0], ((((f[1] - c[1]) + g[1]) + w[1]) + a[1]) + k[1],
            ((((f[2] - c[2]) + g[2]) + w[2]) + a[2]) + k[2], ((((f[3] - c[3]) + g[3]) + w[3]) + a[3]) + k[3],
            ((((f[4] - c[4]) + g[4]) + w[4]) + a[4]) + k[4], ((((f[5] - c[5]) + g[5]) + w[5]) + a[5]) + k[5])


@kernel
def frozen_field_wrench(M, S, wind_rate_ned, air_mass_rate_ned):
    """``-M [S w_dot_f; 0]`` (a 6-tuple), ``w_dot_f = w_dot - a_w``: flying through a frozen wind
    field changes the air velocity, not the ground momentum of hull and virtual masses."""
    d0 = wind_rate_ned[0] - air_mass_rate_ned[0]
    d1 = wind_rate_ned[1] - air_mass_rate_ned[1]
    d2 = wind_rate_ned[2] - air_mass_rate_ned[2]
    b0 = S[0, 0] * d0 + S[0, 1] * d1 + S[0, 2] * d2
    b1 = S[1, 0] * d0 + S[1, 1] * d1 + S[1, 2] * d2
    b2 = S[2, 0] * d0 + S[2, 1] * d1 + S[2, 2] * d2
    return (-(M[0, 0] * b0 + M[0, 1] * b1 + M[0, 2] * b2), -(M[1, 0] * b0 + M[1, 1] * b1 + M[1, 2] * b2),
            -(M[2, 0] * b0 + M[2, 1] * b1 + M[2, 2] * b2), -(M[3, 0] * b0 + M[3, 1] * b1 + M[3, 2] * b2),
            -(M[4, 0] * b0 + M[4, 1] * b1 + M[4, 2] * b2), -(M[5, 0] * b0 + M[5, 1] * b1 + M[5, 2] * b2))
