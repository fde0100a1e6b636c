"""The kino-dynamic matrices of eq. ``final:aceleracao`` and the terms of
eq. ``dinamica:airship:reformulada``: ``M x_dot = -Omega6 M x + E_g S g + F_a1 + f``.

State ``x = [v_a; omega]`` (air velocity and body rates, body axes), pose
``eta = [p; q]`` (NED position, unit quaternion).  The controller's feed-forward calls these
very functions, so plant and model-based control share one definition of each matrix.

Conventions and choices (docs/model.md):

* ``Omega6 = diag(Omega3, Omega3)`` with ``Omega3 = omega x`` (the paper's definition).  The
  hull's potential-flow (Munk) moment is therefore not produced here; it lives in ``F_a1``.
* With the origin at the centre of volume and the CG offset by ``c``, the paper's block-diagonal
  ``Omega6`` misses the rigid-body term ``m v_a x (c x omega)`` of the exact Newton-Euler
  equations, and the Kirchhoff couple of the fins' added mass; ``coupling_correction`` adds
  them (``PlantParams.coupling = 1``) or leaves them out (``coupling = 0``, the paper literally).
* An air mass accelerating as a whole at ``a_w`` adds ``-E_g S a_w``: the plant uses ``E_g S (g - a_w)``;
  a frozen gust field adds ``-M [S w_dot; 0]`` instead (``airshipsim.model.dynamics``).
"""

import numpy as np

from airshipsim.jit import block, kernel
from airshipsim.model.frames import omega4, quaternion_matrix


@kernel
def mat6_vec(M, x0, x1, x2, x3, x4, x5, i):
    """Row ``i`` of ``M x`` for a 6-vector given by its components (kept in registers)."""
    return M[i, 0] * x0 + M[i, 1] * x1 + M[i, 2] * x2 + M[i, 3] * x3 + M[i, 4] * x4 + M[i, 5] * x5


@block
def omega6_M_x(M, x):
    """``Omega6 M x`` (a 6-tuple) with ``Omega6 = diag(omega x, omega x)`` (eq. ``dinamica:airship:reformulada``).

    The wrench terms of the plant and the law are returned as numbers, not written into arrays:
    an array written between the loads of ``M`` could alias it, so LLVM would load ``M`` again
    after every store (the open-loop plant runs 3 to 7 % faster this way, the same results bit for
    bit: ``benchmarks/bench_ab.py``)."""
    x0, x1, x2, p, q, r = x[0], x[1], x[2], x[3], x[4], x[5]
    a0 = mat6_vec(M, x0, x1, x2, p, q, r, 0)
    a1 = mat6_vec(M, x0, x1, x2, p, q, r, 1)
    a2 = mat6_vec(M, x0, x1, x2, p, q, r, 2)
    b0 = mat6_vec(M, x0, x1, x2, p, q, r, 3)
    b1 = mat6_vec(M, x0, x1, x2, p, q, r, 4)
    b2 = mat6_vec(M, x0, x1, x2, p, q, r, 5)
    return q * a2 - r * a1, r * a0 - p * a2, p * a1 - q * a0, q * b2 - r * b1, r * b0 - p * b2, p * b1 - q * b0


def K_matrix(M, omega):
    """``K = -M^-1 Omega6 M`` (6, 6), linear in ``omega`` (eq. ``final:aceleracao``).

    The compiled core never forms ``K``: it needs ``M K x = -Omega6 M x`` (``omega6_M_x``).
    """
    Omega3 = np.array([[0.0, -omega[2], omega[1]], [omega[2], 0.0, -omega[0]], [-omega[1], omega[0], 0.0]])
    Omega6 = np.kron(np.eye(2), Omega3)
    return -np.linalg.solve(M, Omega6 @ M)


@kernel
def _rotation_block(S, transpose, out):
    """``S`` (or ``S^T``) written into the (3, 3) block ``out``."""
    for i in range(3):
        for j in range(3):
            out[i, j] = S[j, i] if transpose else S[i, j]


@kernel
def T_matrix(q, S, out):
    """``T = diag(S^T, 1/2 Q(q)[:, 1:4])`` (7, 6): ``eta_dot = T x + B v_w``."""
    out[:, :] = 0.0
    _rotation_block(S, True, out[0:3, 0:3])
    tangent_block(q, 0.5, False, out[3:7, 3:6])


