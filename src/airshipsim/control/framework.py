"""The unified framework for a two-block system (section III.B, Tables 1 to 3).

For ``x1_dot = x2``, ``x2_dot = f2(x1, x2) + g2(x1, x2) u`` and a reference ``x1d(t)``:

    z1 = x1 - x1d,  alpha1 = x1d_dot - K1 z1,  z2 = x2 - alpha1 = z1_dot + K1 z1
    sigma = C z1 + z2
    u = g2^+ [ -f2 + alpha1_dot - Lambda1 z1 - C z1_dot - Lambda2 sigma - phi(sigma) ]

One law, four controllers, chosen by gains and the surface (eq. ``LyapGeral``, Table 1):

==========  ===========  ==========  ======================================================
variant     Lambda1      C           phi
==========  ===========  ==========  ======================================================
``bs``      Lambda1      0           0 (no switching)
``smc``     0            0           switching
``bsmc``    Lambda1      0           switching (type 2, Zinober & Rios-Bolivar 1994: sigma = z2)
``bsmc1``   0            C = K1      switching (type 1, Rios-Bolivar 1997: sigma = K1 z1 + z2)
==========  ===========  ==========  ======================================================

``phi(sigma)`` is ``Lambda_s sign(sigma)``, or the smoothing ``sat(sigma) = sigma / (|sigma| + eps)``
of eq. ``suavizacao``, with a fixed gain ``Lambda_s`` or the variable gain
``rho(z) = max|Lambda1 z1| + rho0`` (on every axis) that guarantees reaching and invariance.
"""

from collections.abc import Callable
from dataclasses import dataclass, field
from enum import IntEnum
from typing import NamedTuple

import numpy as np

from airshipsim.jit import block

VARIANTS = ("bs", "smc", "bsmc", "bsmc1")


class SwitchingLaw(IntEnum):
    """How ``phi(sigma)`` is formed."""

    NONE = 0
    SIGN = 1
    SAT = 2


PAPER_GAINS = {  # eq. ``ganha:padrao`` (7 axes: position N, E, D and quaternion q0..q3); the scenario defaults
    "K1": (0.2,) * 7,
    "Lambda1": (0.05,) * 3 + (0.2,) * 4,
    "Lambda2": (0.5,) * 7,
    "Lambda_s": (0.1,) * 3 + (0.2,) * 4,
    "epsilon": 0.1,
    "rho0": 0.1,
}


@dataclass(frozen=True)
class Gains:
    """Diagonal gains of the unified law (vectors of the diagonals) and the switching options.

    ``K1, Lambda1, Lambda2, Lambda_s`` as in eq. ``ganha:padrao``; ``epsilon`` the boundary
    layer of eq. ``suavizacao``; ``variable_gain`` switches ``Lambda_s`` for
    ``rho(z) = max|Lambda1 z1| + rho0``.
    """

    K1: np.ndarray
    Lambda1: np.ndarray
    Lambda2: np.ndarray
    Lambda_s: np.ndarray
    switching: SwitchingLaw = SwitchingLaw.SAT
    epsilon: float = PAPER_GAINS["epsilon"]
    variable_gain: bool = False
    rho0: float = PAPER_GAINS["rho0"]
    C: np.ndarray | None = field(default=None)  # surface weights of bsmc1 (default K1)

    @classmethod
    def paper_defaults(cls, **changes):
        """The paper's gains (``PAPER_GAINS``, eq. ``ganha:padrao``) with ``changes``."""
        values = {key: np.array(value) if isinstance(value, tuple) else value for key, value in PAPER_GAINS.items()}
        values.update(changes)
        return cls(**values)



class LawGains(NamedTuple):
    """The unified gains as one law sees them for one variant (diagonals), compiled-friendly."""

    K1: np.ndarray
    Lambda1: np.ndarray  # zero for smc and bsmc1
    Lambda2: np.ndarray
    C: np.ndarray  # surface weights: zero except for bsmc1
    Lambda_s: np.ndarray
    lyapunov_weight: np.ndarray  # Lambda1 of Table 1's V, and of the variable gain rho(z)
    switching: int  # SwitchingLaw (NONE for bs)
    epsilon: float
    variable_gain: int
    rho0: float
    variant: int  # index in VARIANTS
    reference_acceleration: float  # 1: include x1d_ddot, 0: drop it (the paper's airship law)


def law_gains(gains: Gains, variant: str, reference_acceleration: bool = True) -> LawGains:
    """The gains of ``variant`` (see the module table)."""
    if variant not in VARIANTS:
        raise ValueError(f"unknown controller {variant!r}; expected one of {VARIANTS}")
    K1 = np.asarray(gains.K1, float)
    zero = np.zeros_like(K1)
    C = K1 if gains.C is None else np.asarray(gains.C, float)
    return LawGains(
        K1=K1,
        Lambda1=zero if variant in ("smc", "bsmc1") else np.asarray(gains.Lambda1, float),
        Lambda2=np.asarray(gains.Lambda2, float),
        C=C if variant == "bsmc1" else zero,
        Lambda_s=np.asarray(gains.Lambda_s, float),
        lyapunov_weight=np.asarray(gains.Lambda1, float),
        switching=int(SwitchingLaw.NONE if variant == "bs" else gains.switching),
        epsilon=float(gains.epsilon),
        variable_gain=int(gains.variable_gain and variant != "bs"),
        rho0=float(gains.rho0),
        variant=VARIANTS.index(variant),
        reference_acceleration=1.0 if reference_acceleration else 0.0,
    )


