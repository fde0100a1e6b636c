"""The law contract: what a law from outside the paper's sees and gives back.

A law is either a Python callable ``law(t, m)`` returning the wrench (6 values: ``Fx, Fy, Fz``
in N, ``Mx, My, Mz`` in N m, body axes at the centre of volume) from the ``Measurement``
``m``, flown one step at a time through ``airshipsim.sim.stepper.Simulator``, or a
Numba-compiled function flown inside the compiled loop: a Numba ``law(t, m)`` or a
``CompiledLaw`` with parameters.  Inside the loop a compiled law is reached through a C
callback (``airshipsim.control.law_callback``).  Which laws exist by name is
``airshipsim.control.registry.CONTROLLERS``.
"""

import copy
import weakref
from collections.abc import Callable
from typing import NamedTuple

import numba
import numpy as np
from numba.core.registry import CPUDispatcher


class Measurement(NamedTuple):
    """What a law sees at time ``t``; the arrays are the loop's own, valid until the next step.

    Attributes
    ----------
    t : float
        Time (s).
    x_hat : numpy.ndarray
        (6,) ``u_a, v_a, w_a`` (m/s, body axes, air-relative), ``p, q, r`` (rad/s).
    eta_hat : numpy.ndarray
        (7,) ``N, E, D`` (m), ``q0, q1, q2, q3``.
    wind_hat : numpy.ndarray
        (3,) the estimated wind (m/s, NED).
    eta_d, eta_d_dot, eta_d_ddot : numpy.ndarray
        (7,) the reference position and attitude and their first two derivatives.
    """

    t: float
    x_hat: np.ndarray  # (6,) u_a, v_a, w_a (m/s), p, q, r (rad/s): body axes, air-relative velocity
    eta_hat: np.ndarray  # (7,) N, E, D (m), q0, q1, q2, q3
    wind_hat: np.ndarray  # (3,) estimated wind, NED (m/s)
    eta_d: np.ndarray  # (7,) reference position and attitude
    eta_d_dot: np.ndarray  # (7,)
    eta_d_ddot: np.ndarray  # (7,)


class CompiledLaw(NamedTuple):
    """A Numba-compiled law with parameters, flown inside the compiled loop.

    ``function(t, m, params)`` returns the wrench (6,) and may keep its state in ``params``'
    arrays (an integrator, say).  One compiled ``function`` serves every ``params`` of the same
    types: gains designed per run (the LQR baseline's) cost no compilation.

    Attributes
    ----------
    function : numba dispatcher
        A ``numba.njit`` function ``function(t, m, params)`` returning the wrench (6,).
    params : tuple
        A named tuple of numbers, arrays and tuples of them.
    name : str
        The result's ``controller`` attribute.
    callback : LawCallback, optional
        A C callback of its own (a baseline's, cached on disk); else one is compiled.
    """

    function: object  # a numba.njit function
    params: tuple  # a named tuple of numbers, arrays and tuples of them
    name: str  # the result's controller attribute
    callback: object = None  # a LawCallback of its own (a baseline's, cached on disk); else one is compiled


ControllerLike = str | Callable | CompiledLaw  # what simulate and batch fly: a name, law(t, m) or a CompiledLaw


class LawCallback(NamedTuple):
    """A compiled law's C callback (``SIGNATURE``) and the
    Numba type of the parameters it unpacks."""

    cfunc: object  # a numba.cfunc
    params_type: object


def baseline_law(name: str, function, params: tuple, cfunc) -> CompiledLaw:
    """A baseline's ``CompiledLaw``: ``function(t, m, params)`` with its own C callback
    ``cfunc``, a function of the baseline's module (cached on disk), which reads parameters of
    ``params``' Numba type."""
    return CompiledLaw(function, params, name, LawCallback(cfunc, numba.typeof(params)))


def as_compiled(law) -> "CompiledLaw | None":
    """A ``CompiledLaw`` as it is, a Numba ``law(t, m)`` as one without parameters, any other
    law None."""
    if isinstance(law, CompiledLaw):
        return law
    return CompiledLaw(_with_params(law), (), law.__name__) if isinstance(law, CPUDispatcher) else None


def with_own_state(law):
    """``law`` with its own copy of a ``CompiledLaw``'s parameters (a batch's members each
    start from them, and members flown on threads share no state); any other law as it is."""
    return law._replace(params=copy.deepcopy(law.params)) if isinstance(law, CompiledLaw) else law


_WITH_PARAMS = weakref.WeakKeyDictionary()  # Numba law(t, m) -> the function(t, m, params) that calls it


def _with_params(law):
    """The Numba ``function(t, m, params)`` of a ``law(t, m)`` (its parameters the empty tuple)."""
    function = _WITH_PARAMS.get(law)
    if function is None:
        function = _WITH_PARAMS[law] = numba.njit(lambda t, m, params: law(t, m))
    return function


def law_name(law) -> str:
    """The name a law gives its results."""
    return law.name if isinstance(law, CompiledLaw) else getattr(law, "__name__", "user")
