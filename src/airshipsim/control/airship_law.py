"""The airship law of Table 2, compiled: eq. ``imple:13`` with the unified gains.

    f = M T^+ [ a - D Omega7 C x ] - M K x - E_g S g - F_a1 - F_c
    a = eta_d_ddot - K1 z1_dot - Lambda1 z1 - C z1_dot - Lambda2 sigma - phi(sigma)

with ``z1 = eta - eta_d`` (7), ``z1_dot = T x + B v_w_hat - eta_d_dot`` (the estimated wind where
the paper uses it), ``z2 = z1_dot + K1 z1`` and ``sigma = C z1 + z2``.  For ``bs``/``bsmc`` (``C = 0``)
this is exactly Table 2: ``a = eta_d_ddot - (Lambda1 + Lambda2 K1) z1 - (K1 + Lambda2) z1_dot - phi``;
``smc`` has ``Lambda1 = 0``.  The paper omits ``eta_d_ddot`` (zero for positioning and constant
velocity); ``reference_acceleration = 0`` drops it to reproduce the paper literally.  The
quaternion error takes the sign of ``q_d`` nearest ``q``.  ``T^+`` is applied in closed form
(``airshipsim.model.kinodynamics.T_pinv_times``, the product with ``T_pinv``); every model term is the plant's own function.
"""

from typing import NamedTuple

import numpy as np

from airshipsim.control.framework import unified_acceleration
from airshipsim.jit import block
from airshipsim.model.aerodynamics import aerodynamic_wrench
from airshipsim.model.frames import earth_to_body, quaternion_rate
from airshipsim.model.kinodynamics import (
    D_Omega7_C_x,
    T_pinv_times,
    coupling_correction,
    gravity_wrench,
    mat6_vec,
    omega6_M_x,
    position_rate,
)


class LawWork(NamedTuple):
    """Scratch arrays of the law, allocated once per simulation."""

    S: np.ndarray  # (3, 3)
    a: np.ndarray  # (7,)
    d: np.ndarray  # (7,) D Omega7 C x
    six: np.ndarray  # (6,)
    anchor: np.ndarray  # (2,) altitude (m) and pressure (Pa) of the law's densities (atmosphere.isa_density_anchored)


def make_law_work() -> LawWork:
    return LawWork(np.zeros((3, 3)), np.zeros(7), np.zeros(7), np.zeros(6), np.full(2, np.nan))


@block
def tracking_errors(G, x, eta, wind, eta_d, eta_d_dot, S, z1, z1_dot, z2, sigma):
    """``z1, z1_dot, z2, sigma`` (7 each) of eq. ``imple:1``-``imple:4``; returns the sign given
    to ``q_d`` (the one nearest ``q``)."""
    q = eta[3:7]
    s = 1.0 if q[0] * eta_d[3] + q[1] * eta_d[4] + q[2] * eta_d[5] + q[3] * eta_d[6] >= 0.0 else -1.0
    position_rate(S, x, wind, z1_dot[0:3])  # eta_dot = T x + B v_w
    quaternion_rate(q, x[3:6], z1_dot[3:7])
    for i in range(7):
        sign = s if i >= 3 else 1.0
        z1[i] = eta[i] - sign * eta_d[i]
        z1_dot[i] -= sign * eta_d_dot[i]
    for i in range(7):
        z2[i] = z1_dot[i] + G.K1[i] * z1[i]
        sigma[i] = G.C[i] * z1[i] + z2[i]
    return s


@block
def airship_law(P, G, x, eta, wind, eta_d, eta_d_dot, eta_d_ddot, rho, f, z1, z1_dot, z2, sigma, law_work):
    """Control wrench ``f`` (6,) of Table 2 for the (estimated) state ``x, eta`` and wind."""
    S = law_work.S
    earth_to_body(eta[3:7], S)
    s = tracking_errors(G, x, eta, wind, eta_d, eta_d_dot, S, z1, z1_dot, z2, sigma)
    a, d = law_work.a, law_work.d
    for i in range(7):
        d[i] = eta_d_ddot[i] * (s if i >= 3 else 1.0)  # d holds the signed reference first
    unified_acceleration(G, z1, z1_dot, sigma, d, a)
    D_Omega7_C_x(eta[3:7], S, x, d)
    for i in range(7):
        a[i] -= d[i]
    xdot = law_work.six
    T_pinv_times(eta[3:7], S, a, xdot)
    x0, x1, x2, x3, x4, x5 = xdot[0], xdot[1], xdot[2], xdot[3], xdot[4], xdot[5]
    c = omega6_M_x(P.M, x)  # f = M x_dot_cmd + Omega6 M x - E_g S g - F_a1 - F_c
    g = gravity_wrench(P.mass, P.volume, P.cg, rho, S, (0.0, 0.0, P.gravity))
    w = aerodynamic_wrench(P, x, rho)
    k = coupling_correction(P, x, rho)
    for i in range(6):
        f[i] = (((mat6_vec(P.M, x0, x1, x2, x3, x4, x5, i) + c[i]) - g[i]) - w[i]) - k[i]
