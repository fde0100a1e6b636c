"""Control allocation: desired wrench ``f`` (6) to actuators ``u`` (10) (physics.md section 5).

Thrust-vector decomposition (:mod:`airshipsim.model.propulsion`) makes the wrench linear in the
virtual inputs ``nu``; a weighted least-squares problem with bounds (Haerkegaard, CDC 2002)

    min ||W_v (B G nu_g - f)||^2 + gamma ||nu_g / nu_max||^2   s.t.  nu_min <= nu_g <= nu_max

is solved by a compiled active-set method (:func:`bounded_least_squares`), tested against
``scipy.optimize.lsq_linear``.  ``G`` expands the grouped inputs of the differential-thrust
configuration to the four thrusters:

* ``"collective"``: all four thrusters alike (one ``X, Z`` pair);
* ``"longitudinal"``: front pair and rear pair (two pairs: adds pitch);
* ``"lateral"``: right pair and left pair (two pairs: adds roll and yaw);
* ``"independent"``: four pairs.

The thrust disc ``X^2 + Z^2 <= delta_max^2`` is replaced by its inscribed square
``|X|, |Z| <= delta_max / sqrt(2)`` so that the bounds stay a box; the allocation error
``f - B nu`` is returned with the solution.
"""

import math

import numpy as np
from numba import njit

from airshipsim.model.propulsion import actuator_inputs, effectiveness_matrix

CONFIGURATIONS = ("collective", "longitudinal", "lateral", "independent")
# thruster order: front-right, front-left, rear-right, rear-left (airships/noamay.toml)
_THRUSTER_GROUPS = {
    "collective": (0, 0, 0, 0),
    "longitudinal": (0, 0, 1, 1),
    "lateral": (0, 1, 0, 1),
    "independent": (0, 1, 2, 3),
}


def grouping_matrix(configuration: str) -> np.ndarray:
    """``G`` (10, 2 + 2 n_groups) mapping grouped virtual inputs to ``nu``."""
    if configuration not in _THRUSTER_GROUPS:
        raise ValueError(f"unknown thrust configuration {configuration!r}; expected one of {CONFIGURATIONS}")
    groups = _THRUSTER_GROUPS[configuration]
    n_groups = max(groups) + 1
    G = np.zeros((10, 2 + 2 * n_groups))
    G[0, 0] = G[1, 1] = 1.0
    for thruster, group in enumerate(groups):
        G[2 + 2 * thruster, 2 + 2 * group] = 1.0
        G[3 + 2 * thruster, 3 + 2 * group] = 1.0
    return G


def grouped_bounds(P, G):
    """Box bounds of the grouped virtual inputs (surfaces: deflection; thrust: inscribed square)."""
    n = G.shape[1]
    upper = np.empty(n)
    upper[0:2] = P.u_max[0:2]
    upper[2:] = P.u_max[2] / math.sqrt(2.0)
    return -upper, upper


@njit(cache=True)
def _cholesky_solve(H, g, n, L, y):
    """Solve ``H[:n,:n] y = g[:n]`` in place (H symmetric positive definite)."""
    for i in range(n):
        for j in range(i + 1):
            s = H[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = math.sqrt(s) if i == j else s / L[j, j]
    for i in range(n):
        s = g[i]
        for k in range(i):
            s -= L[i, k] * y[k]
        y[i] = s / L[i, i]
    for i in range(n - 1, -1, -1):
        s = y[i]
        for k in range(i + 1, n):
            s -= L[k, i] * y[k]
        y[i] = s / L[i, i]


@njit(cache=True)
def bounded_least_squares(A, b, lower, upper, x, max_iter=100):
    """Active-set solution of ``min ||A x - b||^2, lower <= x <= upper`` (A full column rank).

    ``x`` holds a feasible start on entry and the solution on return; returns the number of
    iterations used (``max_iter`` if it did not converge).
    """
    n = A.shape[1]
    H = A.T @ A
    c = A.T @ b
    state = np.zeros(n, dtype=np.int64)  # 0 free, -1 at lower, +1 at upper
    free = np.empty(n, dtype=np.int64)
    Hf = np.empty((n, n))
    gf = np.empty(n)
    L = np.empty((n, n))
    y = np.empty(n)
    for it in range(max_iter):
        nf = 0
        for i in range(n):
            if state[i] == 0:
                free[nf] = i
                nf += 1
        for a in range(nf):  # reduced normal equations for the free variables
            i = free[a]
            s = c[i]
            for j in range(n):
                if state[j] != 0:
                    s -= H[i, j] * x[j]
            gf[a] = s
            for bb in range(nf):
                Hf[a, bb] = H[i, free[bb]]
        _cholesky_solve(Hf, gf, nf, L, y)
        step = 1.0
        blocking = -1
        for a in range(nf):
            i = free[a]
            d = y[a] - x[i]
            if d < 0.0 and y[a] < lower[i]:
                t = (lower[i] - x[i]) / d
            elif d > 0.0 and y[a] > upper[i]:
                t = (upper[i] - x[i]) / d
            else:
                continue
            if t < step:
                step, blocking = t, i
        for a in range(nf):
            i = free[a]
            x[i] += step * (y[a] - x[i])
        if blocking >= 0:
            state[blocking] = -1 if x[blocking] - lower[blocking] < upper[blocking] - x[blocking] else 1
            x[blocking] = lower[blocking] if state[blocking] < 0 else upper[blocking]
            continue
        worst, worst_i = 0.0, -1  # multipliers of the active bounds: gradient = H x - c
        for i in range(n):
            if state[i] != 0:
                grad = -c[i]
                for j in range(n):
                    grad += H[i, j] * x[j]
                violation = grad * state[i]  # at lower (-1) needs grad >= 0, at upper grad <= 0
                if violation > worst:
                    worst, worst_i = violation, i
        if worst_i < 0:
            return it + 1
        state[worst_i] = 0
    return max_iter


@njit(cache=True)
def allocate(P, x, rho, f_desired, G, weights, gamma, lower, upper, B, u_out):
    """Actuators ``u_out`` (10,) for the desired wrench; returns the allocation error (6,).

    ``weights`` (6,) weigh the wrench axes (W_v), ``gamma`` penalises the grouped inputs
    relative to their range (a radian of tail surface against a newton of thrust);
    ``B`` (6, 10) is scratch for the effectiveness matrix at the state ``x``.
    """
    effectiveness_matrix(P, x, rho, B)
    Bg = B @ G
    ng = G.shape[1]
    A = np.zeros((6 + ng, ng))
    rhs = np.zeros(6 + ng)
    for i in range(6):
        for j in range(ng):
            A[i, j] = weights[i] * Bg[i, j]
        rhs[i] = weights[i] * f_desired[i]
    root_gamma = math.sqrt(gamma)
    for j in range(ng):
        A[6 + j, j] = root_gamma / upper[j]
    nu_g = np.zeros(ng)
    for j in range(ng):
        nu_g[j] = min(max(0.0, lower[j]), upper[j])
    bounded_least_squares(A, rhs, lower, upper, nu_g)
    nu = G @ nu_g
    actuator_inputs(nu, u_out)
    return f_desired - B @ nu