@kernel
def T_pinv(q, S, out):
    """Closed-form pseudo-inverse ``T^+ = diag(S, 2 Q(q)[:, 1:4]^T)`` (6, 7) of ``T_matrix``.

    ``S`` is orthogonal and the last three columns of ``Q(q)`` are orthonormal for a unit ``q``,
    so ``T^+ T = I_6`` and ``T T^+`` projects the quaternion rate onto the tangent space.
    """
    out[:, :] = 0.0
    _rotation_block(S, False, out[0:3, 0:3])
    tangent_block(q, 2.0, True, out[3:6, 3:7])


@kernel
def tangent_block(q, scale, transpose, out):
    """``scale * Q(q)[:, 1:4]`` (4, 3), or its transpose (3, 4), written into ``out``."""
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    rows = ((-q1, -q2, -q3), (q0, -q3, q2), (q3, q0, -q1), (-q2, q1, q0))
    for i in range(4):
        for j in range(3):
            if transpose:
                out[j, i] = scale * rows[i][j]
            else:
                out[i, j] = scale * rows[i][j]


@kernel
def T_pinv_times(q, S, a, out):
    """``out = T^+ a`` (6,) for ``a`` (7,) without forming ``T^+``: ``[S a_p; 2 Q(q)[:, 1:4]^T a_q]``."""
    for i in range(3):
        out[i] = S[i, 0] * a[0] + S[i, 1] * a[1] + S[i, 2] * a[2]
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    a0, a1, a2, a3 = a[3], a[4], a[5], a[6]
    out[3] = 2.0 * (-q1 * a0 + q0 * a1 + q3 * a2 - q2 * a3)
    out[4] = 2.0 * (-q2 * a0 - q3 * a1 + q0 * a2 + q1 * a3)
    out[5] = 2.0 * (-q3 * a0 + q2 * a1 - q1 * a2 + q0 * a3)


def B_matrix():
    """``B = [I_3; 0_{4x3}]`` (7, 3): the wind enters the position rate only."""
    return np.vstack([np.eye(3), np.zeros((4, 3))])


def C_matrix():
    """``C`` (7, 6): ``C x = [v_a; 0; omega]`` matches ``x`` to ``Omega7`` (eq. ``final:aceleracao``)."""
    C = np.zeros((7, 6))
    C[0:3, 0:3] = np.eye(3)
    C[4:7, 3:6] = np.eye(3)
    return C


@kernel
def D_matrix(q, S, out):
    """``D = diag(S^T, 1/2 Q(q))`` (7, 7)."""
    out[:, :] = 0.0
    _rotation_block(S, True, out[0:3, 0:3])
    block = out[3:7, 3:7]
    quaternion_matrix(q, block)
    for i in range(4):
        for j in range(4):
            block[i, j] *= 0.5


@kernel
def Omega7_matrix(omega, out):
    """``Omega7 = diag(Omega3, 1/2 Omega4)`` (7, 7)."""
    out[:, :] = 0.0
    out[0, 1] = -omega[2]
    out[0, 2] = omega[1]
    out[1, 0] = omega[2]
    out[1, 2] = -omega[0]
    out[2, 0] = -omega[1]
    out[2, 1] = omega[0]
    block = out[3:7, 3:7]
    omega4(omega, block)
    for i in range(4):
        for j in range(4):
            block[i, j] *= 0.5


@kernel
def D_Omega7_C_x(q, S, x, out):
    """``D Omega7 C x = [S^T (omega x v_a); -1/4 |omega|^2 q]`` (7,), the ``T_dot x`` of
    eq. ``final:aceleracao``, evaluated without forming the matrices."""
    u, v, w, p, qq, r = x[0], x[1], x[2], x[3], x[4], x[5]
    c0 = qq * w - r * v
    c1 = r * u - p * w
    c2 = p * v - qq * u
    for i in range(3):
        out[i] = S[0, i] * c0 + S[1, i] * c1 + S[2, i] * c2
    k = -0.25 * (p * p + qq * qq + r * r)
    for i in range(4):
        out[3 + i] = k * q[i]


@kernel
def gravity_wrench(mass, volume, cg, rho, S, g_ned):
    """``E_g S g`` (a 6-tuple) with ``E_g = [m_w I; m C3]``, ``m_w = m - rho V`` (eq. ``dinamica:airship:reformulada``).

    ``g_ned`` is the apparent gravity ``g - a_w`` (m/s^2, NED, three numbers) in an air mass
    accelerating at ``a_w``.
    """
    g0, g1, g2 = g_ned
    gb0 = S[0, 0] * g0 + S[0, 1] * g1 + S[0, 2] * g2
    gb1 = S[1, 0] * g0 + S[1, 1] * g1 + S[1, 2] * g2
    gb2 = S[2, 0] * g0 + S[2, 1] * g1 + S[2, 2] * g2
    m_w = mass - rho * volume
    return (m_w * gb0, m_w * gb1, m_w * gb2, mass * (cg[1] * gb2 - cg[2] * gb1), mass * (cg[2] * gb0 - cg[0] * gb2),
            mass * (cg[0] * gb1 - cg[1] * gb0))


