"""The SISO n-th order chain of eq. ``PFModel-1-1b`` with BS, BSMC-1 and BSMC-2 (section III.A).

    x_i_dot = x_{i+1} (i < n),   x_n_dot = f_n(x) + g_n(x) u,   y = x_1

Backstepping errors ``z_1 = x_1 - y_d`` and ``z_{i+1} = z_i_dot + k_i z_i + lambda_{i-1} z_{i-1}``
(``lambda_0 = 0``), so that ``z_i_dot = z_{i+1} - k_i z_i - lambda_{i-1} z_{i-1}``: the cross terms
cancel in ``V = 1/2 sum(lambda-weighted z_i^2)`` (Property 1).  Every ``z_i`` is a linear
combination of ``e_j = x_j - y_d^(j-1)``, held as the rows of a lower-triangular matrix: for
``n = 2`` ``z_2 = z1_dot + k1 z1``, for ``n = 3`` ``z_3 = z1_ddot + (k1 + k2) z1_dot + (lambda_1 + k1 k2) z1``.

Last step, by variant:

* ``bs``:    ``z_n_dot = -lambda_{n-1} z_{n-1} - k_n z_n``
* ``bsmc2``: ``sigma = z_n``, ``z_n_dot = -lambda_{n-1} z_{n-1} - k_n z_n - rho sgn(sigma)``;
  reaching needs ``rho > rho_crit = lambda_{n-1} |z_{n-1}|``: with a fixed ``rho`` the errors go
  to the origin like backstepping while ``rho < rho_crit`` and slide once ``rho > rho_crit`` (the
  "dual behaviour"); ``variable_gain`` uses ``rho(t) = rho_crit(t) + rho0``;
* ``bsmc1``: ``sigma = c_1 z_1 + ... + c_{n-1} z_{n-1} + z_n``,
  ``sigma_dot = -k_n sigma - rho sgn(sigma)`` (no ``lambda_{n-1} z_{n-1}`` term).
"""

from dataclasses import dataclass

import numpy as np

SISO_VARIANTS = ("bs", "bsmc1", "bsmc2")


@dataclass
class SISOChain:
    """A chain of order ``n`` with gains ``k`` (n,), cross weights ``lam`` (n-1,), surface
    weights ``c`` (n-1,, bsmc1), switching gain ``rho``, and the plant ``f(x)``, ``g(x)``."""

    n: int
    k: np.ndarray
    lam: np.ndarray
    f: callable
    g: callable
    variant: str = "bsmc2"
    rho: float = 0.5
    c: np.ndarray | None = None
    variable_gain: bool = False
    rho0: float = 0.1

    def __post_init__(self):
        if self.variant not in SISO_VARIANTS:
            raise ValueError(f"unknown SISO variant {self.variant!r}; expected one of {SISO_VARIANTS}")
        self.k, self.lam = np.asarray(self.k, float), np.asarray(self.lam, float)
        if self.k.shape != (self.n,) or self.lam.shape != (self.n - 1,):
            raise ValueError(f"need {self.n} gains k and {self.n - 1} weights lam")
        self.rows = self.error_rows()
        self.c = np.ones(self.n - 1) if self.c is None else np.asarray(self.c, float)

    def error_rows(self) -> np.ndarray:
        """``R`` (n, n), lower triangular with unit diagonal: ``z = R e``."""
        R = np.zeros((self.n, self.n))
        R[0, 0] = 1.0
        for i in range(self.n - 1):  # R[i + 1] = shift(R[i]) + k_i R[i] + lam_{i-1} R[i - 1]
            R[i + 1, 1:] = R[i, :-1]
            R[i + 1] += self.k[i] * R[i]
            if i > 0:
                R[i + 1] += self.lam[i - 1] * R[i - 1]
        return R

    def errors(self, x, yd):
        """``z`` (n,) from the state and the reference derivatives ``yd = [y_d, y_d', ..., y_d^(n)]``."""
        e = np.asarray(x, float) - np.asarray(yd[: self.n], float)
        return self.rows @ e

    def sliding_variable(self, z):
        return z[-1] + (self.c @ z[:-1] if self.variant == "bsmc1" else 0.0)

    def critical_gain(self, z):
        """``rho_crit = lambda_{n-1} |z_{n-1}|`` of BSMC-2."""
        return self.lam[-1] * abs(z[-2])

    def control(self, x, yd):
        """Input ``u`` for state ``x`` (n,) and reference derivatives ``yd`` (n+1,)."""
        x = np.asarray(x, float)
        z = self.errors(x, yd)
        e = x - np.asarray(yd[: self.n], float)
        zn_dot_known = self.rows[-1, :-1] @ e[1:]  # e_j_dot = e_{j+1} for j < n
        sigma = self.sliding_variable(z)
        rho = self.critical_gain(z) + self.rho0 if self.variable_gain else self.rho
        if self.variant == "bs":
            target = -self.lam[-1] * z[-2] - self.k[-1] * z[-1]
        elif self.variant == "bsmc2":
            target = -self.lam[-1] * z[-2] - self.k[-1] * z[-1] - rho * np.sign(sigma)
        else:  # sigma_dot = c . z_dot[:-1] + z_n_dot = -k_n sigma - rho sgn(sigma)
            z_dot_head = self._z_dot_head(z)
            target = -self.k[-1] * sigma - rho * np.sign(sigma) - self.c @ z_dot_head
        # z_n_dot = zn_dot_known + R[n-1, n-1] e_n_dot, R[n-1, n-1] = 1, e_n_dot = f + g u - y_d^(n)
        return (target - zn_dot_known - self.f(x) + yd[self.n]) / self.g(x)

    def _z_dot_head(self, z):
        """``z_i_dot`` for ``i < n`` from the recursion."""
        out = np.empty(self.n - 1)
        for i in range(self.n - 1):
            out[i] = z[i + 1] - self.k[i] * z[i] - (self.lam[i - 1] * z[i - 1] if i > 0 else 0.0)
        return out

    def simulate(self, x0, t_end, dt=1e-3, reference=None):
        """Fixed-step RK4 with the control held over each step; returns ``t, x, z, sigma``.

        ``reference(t)`` returns ``[y_d, ..., y_d^(n)]``; regulation to zero by default.
        """
        reference = reference or (lambda t: np.zeros(self.n + 1))
        steps = int(round(t_end / dt))
        t = dt * np.arange(steps + 1)
        x = np.empty((steps + 1, self.n))
        x[0] = x0

        def rhs(state, u):
            return np.concatenate([state[1:], [self.f(state) + self.g(state) * u]])

        for i in range(steps):
            u = self.control(x[i], reference(t[i]))
            k1 = rhs(x[i], u)
            k2 = rhs(x[i] + 0.5 * dt * k1, u)
            k3 = rhs(x[i] + 0.5 * dt * k2, u)
            k4 = rhs(x[i] + dt * k3, u)
            x[i + 1] = x[i] + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        z = np.array([self.errors(xi, reference(ti)) for xi, ti in zip(x, t)])
        sigma = np.array([self.sliding_variable(zi) for zi in z])
        return t, x, z, sigma
