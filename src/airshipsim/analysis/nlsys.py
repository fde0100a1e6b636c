"""The plant as a python-control ``NonlinearIOSystem``.

States: the 13 of the compiled plant, ``u_a, v_a, w_a`` (m/s, air-relative, body axes), ``p, q,
r`` (rad/s), ``N, E, D`` (m) and the quaternion ``q0..q3`` (eq. ``7D-kinematics-1``); inputs:
the wrench ``Fx..Mz`` (N, N m, wrench mode) or the ten actuators (actuator mode: rad, N, rad);
outputs: the states.  The right-hand side is the compiled one (:func:`held_input_derivative`,
eq. ``dinamica:airship:reformulada``), in a steady wind given as the parameters ``wind_N,
wind_E, wind_D`` (m/s, NED); the plant's own parameters (:class:`PlantParams`) are the parameter
``plant``.  ``control.find_operating_point``, ``control.linearize`` and
``control.input_output_response`` work on it.
"""

import control
import numpy as np

from airshipsim.model.airship import ACTUATOR_NAMES, WRENCH_NAMES, load_airship
from airshipsim.model.dynamics import STATE_NAMES, make_workspace
from airshipsim.model.inputs import MODES, held_input_derivative

WIND_PARAMETERS = ("wind_N", "wind_E", "wind_D")


def to_nlsys(airship=None, mode: str = "wrench", wind_ned=(0.0, 0.0, 0.0), name: str | None = None):
    """The plant of ``airship`` (default NOAMAY) in ``mode`` (``"wrench"`` or ``"actuator"``) as a
    ``control.NonlinearIOSystem`` with named states, inputs and outputs (see the module)."""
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