@block
def coupling_correction(P, x, rho):
    """Kirchhoff terms ``F_c = [0; m v_a x (c x omega) + C_f]`` (a 6-tuple) that the block-diagonal
    ``Omega6`` misses, times ``P.coupling`` (1 exact, 0 the paper's form), at the air density
    ``rho`` (kg/m^3).

    Kirchhoff's equations of a body in an ideal fluid, ``P_t`` the translational rows of ``M x``,
    have ``-v_a x P_t`` in the moment equation beside ``-omega x`` of the momenta.  Of ``M``:

    * the rigid body with the CG offset by ``c``: ``-v_a x (m v_a - m c x omega) = m v_a x (c x omega)``
      (Newton-Euler about the CV; ``-Omega3 (m c x v_a + J omega)`` differs from it by exactly
      this, Jacobi identity);
    * the fins' added mass ``M_fins``: their couple (``fin_couple`` with ``m_f``), less the share
      that the fin lift of ``F_a1``, acting at its centre of pressure, already holds (``rho
      fin_added_volume``, ``airshipsim.model.aerodynamics``): ``C_f`` with ``m_f - rho V_f``,
      which vanishes at the reference density and is the whole couple with ``F_a1`` off;
    * the hull's virtual masses: Munk's moment, which the potential flow of ``F_a1`` holds with
      its separation and efficiency (``airshipsim.model.aerodynamics``).

    With all three the ideal fluid conserves ``1/2 x^T M x`` exactly (``tests/test_plant_physics.py``).
    """
    cw0 = P.cg[1] * x[5] - P.cg[2] * x[4]
    cw1 = P.cg[2] * x[3] - P.cg[0] * x[5]
    cw2 = P.cg[0] * x[4] - P.cg[1] * x[3]
    k = P.coupling * P.mass
    c0, c1, c2 = fin_couple(P.fin_position, P.fin_normal, P.fin_added_mass - rho * P.fin_added_volume, x)
    return (0.0, 0.0, 0.0, k * (x[1] * cw2 - x[2] * cw1) + P.coupling * c0,
            k * (x[2] * cw0 - x[0] * cw2) + P.coupling * c1, k * (x[0] * cw1 - x[1] * cw0) + P.coupling * c2)


@block
def fin_couple(fin_position, fin_normal, m_f, x):
    """``C_f = sum m_f (n . v_f) (n x v_a)`` (a 3-tuple, N m): the Kirchhoff couple ``-v_a x P_f`` of
    the fins' added mass ``m_f`` (kg) acting along each fin's normal ``n`` at its centre ``r``,
    whose momentum is ``P_f = sum m_f n (n . v_f)``, ``v_f = v_a + omega x r``
    (``fin_added_mass_matrix``).
    At ``alpha > 0`` the horizontal fins' couple is nose-up, like the hull's Munk moment.  A block:
    as a kernel LLVM left its four call sites of a stage as calls, and the open-loop plant took
    1.9 times as long (``jit.block``)."""
    u, v, w, p, q, r = x[0], x[1], x[2], x[3], x[4], x[5]
    s0 = s1 = s2 = 0.0  # sum (n . v_f) n: the momentum P_f / m_f
    for i in range(4):
        r0, r1, r2 = fin_position[i, 0], fin_position[i, 1], fin_position[i, 2]
        n0, n1, n2 = fin_normal[i, 0], fin_normal[i, 1], fin_normal[i, 2]
        speed = n0 * (u + q * r2 - r * r1) + n1 * (v + r * r0 - p * r2) + n2 * (w + p * r1 - q * r0)
        s0 += speed * n0
        s1 += speed * n1
        s2 += speed * n2
    return m_f * (s1 * w - s2 * v), m_f * (s2 * u - s0 * w), m_f * (s0 * v - s1 * u)


@kernel
def position_rate(S, v_a, w_ned, out):
    """``p_dot = S^T v_a + v_w`` (eq. ``final:aceleracao``, first three rows of ``T x + B v_w``)."""
    for i in range(3):
        out[i] = S[0, i] * v_a[0] + S[1, i] * v_a[1] + S[2, i] * v_a[2] + w_ned[i]


def kinetic_energy(M, x):
    """``1/2 x^T M x`` (J) of the airship and its virtual masses."""
    return 0.5 * float(x @ M @ x)


