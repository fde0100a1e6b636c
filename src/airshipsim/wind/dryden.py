"""Dryden turbulence per MIL-F-8785C at low altitude (physics.md section 3), exactly discretised.

Gust components ``u_g`` (along the mean wind), ``v_g`` (horizontal, to its right) and ``w_g``
(down) are the outputs of the Dryden forming filters

    H_u(s) ~ 1 / (1 + tau_u s),        H_v,w(s) ~ (1 + sqrt(3) tau s) / (1 + tau s)^2,

with ``tau = L / V``, driven by white noise.  MIL-F-8785C writes them for a frozen field (Taylor's
hypothesis) convected past the aircraft at its *airspeed* ``V``: the spectra are fixed in space,
``Phi(Omega)`` with ``Omega`` in rad/m, and the corner frequency of the gusts met is ``V / L``.
The field is therefore generated in space, along the distance flown through the air
``s_k = sum V_k dt``, with the convection speed ``V_k`` given per step (the airspeed of the
reference motion, see ``airshipsim.sim.build.wind_plan``) and floored at
``CONVECTION_SPEED_FLOOR`` for hover, where Taylor's hypothesis has no airspeed to work with
(physics.md 3, "airship caveats").  Each step of ``ds_k = V_k dt`` is discretised exactly in closed
form (transition ``exp(A ds / L)``, noise covariance ``P - Ad P Ad^T`` of the stationary state
covariance ``P``), so the output variance is exactly ``sigma^2`` for any step and any speed
history.  Angular gusts are neglected: the span-based formulas do not fit an 11 m hull.
"""

import math
from dataclasses import dataclass

import numpy as np

from airshipsim.jit import entry, kernel
from airshipsim.memory import arrays_in_one_block
from airshipsim.normals import standard_normals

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


@kernel
def _first_order_steps(h, Ad, Lq):
    """Exact steps of ``dx/dtheta = -x + n`` over ``h = ds / L`` (n,) into ``Ad`` and ``Lq``
    (n, 1, 1): the transitions ``a = e^-h`` and the noise factors ``sqrt(1 - a^2)`` of a unit
    stationary variance."""
    for k in range(h.shape[0]):
        a = math.exp(-h[k])
        Ad[k, 0, 0], Lq[k, 0, 0] = a, math.sqrt(1.0 - a * a)


@kernel
def _second_order_steps(h, Ad, Lq):
    """Exact steps of the critically damped Dryden filter ``x'' + 2 x' + x = n`` (``' = d/dtheta``,
    ``theta = s / L``) over ``h`` (n,) into ``Ad`` and ``Lq`` (n, 2, 2): the transitions
    ``e^-h [[1 + h, h], [-h, 1 - h]]`` and the Cholesky factors of ``Q = P - Ad P Ad^T``,
    ``P = I / 4`` (the stationary covariance); the output ``x + sqrt(3) x'`` then has unit
    variance.  ``Ad Ad^T`` is written out element by element: the same values on every machine
    (a batched ``matmul`` rounds as the CPU's BLAS kernel does)."""
    for k in range(h.shape[0]):
        e = math.exp(-h[k])
        a00, a01, a10, a11 = e * (1 + h[k]), e * h[k], -e * h[k], e * (1 - h[k])
        Ad[k, 0, 0], Ad[k, 0, 1], Ad[k, 1, 0], Ad[k, 1, 1] = a00, a01, a10, a11
        q00 = 0.25 * (1.0 - (a00 * a00 + a01 * a01))
        q10 = 0.25 * -(a10 * a00 + a11 * a01)
        q11 = 0.25 * (1.0 - (a10 * a10 + a11 * a11))
        Lq[k, 0, 0], Lq[k, 0, 1] = math.sqrt(q00), 0.0
        Lq[k, 1, 0] = q10 / Lq[k, 0, 0]
        Lq[k, 1, 1] = math.sqrt(max(q11 - Lq[k, 1, 0] * Lq[k, 1, 0], 0.0))


ORDERS = (1, 2, 2)  # the forming filters' orders: u, then v and w


