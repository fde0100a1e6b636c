"""Lamb's inertia factors of a prolate spheroid and the virtual masses (physics.md section 2)."""

import math
from typing import NamedTuple


class LambFactors(NamedTuple):
    """Added-mass factors: ``k1`` axial, ``k2`` transverse, ``k_rot`` (k') rotational."""

    k1: float
    k2: float
    k_rot: float


def lamb_factors(fineness: float) -> LambFactors:
    """Lamb's k-factors of a prolate spheroid of fineness ratio ``a/b = fineness > 1``."""
    if fineness <= 1.0:
        raise ValueError(f"fineness ratio must exceed 1 for a prolate spheroid, got {fineness}")
    e = math.sqrt(1.0 - 1.0 / fineness**2)
    log_term = math.log((1.0 + e) / (1.0 - e))
    alpha0 = 2.0 * (1.0 - e**2) / e**3 * (0.5 * log_term - e)
    beta0 = 1.0 / e**2 - (1.0 - e**2) / (2.0 * e**3) * log_term
    k1 = alpha0 / (2.0 - alpha0)
    k2 = beta0 / (2.0 - beta0)
    k_rot = e**4 * (beta0 - alpha0) / ((2.0 - e**2) * (2.0 * e**2 - (2.0 - e**2) * (beta0 - alpha0)))
    return LambFactors(k1, k2, k_rot)


class VirtualMasses(NamedTuple):
    """Diagonal virtual (added) masses at the centre of volume: kg and kg m^2."""

    m_x: float
    m_y: float
    m_z: float
    J_y: float
    J_z: float


def virtual_masses(rho: float, volume: float, length: float, fineness: float) -> VirtualMasses:
    """Virtual masses of the equivalent prolate spheroid of the given volume and length.

    ``m_x = k1 rho V``, ``m_y = m_z = k2 rho V``, ``J_y = J_z = k' I_air`` with
    ``I_air = rho V (a^2 + b^2) / 5`` (physics.md section 2); roll added inertia is zero.
    """
    k = lamb_factors(fineness)
    a = length / 2.0
    b = a / fineness
    mass_air = rho * volume
    inertia_air = mass_air * (a * a + b * b) / 5.0
    return VirtualMasses(k.k1 * mass_air, k.k2 * mass_air, k.k2 * mass_air,
                         k.k_rot * inertia_air, k.k_rot * inertia_air)
