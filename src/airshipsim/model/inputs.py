"""The plant under a held input: the wrench itself (wrench mode) or the wrench of the ten
actuators on the current state (actuator mode), for the integrators, the loop and the analysis."""

from airshipsim.jit import block
from airshipsim.model.dynamics import air_density, derivative_at_density
from airshipsim.model.propulsion import virtual_inputs, virtual_wrench
from airshipsim.model.state import VELOCITY

WRENCH_MODE, ACTUATOR_MODE = 0, 1
MODES = {"wrench": WRENCH_MODE, "actuator": ACTUATOR_MODE}


@block
def held_input_derivative(P, X, held, mode, W, Xdot):
    """Plant derivative with the held input (the wrench itself, or ``f(u, x)`` in actuator
    mode) in the wind ``W.wind, W.wind_rate, W.air_mass_rate``
    (``airshipsim.sim.integrate.stage_wind``)."""
    held_virtual_inputs(held, mode, W)
    held_virtual_derivative(P, X, air_density(P, X), held, mode, W, Xdot)


@block
def held_virtual_inputs(held, mode, W):
    """In actuator mode, the virtual inputs ``W.nu`` of the held actuators (fixed while they are held)."""
    if mode == ACTUATOR_MODE:
        virtual_inputs(held, W.nu)


@block
def held_virtual_derivative(P, X, rho, held, mode, W, Xdot):
    """``held_input_derivative`` at the air density ``rho`` (kg/m^3) of ``X``, once
    ``held_virtual_inputs`` has put the held actuators' virtual inputs in ``W.nu``: what an
    integrator's stages call, the inputs held over the step (and the density from a series,
    ``airshipsim.model.atmosphere.isa_density_anchored``)."""
    f = held
    if mode == ACTUATOR_MODE:
        virtual_wrench(P, X[VELOCITY], rho, W.nu, W.B, W.f_stage)
        f = W.f_stage
    derivative_at_density(P, X, rho, f, W.wind, W.wind_rate, W.air_mass_rate, Xdot, W)