@dataclass(frozen=True)
class DrydenTurbulence:
    """Dryden gusts with intensities ``sigma`` (m/s) and scale lengths ``L`` (m) per axis
    ``(u, v, w)``, convected at ``convection_speed`` (m/s, floored; 0: at the airspeed given to
    ``sample``)."""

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

    def speeds(self, n: int, airspeed=None) -> np.ndarray:
        """Convection speed (m/s) at each of ``n`` steps: ``convection_speed`` if it is set, else
        the given ``airspeed`` history (a scalar or ``n`` values), floored for hover."""
        if self.convection_speed > 0:
            return np.full(n, max(self.convection_speed, CONVECTION_SPEED_FLOOR))
        V = np.broadcast_to(np.asarray(0.0 if airspeed is None else airspeed, dtype=float), (n,))
        return np.maximum(V, CONVECTION_SPEED_FLOOR)

    def forming_filters(self, n: int, dt: float, airspeed=None) -> tuple:
        """The exact steps of the three forming filters over ``n`` samples flown at ``airspeed``
        (see ``speeds``): per axis ``(Ad, Lq, c)``, the transitions, the Cholesky factors of
        the step noise and the output row.  No randomness: a batch of seeds computes them once."""
        ds = self.speeds(n, airspeed) * dt
        steps = arrays_in_one_block([(n, m, m) for m in ORDERS for _ in range(2)])  # one allocation: huge pages
        filters = []
        for axis, (sigma, L, m) in enumerate(zip(self.sigma, self.L, ORDERS)):
            Ad, Lq = steps[2 * axis], steps[2 * axis + 1]
            if m == 1:
                _first_order_steps(ds / L, Ad, Lq)
                filters.append((Ad, Lq, np.array([sigma])))
            else:
                _second_order_steps(ds / L, Ad, Lq)
                filters.append((Ad, Lq, sigma * np.array([1.0, math.sqrt(3.0)])))
        return tuple(filters)

    def random_walk_rates(self, mean_from_deg: float = 0.0) -> np.ndarray:
        """The gusts' increments as a random walk, per unit convection speed: ``Q / V`` (3, 3),
        (m/s)^2 per second per m/s, NED, ``u_g`` along the mean wind blowing from ``mean_from_deg``.

        Over times short against ``L / V`` the gusts met at the speed ``V`` change as a random
        walk of rate ``k sigma^2 V / L``, the high-frequency asymptote of the spectra:
        ``Phi_u -> 2 sigma^2 / (pi L Omega^2)`` (``k = 2``) and ``Phi_v,w -> 3 sigma^2 / (pi L Omega^2)``
        (``k = 3``, the numerator ``1 + 3 (L Omega)^2`` of the second-order forms).  What the
        Kalman wind filter assumes of the turbulence (``airshipsim.wind.estimator``)."""
        k = (2.0, 3.0, 3.0)
        return along_mean_wind([factor * sigma**2 / L for factor, sigma, L in zip(k, self.sigma, self.L)],
                               mean_from_deg)

    def covariance(self, mean_from_deg: float = 0.0) -> np.ndarray:
        """The gusts' stationary covariance (3, 3), (m/s)^2, NED."""
        return along_mean_wind([sigma**2 for sigma in self.sigma], mean_from_deg)

    def sample(self, n: int, dt: float, rng: np.random.Generator, mean_from_deg: float = 0.0,
               airspeed=None, filters=None) -> np.ndarray:
        """``n`` gust samples (m/s, NED, shape ``(n, 3)``) at step ``dt``, met along an air path
        flown at ``airspeed`` (m/s, a scalar or one per sample; see ``speeds``), started in the
        stationary distribution.  ``u_g`` lies along the mean wind blowing from ``mean_from_deg``.
        ``filters`` are ``forming_filters`` of the same arguments, if already computed."""
        filters = self.forming_filters(n, dt, airspeed) if filters is None else filters
        # the white noise, the gusts and their NED axes in one block: in huge pages (airshipsim.memory)
        *white, gusts, ned = arrays_in_one_block([(n, Ad.shape[1]) for Ad, _, _ in filters] + [(n, 3), (n, 3)])
        for axis, ((Ad, Lq, c), noise) in enumerate(zip(filters, white)):
            state0 = rng.standard_normal(1) if Ad.shape[1] == 1 else 0.5 * rng.standard_normal(2)
            _run_filter(Ad, Lq, c, state0, standard_normals(rng, out=noise), gusts[:, axis])
        psi = math.radians(mean_from_deg + 180.0)  # direction the mean wind blows towards
        cos_psi, sin_psi = math.cos(psi), math.sin(psi)
        ned[:, 0] = cos_psi * gusts[:, 0] - sin_psi * gusts[:, 1]
        ned[:, 1] = sin_psi * gusts[:, 0] + cos_psi * gusts[:, 1]
        ned[:, 2] = gusts[:, 2]
        return ned


def along_mean_wind(diagonal, mean_from_deg: float) -> np.ndarray:
    """The NED matrix (3, 3) of ``diagonal`` given in the gust axes ``(u_g, v_g, w_g)``: ``u_g``
    along the mean wind blowing from ``mean_from_deg``, ``v_g`` to its right, ``w_g`` down."""
    psi = math.radians(mean_from_deg + 180.0)  # direction the mean wind blows towards
    rotation = np.array([[math.cos(psi), -math.sin(psi), 0.0], [math.sin(psi), math.cos(psi), 0.0], [0.0, 0.0, 1.0]])
    return rotation @ np.diag(diagonal) @ rotation.T


@entry
def _run_filter(Ad, Lq, c, state, white, out):
    """``out[k] = c . s_k``, ``s_{k+1} = Ad_k s_k + Lq_k n_k`` (one matrix of each per step; ``n_k``
    the unit white noise ``white[k]``)."""
    m = state.shape[0]
    s = state.copy()
    nxt = np.empty(m)
    for k in range(out.shape[0]):
        acc = 0.0
        for i in range(m):
            acc += c[i] * s[i]
        out[k] = acc
        for i in range(m):
            v = 0.0
            for j in range(m):
                v += Lq[k, i, j] * white[k, j]
            for j in range(m):
                v += Ad[k, i, j] * s[j]
            nxt[i] = v
        for i in range(m):
            s[i] = nxt[i]
