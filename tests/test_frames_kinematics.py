"""Quaternion conventions and the kino-dynamic matrices of eq. final:aceleracao."""

import math

import numpy as np
import pytest

from airshipsim.model.frames import (
    earth_to_body,
    euler_from_quaternion,
    quaternion_from_euler,
    quaternion_matrix,
    quaternion_rate,
)
from airshipsim.model.kinodynamics import (
    B_matrix,
    C_matrix,
    D_matrix,
    D_Omega7_C_x,
    K_matrix,
    Omega7_matrix,
    T_matrix,
    T_pinv,
    T_pinv_times,
    omega6_M_x,
)


def _S(q):
    S = np.empty((3, 3))
    earth_to_body(q, S)
    return S


def _random_unit_quaternion(rng):
    q = rng.standard_normal(4)
    return q / np.linalg.norm(q)


def _quat_exp(omega, t):
    """Unit quaternion of a rotation by omega*t (body axes)."""
    angle = np.linalg.norm(omega) * t
    axis = omega / np.linalg.norm(omega)
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis])


def _qmul(a, b):
    Q = np.empty((4, 4))
    quaternion_matrix(a, Q)
    return Q @ b


def test_yaw_of_90_deg_maps_north_to_body_minus_y():
    S = _S(quaternion_from_euler(0.0, 0.0, math.pi / 2))
    np.testing.assert_allclose(S @ [1.0, 0.0, 0.0], [0.0, -1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(S.T @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)  # nose points East


def test_euler_round_trip_and_rotation_is_orthonormal(rng):
    for _ in range(20):
        phi, theta, psi = rng.uniform(-1.4, 1.4, 3)
        q = quaternion_from_euler(phi, theta, psi)
        np.testing.assert_allclose(euler_from_quaternion(q), (phi, theta, psi), atol=1e-12)
        S = _S(q)
        np.testing.assert_allclose(S @ S.T, np.eye(3), atol=1e-14)
        assert np.linalg.det(S) == pytest.approx(1.0)


def test_quaternion_rate_matches_finite_difference_of_the_exact_rotation(rng):
    q0 = _random_unit_quaternion(rng)
    omega = np.array([0.3, -0.2, 0.5])
    h = 1e-6
    dq = (_qmul(q0, _quat_exp(omega, h)) - _qmul(q0, _quat_exp(omega, -h))) / (2 * h)
    out = np.empty(4)
    quaternion_rate(q0, omega, out)
    np.testing.assert_allclose(out, dq, atol=1e-9)


def test_T_and_B_against_finite_differences_of_the_kinematics(rng):
    """eta_dot = T x + B v_w, with eta(t) from the exact flow under constant v_a, omega, wind."""
    q0 = _random_unit_quaternion(rng)
    v_a, omega, wind = np.array([4.0, -1.0, 0.5]), np.array([0.2, 0.1, -0.3]), np.array([1.0, -2.0, 0.3])
    nodes, weights = np.polynomial.legendre.leggauss(20)

    def eta(t):
        s = 0.5 * t * (nodes + 1)  # integral of S(q(s))^T v_a over [0, t]
        p = sum(w * _S(_qmul(q0, _quat_exp(omega, si))).T @ v_a for si, w in zip(s, weights)) * 0.5 * t
        return np.concatenate([p + wind * t, _qmul(q0, _quat_exp(omega, t))])

    h = 1e-5
    eta_dot_fd = (eta(h) - eta(-h)) / (2 * h)
    T = np.empty((7, 6))
    T_matrix(q0, _S(q0), T)
    x = np.concatenate([v_a, omega])
    np.testing.assert_allclose(T @ x + B_matrix() @ wind, eta_dot_fd, atol=1e-8)


def test_T_pinv_is_a_left_inverse_and_T_Tpinv_a_projection(rng):
    q = _random_unit_quaternion(rng)
    S = _S(q)
    T, Tp = np.empty((7, 6)), np.empty((6, 7))
    T_matrix(q, S, T)
    T_pinv(q, S, Tp)
    np.testing.assert_allclose(Tp @ T, np.eye(6), atol=1e-14)
    np.testing.assert_allclose(Tp, np.linalg.pinv(T), atol=1e-12)
    a, product = rng.standard_normal(7), np.empty(6)
    T_pinv_times(q, S, a, product)  # what the law applies, without forming T^+
    np.testing.assert_allclose(product, Tp @ a, atol=1e-14)


def test_D_Omega7_C_x_equals_the_matrix_product_and_T_dot_x(rng):
    q = _random_unit_quaternion(rng)
    x = rng.standard_normal(6)
    S = _S(q)
    D, Om7 = np.empty((7, 7)), np.empty((7, 7))
    D_matrix(q, S, D)
    Omega7_matrix(x[3:6], Om7)
    fast = np.empty(7)
    D_Omega7_C_x(q, S, x, fast)
    np.testing.assert_allclose(fast, D @ Om7 @ C_matrix() @ x, atol=1e-14)
    # T_dot x along the rotation q(t) = q (x) exp(omega t), x held constant
    h = 1e-6
    T_plus, T_minus = np.empty((7, 6)), np.empty((7, 6))
    for T_out, t in ((T_plus, h), (T_minus, -h)):
        qt = _qmul(q, _quat_exp(x[3:6], t))
        T_matrix(qt, _S(qt), T_out)
    np.testing.assert_allclose((T_plus - T_minus) / (2 * h) @ x, fast, atol=1e-8)


def test_K_is_minus_Minv_Omega6_M(airship, rng):
    x = rng.standard_normal(6)
    out = np.array(omega6_M_x(airship.M, x))
    np.testing.assert_allclose(airship.M @ K_matrix(airship.M, x[3:6]) @ x, -out, atol=1e-11)
