"""Aerodynamic wrench ``F_a1(v_a, omega)`` of hull and fins, and the tail-surface terms of ``f``.

The coefficient form of physics.md section 1.4(a) (Jones & DeLaurier lineage), with
``qbar = 1/2 rho V_t^2`` and the body air velocity ``v_a = V_t [cos a cos b, sin b, sin a cos b]``:

* hull axial drag ``X = qbar V^(2/3) CX1 cos a |cos a| cos^2 b`` with ``CX1 = -C_DV``
  (Hoerner, computed by ``airshipsim.model.airship``), written ``-1/2 rho C_DV V^(2/3) u|u|``;
* the hull's potential (inviscid) flow, after Jones & DeLaurier (1983) in slender-body form
  (Munk): ahead of the separation station ``xi_0`` the flow is potential and each section
  carries ``rho u w (k2 - k1) dA/dxi`` of normal force, aft of it the flow has separated.
  Integrated (equivalent ellipsoid, ``eta_k`` the hull efficiency):
  normal force ``Z = -eta_k (k2 - k1) rho A(xi_0) |u| w`` (the CZ1 term, a lift slope at
  ``alpha = 0``) and moment ``M = eta_k (k2 - k1) rho [xi_0 A(xi_0) + V_f(xi_0)] u w`` (the CM1
  term, destabilising), ``V_f`` the volume ahead of ``xi_0``; ``Y, N`` alike with ``v``.  With
  ``xi_0`` at the tail this is exactly Munk's moment ``(m_z' - m_x') u w`` and no force; the
  force takes ``|u|`` so that reversed flow (``u < 0``, the afterbody leading) mirrors it.
  ``Omega6`` of the paper does not produce these terms: they are counted here, once;
* hull cross-flow force ``Z = -1/2 rho C_dc J1 w sqrt(v^2 + w^2)`` (the CZ3 term), ``J1`` the
  plan area aft of the same ``xi_0``, acting at ``x_c = J2 / J1`` (the CM3 term: nose-down for
  ``alpha > 0``);
* hull rotational damping ``M = -1/2 rho C_dc J3 q|q|``, ``J3 = int 2r |xi|^3 dxi``;
* four fins in a '+' layout, each at its centre of pressure ``r_f`` with normal ``n_f``, seen
  with the local air velocity ``v_f = v_a + omega x r_f``: lift ``-1/2 rho S CL_a eta_f |u_f| (n.v_f)``
  plus cross-flow drag ``-1/2 rho S C_Df (n.v_f)|n.v_f|``, along ``n_f``.  This is the fin lift
  (CZ2/CM2) and the fin rate damping in one expression; ``|u_f|`` keeps the fin force opposed to
  the normal flow when the flow is reversed.  A centre of pressure holds the Kirchhoff couple
  of the fin's added mass, as in thin-aerofoil theory, where the lift at the quarter chord is a
  force at the plate's centre plus the plate's Munk couple: the inertial terms add that couple
  less this share (``coupling_correction``), so that it is
  counted once and the ideal fluid (``F_a1`` off) conserves energy.

All coefficients multiply the density ``rho`` of the flight altitude.
The tail-surface deflections give ``1/2 rho u_f |u_f| S CL_delta eta_f delta`` along the fin's
control direction; they belong to the control input ``f`` (modeling.tex), not to ``F_a1``.
"""

import math

from airshipsim.jit import block, kernel
from airshipsim.model.airship import ELEVATOR


@kernel
def air_data(x):
    """Airspeed ``V_t`` (m/s), angle of attack ``alpha`` and sideslip ``beta`` (rad) of ``x``."""
    u, v, w = x[0], x[1], x[2]
    V_t = math.sqrt(u * u + v * v + w * w)
    alpha = math.atan2(w, u)
    beta = math.asin(v / V_t) if V_t > 0.0 else 0.0
    return V_t, alpha, beta


@kernel
def _add_moment(r, F0, F1, F2, out):
    """Add force ``F`` at ``r`` to the wrench ``out`` (force and moment ``r x F``)."""
    out[0] += F0
    out[1] += F1
    out[2] += F2
    out[3] += r[1] * F2 - r[2] * F1
    out[4] += r[2] * F0 - r[0] * F2
    out[5] += r[0] * F1 - r[1] * F0


@kernel
def _fin_velocity(x, r):
    """Local air velocity ``v_a + omega x r`` at body point ``r``."""
    return (x[0] + x[4] * r[2] - x[5] * r[1],
            x[1] + x[5] * r[0] - x[3] * r[2],
            x[2] + x[3] * r[1] - x[4] * r[0])


@block
def aerodynamic_wrench(P, x, rho):
    """``F_a1(v_a, omega)`` (N, N m; a 6-tuple) at air density ``rho`` (kg/m^3)."""
    u, v, w, q, r = x[0], x[1], x[2], x[4], x[5]  # roll damping comes from the fins alone
    half_rho = 0.5 * rho
    cross_speed = math.sqrt(v * v + w * w)
    Y = -half_rho * P.crossflow_area * v * cross_speed
    Z = -half_rho * P.crossflow_area * w * cross_speed
    potential = rho * P.potential_area * abs(u)
    munk = rho * P.potential_volume * u
    X_a = -half_rho * P.drag_area * u * abs(u)
    Y_a = Y - potential * v
    Z_a = Z - potential * w
    L_a = 0.0
    M_a = munk * w - P.crossflow_arm * Z - half_rho * P.crossflow_moment * q * abs(q)
    N_a = -munk * v + P.crossflow_arm * Y - half_rho * P.crossflow_moment * r * abs(r)
    for i in range(4):  # each fin's force at its centre of pressure rf, and its moment rf x F
        rf = P.fin_position[i]
        n = P.fin_normal[i]
        uf, vf, wf = _fin_velocity(x, rf)
        vn = n[0] * uf + n[1] * vf + n[2] * wf
        force = -half_rho * (P.fin_lift * abs(uf) * vn + P.fin_crossflow * vn * abs(vn))
        F0, F1, F2 = force * n[0], force * n[1], force * n[2]
        X_a += F0
        Y_a += F1
        Z_a += F2
        L_a += rf[1] * F2 - rf[2] * F1
        M_a += rf[2] * F0 - rf[0] * F2
        N_a += rf[0] * F1 - rf[1] * F0
    return X_a, Y_a, Z_a, L_a, M_a, N_a


@block
def surface_effectiveness(P, x, rho, out):
    """Wrench per radian of ``delta_e`` (column 0) and ``delta_r`` (column 1), (6, 2)."""
    out[:, :] = 0.0
    for i in range(4):
        rf = P.fin_position[i]
        uf = x[0] + x[4] * rf[2] - x[5] * rf[1]
        k = 0.5 * rho * uf * abs(uf) * P.fin_control
        d = P.fin_control_direction[i]
        col = 0 if P.fin_surface[i] == ELEVATOR else 1
        _add_moment(rf, k * d[0], k * d[1], k * d[2], out[:, col])
