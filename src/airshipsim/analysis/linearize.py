"""Linearisation of the plant at a trim point as a python-control ``StateSpace``.

States (12): ``u_a, v_a, w_a`` (m/s), ``p, q, r`` (rad/s), ``N, E, D`` (m) and ``phi, theta,
psi`` (rad): small rotations about the body axes of the trim attitude, ``q = q_trim (x)
[1; (phi, theta, psi)/2]`` (to first order the Euler-angle perturbations at level attitude).
Inputs: the wrench ``Fx..Mz`` (wrench mode) or the ten actuators (actuator mode).  Jacobians
are central differences of the compiled right-hand side.
"""

import control
import numpy as np

from airshipsim.analysis.trim import TrimPoint, trim
from airshipsim.model.airship import ACTUATOR_NAMES, WRENCH_NAMES, Airship
from airshipsim.model.dynamics import make_workspace
from airshipsim.model.frames import cross
from airshipsim.model.inputs import MODES, held_input_derivative
from airshipsim.model.kinodynamics import tangent_block
from airshipsim.model.state import QUATERNION

# the 12 states of the linear model (Euler angles for the quaternion)
EULER_STATE_NAMES = ("u_a", "v_a", "w_a", "p", "q", "r", "N", "E", "D", "phi", "theta", "psi")


def _quat_mul(a, b):
    """``a (x) b``; the vector part's cross product by ``cross``,
    the products ``np.cross`` forms, without its set-up for arrays of vectors."""
    a0, av = a[0], a[1:]
    b0, bv = b[0], b[1:]
    av_x_bv = np.empty(3)
    cross(av, bv, av_x_bv)
    return np.concatenate([[a0 * b0 - av @ bv], a0 * bv + b0 * av + av_x_bv])


def _conjugate(q):
    return np.concatenate([[q[0]], -q[1:]])


def chart_to_state(point: TrimPoint, z: np.ndarray) -> np.ndarray:
    """Full state (13,) of the 12 linearisation coordinates ``z`` about the trim point."""
    X = point.X.copy()
    X[0:9] += z[0:9]
    dq = np.concatenate([[1.0], 0.5 * z[9:12]])
    dq /= np.linalg.norm(dq)
    X[QUATERNION] = _quat_mul(point.X[QUATERNION], dq)
    return X


def chart_jacobian(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The Jacobian between the 13-state system of ``to_nlsys`` and the 12-state one of ``linearize``.

    A 13-state linear model ``(A13, B13)`` of ``to_nlsys`` is the 12-state one of ``linearize``
    as ``A12 = T_plus A13 T``, ``B12 = T_plus B13``.

    Parameters
    ----------
    q : numpy.ndarray
        The unit quaternion (4,) of the attitude linearised about.

    Returns
    -------
    T : numpy.ndarray
        (13, 12): the Jacobian of ``chart_to_state`` at ``z = 0``, ``diag(I_9, 1/2 Q(q)[:, 1:4])``.
    T_plus : numpy.ndarray
        (12, 13): its left inverse, ``diag(I_9, 2 Q(q)[:, 1:4]^T)``."""
    q = np.ascontiguousarray(q, dtype=float)
    T, T_plus = np.zeros((13, 12)), np.zeros((12, 13))
    T[0:9, 0:9] = T_plus[0:9, 0:9] = np.eye(9)
    tangent_block(q, 0.5, False, T[9:13, 9:12])
    tangent_block(q, 2.0, True, T_plus[9:12, 9:13])
    return T, T_plus


def reduced_derivative(point: TrimPoint, z: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``z_dot`` (12,) at coordinates ``z`` and input ``trim input + v``."""
    mode = MODES[point.mode]
    held = (point.actuators if point.actuators is not None else point.wrench) + v
    X = chart_to_state(point, z)
    Xdot = np.empty(13)
    W = make_workspace()
    W.wind[:] = point.wind_ned
    held_input_derivative(point.airship.plant(), X, held, mode, W, Xdot)
    q_delta = _quat_mul(_conjugate(point.X[QUATERNION]), X[QUATERNION])
    q_delta_dot = _quat_mul(_conjugate(point.X[QUATERNION]), Xdot[QUATERNION])
    # chart: z_rot = 2 vec(q_delta) / q_delta0  (exact inverse of chart_to_state)
    s0, sv = q_delta[0], q_delta[1:]
    rot_dot = 2.0 * (q_delta_dot[1:] * s0 - sv * q_delta_dot[0]) / s0**2
    return np.concatenate([Xdot[0:9], rot_dot])


def jacobians(point: TrimPoint, step: float = 1e-6):
    """``(A, B)`` of ``z_dot = A z + B v`` by central differences."""
    n_in = 10 if point.mode == "actuator" else 6
    z0, v0 = np.zeros(12), np.zeros(n_in)
    A = np.empty((12, 12))
    B = np.empty((12, n_in))
    for j in range(12):
        dz = np.zeros(12)
        dz[j] = step
        A[:, j] = (reduced_derivative(point, z0 + dz, v0) - reduced_derivative(point, z0 - dz, v0)) / (2 * step)
    for j in range(n_in):
        dv = np.zeros(n_in)
        dv[j] = step
        B[:, j] = (reduced_derivative(point, z0, v0 + dv) - reduced_derivative(point, z0, v0 - dv)) / (2 * step)
    return A, B


def linearize(airspeed: float | None = 5.0, wind_speed: float = 0.0, wind_from_deg: float = 0.0,
              mode: str = "wrench", altitude: float | None = None, airship: Airship | None = None,
              grouping: str = "independent", wind: float | None = None) -> control.StateSpace:
    """Linear model at the trim point of ``airshipsim.trim``.

    Parameters
    ----------
    airspeed : float or None, default 5
        True airspeed (m/s); None linearises the hover in the wind.
    wind_speed, wind_from_deg, altitude, mode, airship, grouping
        As ``airshipsim.trim``'s.
    wind : float, optional
        A synonym of ``wind_speed``.

    Returns
    -------
    control.StateSpace
        States ``u_a .. r, N, E, D, phi, theta, psi`` (the 12-state Euler form), inputs the
        wrench or the actuators; the trim point as ``sys.trim``.
    """
    if wind is not None:
        wind_speed = wind
    point = trim(airspeed=airspeed, wind_speed=wind_speed, wind_from_deg=wind_from_deg,
                 altitude=altitude, mode=mode, airship=airship, grouping=grouping)
    return linearize_at(point)


def linearize_at(point: TrimPoint) -> control.StateSpace:
    """Linear model at a given trim point, states and inputs labelled."""
    A, B = jacobians(point)
    inputs = ACTUATOR_NAMES if point.mode == "actuator" else WRENCH_NAMES
    sys = control.ss(A, B, np.eye(12), np.zeros((12, B.shape[1])), states=list(EULER_STATE_NAMES),
                     inputs=list(inputs), outputs=list(EULER_STATE_NAMES),
                     name=f"{point.airship.name}_{point.airspeed:.2f}mps_{point.mode}".replace(".", "p"))
    sys.trim = point
    return sys