@block
def variable_gain(G, z1):
    """``rho(z) = max_i |Lambda1 z1|_i + rho0`` (section III.B), 0 when the gain is fixed."""
    if not G.variable_gain:
        return 0.0
    rho = 0.0
    for i in range(z1.shape[0]):
        rho = max(rho, abs(G.lyapunov_weight[i] * z1[i]))
    return rho + G.rho0


@block
def switching_value(G, sigma_i, i, rho):
    """``phi_i(sigma)``: ``sign(sigma_i)`` or ``sigma_i / (|sigma_i| + epsilon)`` (eq. ``suavizacao``),
    times ``Lambda_s[i]`` or the variable gain ``rho``."""
    if G.switching == 0:
        return 0.0
    if G.switching == 1:
        shape = 1.0 if sigma_i > 0.0 else (-1.0 if sigma_i < 0.0 else 0.0)
    else:
        shape = sigma_i / (abs(sigma_i) + G.epsilon)
    return (rho if G.variable_gain else G.Lambda_s[i]) * shape


@block
def unified_acceleration(G, z1, z1_dot, sigma, x1d_ddot, out):
    """``x2_dot`` the law asks for, ``alpha1_dot - Lambda1 z1 - C z1_dot - Lambda2 sigma - phi(sigma)``
    with ``alpha1_dot = x1d_ddot - K1 z1_dot`` (``x1d_ddot`` weighted by ``reference_acceleration``)."""
    rho = variable_gain(G, z1)
    for i in range(z1.shape[0]):
        out[i] = (G.reference_acceleration * x1d_ddot[i] - (G.K1[i] + G.C[i]) * z1_dot[i]
                  - G.Lambda1[i] * z1[i] - G.Lambda2[i] * sigma[i] - switching_value(G, sigma[i], i, rho))


@block
def lyapunov_function(G, z1, z1_dot, z2, z2_dot):
    """``(V, V_dot)`` of Table 1 for the variant, on the actual errors and their actual rates
    (so ``V_dot`` shows what the closed loop does, not what the design promises).

    bs, bsmc: ``V = 1/2 z1' Lambda1 z1 + 1/2 z2' z2``; smc: ``V = 1/2 z2' z2``;
    bsmc1: ``V = 1/2 z1' z1 + 1/2 sigma' sigma`` with ``sigma = C z1 + z2``.
    """
    V = 0.0
    V_dot = 0.0
    for i in range(z1.shape[0]):
        if G.variant == 1:  # smc
            V += 0.5 * z2[i] * z2[i]
            V_dot += z2[i] * z2_dot[i]
        elif G.variant == 3:  # bsmc1
            s = G.C[i] * z1[i] + z2[i]
            s_dot = G.C[i] * z1_dot[i] + z2_dot[i]
            V += 0.5 * (z1[i] * z1[i] + s * s)
            V_dot += z1[i] * z1_dot[i] + s * s_dot
        else:
            w = G.lyapunov_weight[i]
            V += 0.5 * (w * z1[i] * z1[i] + z2[i] * z2[i])
            V_dot += w * z1[i] * z1_dot[i] + z2[i] * z2_dot[i]
    return V, V_dot


@dataclass
class TwoBlockLaw:
    """The unified law for a user's own lower-triangular two-block system.

    ``f2(x1, x2, t)`` and ``g2(x1, x2, t)`` give the drift (n,) and input matrix (n, m) of
    ``x2_dot = f2 + g2 u``; ``reference(t)`` returns ``(x1d, x1d_dot, x1d_ddot)``.
    See ``docs/control.md`` for a worked example (a marine surface vessel).
    """

    f2: Callable
    g2: Callable
    gains: Gains
    variant: str = "bsmc"

    def __post_init__(self):
        self.law = law_gains(self.gains, self.variant)

    def errors(self, x1, x2, x1d, x1d_dot):
        """``z1, z1_dot, z2, sigma`` (eq. ``imple:1``-``imple:4``)."""
        z1 = x1 - x1d
        z1_dot = x2 - x1d_dot
        z2 = z1_dot + self.law.K1 * z1
        return z1, z1_dot, z2, self.law.C * z1 + z2

    def __call__(self, t, x1, x2, reference):
        """Control ``u`` and the errors ``(z1, z1_dot, z2, sigma)``."""
        x1d, x1d_dot, x1d_ddot = (np.asarray(r, float) for r in reference(t))
        errors = self.errors(np.asarray(x1, float), np.asarray(x2, float), x1d, x1d_dot)
        z1, z1_dot, _, sigma = errors
        wanted = np.empty_like(z1)
        unified_acceleration(self.law, z1, z1_dot, sigma, x1d_ddot, wanted)
        u = np.linalg.pinv(self.g2(x1, x2, t)) @ (wanted - self.f2(x1, x2, t))
        return u, errors
