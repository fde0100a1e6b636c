"""Dryden turbulence per MIL-F-8785C at low altitude (physics.md section 3), exactly discretised.

Gust components ``u_g`` (along the mean wind), ``v_g`` (horizontal, to its right) and ``w_g``
(down) are the outputs of the Dryden forming filters

    H_u(s) ~ 1 / (1 + tau_u s),        H_v,w(s) ~ (1 + sqrt(3) tau s) / (1 + tau s)^2,

with ``tau = L / V``, driven by white noise.  Each filter is discretised exactly (state
transition ``exp(A dt)`` and the Van Loan noise covariance), and its output is scaled so that
its stationary variance is exactly ``sigma^2`` for any step.  The sequence is drawn from a
seeded :class:`numpy.random.Generator` before the simulation (Taylor's frozen field with a
fixed convection speed ``V``): a station-keeping airship has no airspeed to convect the field,
so ``V`` is floored at :data:`CONVECTION_SPEED_FLOOR` (physics.md 3, "airship caveats").
Angular gusts are neglected: the span-based formulas do not fit an 11 m hull.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import cholesky, expm, solve_discrete_lyapunov

from airshipsim.jit import entry

FT = 0.3048  # m per ft
CONVECTION_SPEED_FLOOR = 2.0  # m/s, lower bound of the frozen-field convection speed


def mil_8785c_scale_lengths(altitude_m: float) -> tuple[float, float, float]:
    """Scale lengths ``(L_u, L_v, L_w)`` (m) at low altitude, MIL-F-8785C.

    ``L_u = L_v = h / (0.177 + 0.000823 h)^1.2``, ``L_w = h`` (h in ft, at least 10 ft), linear
    between 1000 and 2000 ft to the medium-altitude value 1750 ft.
    """
    h = max(altitude_m / FT, 10.0)
    if h <= 1000.0:
        L_uv = h / (0.177 + 0.000823 * h) ** 1.2
        return L_uv * FT, L_uv * FT, h * FT
    low = mil_8785c_scale_lengths(1000.0 * FT)
    blend = min((h - 1000.0) / 1000.0, 1.0)
    return tuple(L + blend * (1750.0 * FT - L) for L in low)


def mil_8785c_intensities(altitude_m: float, w20: float) -> tuple[float, float, float]:
    """Intensities ``(sigma_u, sigma_v, sigma_w)`` (m/s) from the wind ``w20`` at 6 m (20 ft):
    ``sigma_w = 0.1 W20``, ``sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4``."""
    h = min(max(altitude_m / FT, 10.0), 1000.0)
    sigma_w = 0.1 * w20
    sigma_uv = sigma_w / (0.177 + 0.000823 * h) ** 0.4
    return sigma_uv, sigma_uv, sigma_w


def _exact_discretisation(A, B, c, dt, sigma):
    """``(Ad, L, c_scaled, P)``: transition, Cholesky factor of the noise covariance, the
    output row scaled to a stationary output variance ``sigma^2``, stationary state covariance."""
    n = A.shape[0]
    van_loan = np.zeros((2 * n, 2 * n))
    van_loan[:n, :n] = -A
    van_loan[:n, n:] = B @ B.T
    van_loan[n:, n:] = A.T
    E = expm(van_loan * dt)
    Ad = E[n:, n:].T
    Qd = Ad @ E[:n, n:]
    Qd = 0.5 * (Qd + Qd.T)
    P = solve_discrete_lyapunov(Ad, Qd)
    scale = sigma / math.sqrt(float(c @ P @ c))
    return Ad, cholesky(Qd, lower=True), scale * c, P


@dataclass(frozen=True)
class DrydenTurbulence:
    """Dryden gusts with intensities ``sigma`` (m/s) and scale lengths ``L`` (m) per axis
    ``(u, v, w)``, convected at ``convection_speed`` (m/s, floored)."""

    sigma: tuple[float, float, float]
    L: tuple[float, float, float]
    convection_speed: float

    @classmethod
    def at_altitude(cls, altitude_m: float, sigma: float | None = None, w20: float | None = None,
                    convection_speed: float = 0.0):
        """MIL-F-8785C scale lengths and intensity ratios at ``altitude_m``.

        ``sigma`` is the horizontal intensity ``sigma_u = sigma_v`` (the paper's "1 m/s of
        standard deviation"), with ``sigma_w = sigma (0.177 + 0.000823 h)^0.4`` (h in ft); or the
        three intensities follow from the wind ``w20`` at 6 m.
        """
        if (sigma is None) == (w20 is None):
            raise ValueError("give exactly one of sigma (m/s, horizontal) or w20 (m/s)")
        if sigma is not None:
            s_u, _, s_w = mil_8785c_intensities(altitude_m, 1.0)
            sigmas = (sigma, sigma, sigma * s_w / s_u)
        else:
            sigmas = mil_8785c_intensities(altitude_m, w20)
        return cls(tuple(sigmas), mil_8785c_scale_lengths(altitude_m), convection_speed)

    @property
    def speed(self) -> float:
        return max(self.convection_speed, CONVECTION_SPEED_FLOOR)

    def filters(self, dt: float):
        """Exact discrete filters of the three axes, as ``(Ad, L, c, P)`` (see above)."""
        V = self.speed
        out = []
        for axis, (sigma, L) in enumerate(zip(self.sigma, self.L)):
            tau = L / V
            if axis == 0:
                A, B, c = np.array([[-1.0 / tau]]), np.array([[1.0 / tau]]), np.array([1.0])
            else:
                A = np.array([[0.0, 1.0], [-1.0 / tau**2, -2.0 / tau]])
                B = np.array([[0.0], [1.0 / tau**2]])
                c = np.array([1.0, math.sqrt(3.0) * tau])
            out.append(_exact_discretisation(A, B, c, dt, sigma))
        return out

    def sample(self, n: int, dt: float, rng: np.random.Generator, mean_from_deg: float = 0.0) -> np.ndarray:
        """``n`` gust samples (m/s, NED, shape ``(n, 3)``) at step ``dt``, started in the
        stationary distribution.  ``u_g`` lies along the mean wind blowing from ``mean_from_deg``."""
        gusts = np.empty((n, 3))
        for axis, (Ad, Lq, c, P) in enumerate(self.filters(dt)):
            m = Ad.shape[0]
            state0 = cholesky(P, lower=True) @ rng.standard_normal(m)
            noise = rng.standard_normal((n, m)) @ Lq.T
            _run_filter(Ad, c, state0, noise, gusts[:, axis])
        psi = math.radians(mean_from_deg + 180.0)  # direction the mean wind blows towards
        cos_psi, sin_psi = math.cos(psi), math.sin(psi)
        ned = np.empty_like(gusts)
        ned[:, 0] = cos_psi * gusts[:, 0] - sin_psi * gusts[:, 1]
        ned[:, 1] = sin_psi * gusts[:, 0] + cos_psi * gusts[:, 1]
        ned[:, 2] = gusts[:, 2]
        return ned


@entry
def _run_filter(Ad, c, state, noise, out):
    """``out[k] = c . s_k``, ``s_{k+1} = Ad s_k + noise_k``."""
    m = state.shape[0]
    s = state.copy()
    nxt = np.empty(m)
    for k in range(out.shape[0]):
        acc = 0.0
        for i in range(m):
            acc += c[i] * s[i]
        out[k] = acc
        for i in range(m):
            v = noise[k, i]
            for j in range(m):
                v += Ad[i, j] * s[j]
            nxt[i] = v
        for i in range(m):
            s[i] = nxt[i]
