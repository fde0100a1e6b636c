"""International Standard Atmosphere, troposphere (h <= 11 km); physics.md section 6.

``rho = p / (R (T + dT))`` with ``T = T0 - lambda h`` and ``p = p0 (T/T0)^(g/(R lambda))``;
``dT`` is a hot-day offset applied to the temperature only (pressure unchanged).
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


def helium_density(h_m, dT_K=0.0):
    """Density (kg/m^3) of pure helium at ambient pressure and temperature."""
    T = T0_K - LAPSE_K_PER_M * h_m + dT_K
    return isa_pressure(h_m) / (R_HELIUM * T)
