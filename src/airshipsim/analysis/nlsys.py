"""The plant as a python-control ``NonlinearIOSystem``.

States: the 13 of the compiled plant, ``u_a, v_a, w_a`` (m/s, air-relative, body axes), ``p, q,
r`` (rad/s), ``N, E, D`` (m) and the quaternion ``q0..q3`` (eq. ``7D-kinematics-1``); inputs:
the wrench ``Fx..Mz`` (N, N m, wrench mode) or the ten actuators (actuator mode: rad, N, rad);
outputs: the states.  The right-hand side is the compiled one (``held_input_derivative``,
eq. ``dinamica:airship:reformulada``), in a steady wind given as the parameters ``wind_N,
wind_E, wind_D`` (m/s, NED); the plant's own parameters (``PlantParams``) are the parameter
``plant``.  ``control.find_operating_point``, ``control.linearize`` and
``control.input_output_response`` work on it.

Its equilibria are not isolated: with zero rates any quaternion's rate is zero, whatever its norm,
and the position's rate does not depend on the position, so ``find_operating_point`` left free
returns a point with a non-unit quaternion, or underground.  ``operating_point`` fixes the
13 states at ``airshipsim.trim``'s and lets python-control solve for the inputs that make the
velocity and the rates steady (docs/model.md, "python-control").  The 12-state linear models of
``airshipsim.linearize`` are this system's on the tangent space of the unit quaternions:
``A12 = T^+ A13 T``, ``B12 = T^+ B13``, with ``T`` (13, 12) ``chart_jacobian``.
"""

import warnings
from collections.abc import Sequence

import control
import numpy as np

from airshipsim.model.airship import ACTUATOR_NAMES, WRENCH_NAMES, Airship, load_airship
from airshipsim.model.dynamics import make_workspace
from airshipsim.model.inputs import MODES, held_input_derivative
from airshipsim.model.state import STATE_NAMES

WIND_PARAMETERS = ("wind_N", "wind_E", "wind_D")


STEADY_DERIVATIVES = list(range(6))  # u_a .. r: the rates held at zero; position and quaternion rates follow
FIXED_TILTS = [6, 7, 8, 9]  # actuator mode: the tilts held at trim (ten inputs, six steady rates)


def operating_point(airspeed: float | None = None, wind_speed: float = 0.0, wind_from_deg: float = 0.0,
                    altitude: float | None = None, mode: str = "wrench", airship: Airship | None = None,
                    grouping: str = "independent") -> control.OperatingPoint:
    """python-control's ``OperatingPoint`` of the trimmed flight.

    ``control.find_operating_point`` on ``to_nlsys`` with the 13 states fixed at the trim's (a
    unit quaternion, the trim's altitude) and the inputs solved for steady velocity and rates (in
    actuator mode the surfaces and thrusts, the tilts held at the trim's).

    Parameters
    ----------
    airspeed, wind_speed, wind_from_deg, altitude, mode, airship, grouping
        As ``airshipsim.trim``'s.

    Returns
    -------
    control.OperatingPoint
        Its ``states`` and ``inputs``; ``result`` is SciPy's, ``trim`` the ``TrimPoint`` it
        started from, ``system`` the system.
    """
    from airshipsim.analysis.trim import trim

    point = trim(airspeed=airspeed, wind_speed=wind_speed, wind_from_deg=wind_from_deg, altitude=altitude,
                 mode=mode, airship=airship, grouping=grouping)
    system = to_nlsys(point.airship, mode, point.wind_ned)
    inputs = point.actuators if mode == "actuator" else point.wrench
    with warnings.catch_warnings():  # python-control counts the fixed states among the degrees of freedom
        warnings.filterwarnings("ignore", "number of constraints", UserWarning)
        op = control.find_operating_point(system, point.X, inputs, state_indices=list(range(13)),
                                          input_indices=FIXED_TILTS if mode == "actuator" else [],
                                          deriv_indices=STEADY_DERIVATIVES, return_result=True)
    op.trim, op.system = point, system
    return op


def to_nlsys(airship: Airship | None = None, mode: str = "wrench", wind_ned: Sequence[float] = (0.0, 0.0, 0.0),
             name: str | None = None) -> control.NonlinearIOSystem:
    """The plant as a python-control nonlinear system (see the module).

    Parameters
    ----------
    airship : Airship, optional
        The airship (default NOAMAY).
    mode : {"wrench", "actuator"}, default ``"wrench"``
        Its inputs: the wrench (6) or the ten actuators.
    wind_ned : array_like, default (0, 0, 0)
        A constant wind (m/s, NED).
    name : str, optional
        The system's name.

    Returns
    -------
    control.NonlinearIOSystem
        13 named states (``u_a .. r, N, E, D, q0 .. q3``), the inputs, the states as outputs.
    """
    if mode not in MODES:
        raise ValueError(f"mode must be 'wrench' or 'actuator', got {mode!r}")
    airship = airship or load_airship()
    kind = MODES[mode]
    W = make_workspace()

    def updfcn(t, x, u, params):
        W.wind[:] = (params["wind_N"], params["wind_E"], params["wind_D"])
        W.wind_rate[:] = 0.0
        W.air_mass_rate[:] = 0.0
        xdot = np.empty(13)
        held_input_derivative(params["plant"], np.ascontiguousarray(x, dtype=float),
                              np.ascontiguousarray(u, dtype=float), kind, W, xdot)
        return xdot

    inputs = ACTUATOR_NAMES if mode == "actuator" else WRENCH_NAMES
    params = {"plant": airship.params, **dict(zip(WIND_PARAMETERS, (float(w) for w in wind_ned)))}
    return control.nlsys(updfcn, None, states=list(STATE_NAMES), inputs=list(inputs), outputs=list(STATE_NAMES),
                         params=params, name=name or f"{airship.name}_{mode}")
