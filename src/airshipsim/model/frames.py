"""Frames and attitude: unit quaternions (scalar first, Hamilton product), NED earth frame.

Conventions (DESIGN.md): ``S(q)`` rotates earth (NED) vectors into body axes, so that
``v_body = S v_ned`` and ``p_dot = S^T v`` (eq. ``7D-kinematics-1``).  ``Q(q)`` is the
left-multiplication matrix, ``q (x) p = Q(q) p``, so that ``q_dot = 1/2 Q(q) [0; omega]``.
All functions are compiled with Numba and write into arrays given by the caller.
"""

import math

import numpy as np

from airshipsim.jit import kernel


@kernel
def cross(a, b, out):
    """``out = a x b`` for 3-vectors (out must not alias a or b)."""
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@kernel
def earth_to_body(q, S):
    """Rotation matrix ``S(q)`` from NED to body axes (the transpose of body-to-NED)."""
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    S[0, 0] = 1.0 - 2.0 * (q2 * q2 + q3 * q3)
    S[0, 1] = 2.0 * (q1 * q2 + q0 * q3)
    S[0, 2] = 2.0 * (q1 * q3 - q0 * q2)
    S[1, 0] = 2.0 * (q1 * q2 - q0 * q3)
    S[1, 1] = 1.0 - 2.0 * (q1 * q1 + q3 * q3)
    S[1, 2] = 2.0 * (q2 * q3 + q0 * q1)
    S[2, 0] = 2.0 * (q1 * q3 + q0 * q2)
    S[2, 1] = 2.0 * (q2 * q3 - q0 * q1)
    S[2, 2] = 1.0 - 2.0 * (q1 * q1 + q2 * q2)


@kernel
def quaternion_matrix(q, Q):
    """Left-multiplication matrix ``Q(q)``: ``q (x) p = Q(q) p`` (eq. ``7D-kinematics-1``)."""
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    Q[0, 0] = q0
    Q[0, 1] = -q1
    Q[0, 2] = -q2
    Q[0, 3] = -q3
    Q[1, 0] = q1
    Q[1, 1] = q0
    Q[1, 2] = -q3
    Q[1, 3] = q2
    Q[2, 0] = q2
    Q[2, 1] = q3
    Q[2, 2] = q0
    Q[2, 3] = -q1
    Q[3, 0] = q3
    Q[3, 1] = -q2
    Q[3, 2] = q1
    Q[3, 3] = q0


@kernel
def omega4(omega, W):
    """Right-multiplication matrix ``Omega4`` of the pure quaternion ``[0; omega]``.

    ``p (x) [0; omega] = Omega4 p``; it enters ``Omega7 = diag(Omega3, 1/2 Omega4)``.
    """
    p, q, r = omega[0], omega[1], omega[2]
    W[0, 0] = 0.0
    W[0, 1] = -p
    W[0, 2] = -q
    W[0, 3] = -r
    W[1, 0] = p
    W[1, 1] = 0.0
    W[1, 2] = r
    W[1, 3] = -q
    W[2, 0] = q
    W[2, 1] = -r
    W[2, 2] = 0.0
    W[2, 3] = p
    W[3, 0] = r
    W[3, 1] = q
    W[3, 2] = -p
    W[3, 3] = 0.0


@kernel
def quaternion_rate(q, omega, out):
    """``q_dot = 1/2 q (x) [0; omega]`` (eq. ``7D-kinematics-1``)."""
    p, r_q, r = omega[0], omega[1], omega[2]
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    out[0] = 0.5 * (-q1 * p - q2 * r_q - q3 * r)
    out[1] = 0.5 * (q0 * p + q2 * r - q3 * r_q)
    out[2] = 0.5 * (q0 * r_q - q1 * r + q3 * p)
    out[3] = 0.5 * (q0 * r + q1 * r_q - q2 * p)


@kernel
def normalize_quaternion(q):
    """Renormalise ``q`` in place to unit norm."""
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    for i in range(4):
        q[i] /= n


@kernel
def euler_from_quaternion(q):
    """Roll, pitch, yaw (rad, ZYX convention) of the unit quaternion ``q``."""
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    phi = math.atan2(2.0 * (q0 * q1 + q2 * q3), 1.0 - 2.0 * (q1 * q1 + q2 * q2))
    s = 2.0 * (q0 * q2 - q3 * q1)
    s = min(1.0, max(-1.0, s))
    theta = math.asin(s)
    psi = math.atan2(2.0 * (q0 * q3 + q1 * q2), 1.0 - 2.0 * (q2 * q2 + q3 * q3))
    return phi, theta, psi


def quaternion_from_euler(phi, theta, psi):
    """Unit quaternion (scalar first) of the ZYX Euler angles ``phi, theta, psi`` (rad)."""
    cr, sr = math.cos(phi / 2), math.sin(phi / 2)
    cp, sp = math.cos(theta / 2), math.sin(theta / 2)
    cy, sy = math.cos(psi / 2), math.sin(psi / 2)
    return np.array([
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ])
