"""International Standard Atmosphere, troposphere (h <= 11 km); physics.md section 6.

``rho = p / (R (T + dT))`` with ``T = T0 - lambda h`` and ``p = p0 (T/T0)^(g/(R lambda))``;
``dT`` is a hot-day offset applied to the temperature only (pressure unchanged).

Near an altitude whose pressure is known, ``isa_density_anchored`` gives the same density by a
short series instead of an ``exp`` and a ``log``: what the plant's RK4 stages and the law use.
"""

import math

from airshipsim.jit import kernel

T0_K = 288.15  # sea-level temperature, K
P0_PA = 101325.0  # sea-level pressure, Pa
LAPSE_K_PER_M = 0.0065  # temperature lapse rate, K/m
R_AIR = 287.05  # specific gas constant of air, J/(kg K)
R_HELIUM = 2077.1  # specific gas constant of helium, J/(kg K)
G0 = 9.80665  # standard gravity, m/s^2
_PRESSURE_EXPONENT = G0 / (R_AIR * LAPSE_K_PER_M)  # 5.2559


@kernel
def isa_pressure(h_m):
    """Static pressure (Pa) at geometric altitude ``h_m`` (m)."""
    T = T0_K - LAPSE_K_PER_M * h_m
    return P0_PA * math.exp(_PRESSURE_EXPONENT * math.log(T / T0_K))


@kernel
def isa_density(h_m, dT_K=0.0):
    """Air density (kg/m^3) at altitude ``h_m`` (m), temperature offset ``dT_K`` (K)."""
    T = T0_K - LAPSE_K_PER_M * h_m + dT_K
    return isa_pressure(h_m) / (R_AIR * T)


@kernel
def isa_density_anchored(h_m, dT_K, anchor):
    """``isa_density`` ``(h_m, dT_K)`` from the pressure at the altitude of ``anchor``
    (``[h_a, p_a]``: m and Pa, NaN when not yet set): ``p = p_a (1 + e)^c`` with
    ``1 + e = T(h) / T(h_a)`` and ``c = g / (R lambda)``, by its binomial series to ``e^3``.  The
    anchor moves to ``h_m`` (its pressure computed anew) once ``h_m`` is 1 m or more from it.
    ``|e| < 2.3e-5`` within 1 m, where the first term left out (``6.9 e^4``) is below 2e-18 of the
    sum: the density to its rounding, without the ``exp(c log)`` of each call, which was a tenth of
    a closed-loop step.  Where the anchor has just moved it is ``isa_density`` bit for bit."""
    if not abs(h_m - anchor[0]) < 1.0:
        anchor[0] = h_m
        anchor[1] = isa_pressure(h_m)
    e = -LAPSE_K_PER_M * (h_m - anchor[0]) / (T0_K - LAPSE_K_PER_M * anchor[0])
    c = _PRESSURE_EXPONENT
    ratio = 1.0 + e * (c + e * (c * (c - 1.0) / 2.0 + e * (c * (c - 1.0) * (c - 2.0) / 6.0)))
    T = T0_K - LAPSE_K_PER_M * h_m + dT_K
    return anchor[1] * ratio / (R_AIR * T)


def helium_density(h_m, dT_K=0.0):
    """Density (kg/m^3) of pure helium at ambient pressure and temperature."""
    T = T0_K - LAPSE_K_PER_M * h_m + dT_K
    return isa_pressure(h_m) / (R_HELIUM * T)
