"""The plant under a held input: the wrench itself (wrench mode) or the wrench of the ten
actuators on the current state (actuator mode), for the integrators, the loop and the analysis."""

from airshipsim.jit import block
from airshipsim.model.dynamics import air_density, plant_derivative
from airshipsim.model.propulsion import actuator_wrench

WRENCH_MODE, ACTUATOR_MODE = 0, 1
MODES = {"wrench": WRENCH_MODE, "actuator": ACTUATOR_MODE}


@block
def held_input_derivative(P, X, held, mode, W, Xdot):
    """Plant derivative with the held input (the wrench itself, or ``f(u, x)`` in actuator
    mode) in the wind ``W.wind, W.wind_rate, W.air_mass_rate``
    (:func:`airshipsim.sim.integrate.stage_wind`)."""
    f = held
    if mode == ACTUATOR_MODE:
        actuator_wrench(P, X[0:6], air_density(P, X), held, W.B, W.nu, W.f_stage)
        f = W.f_stage
    plant_derivative(P, X, f, W.wind, W.wind_rate, W.air_mass_rate, Xdot, W)
