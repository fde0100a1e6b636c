"""Control allocation: desired wrench ``f`` (6) to actuators ``u`` (10) (physics.md section 5).

Thrust-vector decomposition (``airshipsim.model.propulsion``) makes the wrench linear in the
virtual inputs ``nu``; a weighted least-squares problem with bounds (Haerkegaard, CDC 2002)

    min ||W_v (B G nu_g - f)||^2 + gamma ||nu_g / nu_max||^2   s.t.  nu_min <= nu_g <= nu_max

is solved by a compiled active-set method (``bounded_least_squares``, from the normal
equations ``allocation_normal_equations`` forms), tested against
``scipy.optimize.lsq_linear``.  ``G`` expands the grouped inputs of the thrust grouping (the
thrusters commanded alike) to the four thrusters:

* ``"collective"``: all four thrusters alike (one ``X, Z`` pair);
* ``"longitudinal"``: front pair and rear pair (two pairs: adds pitch);
* ``"lateral"``: right pair and left pair (two pairs: adds roll and yaw);
* ``"independent"``: four pairs.

The thrust disc ``X^2 + Z^2 <= delta_max^2`` is replaced by its inscribed square
``|X|, |Z| <= delta_max / sqrt(2)`` so that the bounds stay a box; the allocation error
``f - B nu`` is returned with the solution.
"""

import math
from typing import NamedTuple

import numpy as np

from airshipsim.jit import kernel
from airshipsim.model.propulsion import actuator_inputs, effectiveness_matrix

ALLOCATION_GAMMA = 1e-6  # gamma: the input penalty of the allocation (damps idle thrusters' tilts; trim residual ~1e-10 N)

GROUPINGS = ("collective", "longitudinal", "lateral", "independent")  # thrust groupings
# thruster order: front-right, front-left, rear-right, rear-left (airships/noamay.toml)
_THRUSTER_GROUPS = {
    "collective": (0, 0, 0, 0),
    "longitudinal": (0, 0, 1, 1),
    "lateral": (0, 1, 0, 1),
    "independent": (0, 1, 2, 3),
}


def grouping_matrix(grouping: str) -> np.ndarray:
    """``G`` (10, 2 + 2 n_groups) mapping the grouped virtual inputs of the thrust ``grouping``
    (one of ``GROUPINGS``) to ``nu``."""
    if grouping not in _THRUSTER_GROUPS:
        raise ValueError(f"unknown thrust grouping {grouping!r}; expected one of {GROUPINGS}")
    groups = _THRUSTER_GROUPS[grouping]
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


class AllocationWork(NamedTuple):
    """Scratch of the allocation, sized for up to ``N_MAX`` grouped inputs."""

    Bg: np.ndarray  # (6, N_MAX) B G
    A: np.ndarray  # (6, N_MAX) W_v B G, the wrench rows of the least-squares matrix
    rhs: np.ndarray  # (6,) W_v f
    nu_g: np.ndarray  # (N_MAX,) the last solution, where the next one starts (NaN: none yet)
    nu: np.ndarray  # (10,)
    H: np.ndarray  # (N_MAX, N_MAX)
    c: np.ndarray  # (N_MAX,)
    state: np.ndarray  # (N_MAX,) int64: 0 free, -1 at lower, +1 at upper
    free: np.ndarray  # (N_MAX,) int64
    Hf: np.ndarray  # (N_MAX, N_MAX)
    gf: np.ndarray  # (N_MAX,)
    L: np.ndarray  # (N_MAX, N_MAX)
    y: np.ndarray  # (N_MAX,)


N_MAX = 10


def make_allocation_work(n_max: int = N_MAX) -> AllocationWork:
    z = np.zeros
    return AllocationWork(z((6, n_max)), z((6, n_max)), z(6), np.full(n_max, np.nan), z(10), z((n_max, n_max)),
                          z(n_max), np.zeros(n_max, dtype=np.int64), np.zeros(n_max, dtype=np.int64),
                          z((n_max, n_max)), z(n_max), z((n_max, n_max)), z(n_max))


@kernel
def _cholesky_solve(H, g, n, L, y):
    """Solve ``H[:n,:n] y = g[:n]`` (H symmetric positive definite)."""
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


@kernel
def bounded_least_squares(A, b, lower, upper, x, AW, max_iter=100):
    """Active-set solution of ``min ||A x - b||^2, lower <= x <= upper`` (A full column rank).

    ``x`` holds a feasible start on entry and the solution on return; returns the number of
    iterations used (``max_iter`` if it did not converge).
    """
    m, n = A.shape
    H, c = AW.H, AW.c
    for i in range(n):  # normal equations H = A'A, c = A'b; every variable free at the start
        AW.state[i] = 0
        acc = 0.0
        for r in range(m):
            acc += A[r, i] * b[r]
        c[i] = acc
        for j in range(n):
            acc = 0.0
            for r in range(m):
                acc += A[r, i] * A[r, j]
            H[i, j] = acc
    return bounded_normal_least_squares(H, c, n, lower, upper, x, AW, max_iter)


@kernel
def bounded_normal_least_squares(H, c, n, lower, upper, x, AW, max_iter=100):
    """``bounded_least_squares`` from its normal equations ``H = A'A`` and ``c = A'b``
    (``H[:n, :n]``, ``c[:n]``), started from ``x`` and the active set ``AW.state`` (0 free, -1 at
    lower, +1 at upper; ``x`` at those bounds): a solution started anywhere ends on the same
    bits where it ends on the same active set, since its free variables are then the last solve
    itself (a full step sets them to it rather than adding the step)."""
    state, free, Hf, gf, L, y = AW.state, AW.free, AW.Hf, AW.gf, AW.L, AW.y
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
            x[i] = y[a] if step == 1.0 else x[i] + step * (y[a] - x[i])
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


@kernel
def allocate(P, x, rho, f_desired, G, weights, gamma, lower, upper, B, u_out, error_out, AW):
    """Actuators ``u_out`` (10,) for the desired wrench, and the allocation error ``f - B nu``
    (6,) into ``error_out``.

    ``weights`` (6,) weigh the wrench axes (W_v), ``gamma`` penalises the grouped inputs
    relative to their range (a radian of tail surface against a newton of thrust);
    ``B`` (6, 10) is scratch for the effectiveness matrix at the state ``x``.
    """
    grouped_effectiveness(P, x, rho, G, B, AW)
    allocate_grouped(f_desired, G, weights, gamma, lower, upper, B, u_out, error_out, AW)


@kernel
def grouped_effectiveness(P, x, rho, G, B, AW):
    """``B`` (6, 10) at the state ``x`` and ``AW.Bg = B G`` (6, n_g): the wrench per grouped input."""
    effectiveness_matrix(P, x, rho, B)
    ng = G.shape[1]
    for i in range(6):
        for j in range(ng):
            acc = 0.0
            for k in range(10):
                acc += B[i, k] * G[k, j]
            AW.Bg[i, j] = acc


@kernel
def axis_reach(G, upper, AW, out):
    """The largest ``|f_i|`` (6,) each wrench axis can be given alone, the others free, within the
    allocation's symmetric box ``|nu_g| <= upper``: ``sum_j |(B G)_ij| upper_j`` (``AW.Bg`` from
    ``grouped_effectiveness``).  The extreme of a linear function over a box is at a corner,
    each input at the bound whose sign matches its column."""
    ng = G.shape[1]
    for i in range(6):
        acc = 0.0
        for j in range(ng):
            acc += abs(AW.Bg[i, j]) * upper[j]
        out[i] = acc


@kernel
def allocate_grouped(f_desired, G, weights, gamma, lower, upper, B, u_out, error_out, AW):
    """``allocate`` from ``B`` and ``AW.Bg`` already formed by ``grouped_effectiveness``."""
    ng = G.shape[1]
    Bg, A, rhs, nu_g, nu = AW.Bg[:, :ng], AW.A[:, :ng], AW.rhs, AW.nu_g[:ng], AW.nu
    for i in range(6):
        for j in range(ng):
            A[i, j] = weights[i] * Bg[i, j]
        rhs[i] = weights[i] * f_desired[i]
    warm_start(nu_g, lower, upper, AW.state[:ng])
    H, c = allocation_normal_equations(A, rhs, gamma, upper, AW)
    bounded_normal_least_squares(H, c, ng, lower, upper, nu_g, AW)
    for k in range(10):
        acc = 0.0
        for j in range(ng):
            acc += G[k, j] * nu_g[j]
        nu[k] = acc
    actuator_inputs(nu, u_out)
    for i in range(6):
        acc = 0.0
        for k in range(10):
            acc += B[i, k] * nu[k]
        error_out[i] = f_desired[i] - acc


@kernel
def warm_start(x, lower, upper, state):
    """Start the active set from the last solution ``x`` and its ``state`` (the wrench asked
    changes little from one step to the next: one or two iterations instead of up to one per
    bound; the bounds are a run's, so that start is feasible), or, if that is not finite (none
    yet: NaN), from every input free at ``clip(0)``."""
    for j in range(x.shape[0]):
        if not math.isfinite(x[j]):
            for jj in range(x.shape[0]):
                x[jj] = min(max(0.0, lower[jj]), upper[jj])
                state[jj] = 0
            return


@kernel
def allocation_normal_equations(A, rhs, gamma, upper, AW):
    """``AW.H = A'A + gamma diag(1/upper^2)`` and ``AW.c = A'rhs``: the normal equations of the
    least squares whose rows are the weighted wrench rows ``A`` (6, n_g) and the input penalty
    ``sqrt(gamma) / upper`` on the diagonal, formed without the penalty's zeros and each
    symmetric pair once (the same sums as over the whole stacked matrix, bit for bit: its zeros
    add nothing, and ``a b = b a``; 390 products instead of 1760 for four thruster pairs)."""
    n = A.shape[1]
    H, c = AW.H, AW.c
    root_gamma = math.sqrt(gamma)
    for i in range(n):
        acc = 0.0
        for r in range(6):
            acc += A[r, i] * rhs[r]
        c[i] = acc
        for j in range(i, n):
            acc = 0.0
            for r in range(6):
                acc += A[r, i] * A[r, j]
            if j == i:
                penalty = root_gamma / upper[i]
                acc += penalty * penalty
            H[i, j] = acc
            H[j, i] = acc
    return H, c


def wrench_reach(P, x, rho, grouping="independent") -> np.ndarray:
    """Python convenience: ``axis_reach`` (6,) at the body velocities ``x`` (6,), N and N m."""
    G = grouping_matrix(grouping)
    work, reach = make_allocation_work(), np.zeros(6)
    grouped_effectiveness(P, np.asarray(x, float), rho, G, np.zeros((6, 10)), work)
    axis_reach(G, grouped_bounds(P, G)[1], work, reach)
    return reach


def allocate_wrench(P, x, rho, f_desired, grouping="independent", gamma=ALLOCATION_GAMMA, weights=None):
    """Python convenience: ``(u, error)`` for the desired wrench at state ``x``."""
    G = grouping_matrix(grouping)
    lower, upper = grouped_bounds(P, G)
    u, error = np.zeros(10), np.zeros(6)
    allocate(P, np.asarray(x, float), rho, np.asarray(f_desired, float), G,
             np.ones(6) if weights is None else np.asarray(weights, float), gamma, lower, upper,
             np.zeros((6, 10)), u, error, make_allocation_work())
    return u, error
