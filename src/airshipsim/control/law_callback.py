"""The C side of the law contract: a compiled law called back from inside the compiled loop.

Contract of a compiled law inside the loop: a C callback of ``SIGNATURE``,
``law(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd, params)``, the time (s),
pointers to the loop's signals (6, 7, 3, 7, 7 and 7 values, ``Measurement``)
and the address of the law's parameters, writing the 6 wrench values (N, N m) into ``f_cmd``.
The parameters (gains, an integrator's state) reach the callback as words
(``airshipsim.callbacks.pack_params``), its arrays the caller's own (a law's state written in
them persists).
``law_callback`` makes the callback of a Numba ``law(t, m)`` or of a ``CompiledLaw``; a
baseline brings its own, cached on disk, whose body is ``baseline_step``.  The loop holds the
two addresses (integers), so that one compiled loop, cached on disk, serves every law.
"""

import numba
import numpy as np
from numba import types

from airshipsim.callbacks import call_at, signal, unpack_params
from airshipsim.control.law_contract import CompiledLaw, LawCallback, Measurement
from airshipsim.jit import block

SIGNATURE = types.void(types.float64, *[types.CPointer(types.float64)] * 7, types.voidptr)


@block
def call_law(address, params, t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd):
    """Call the law's C function at ``address`` (``SIGNATURE``) with ``t`` (s), the loop's
    signals and the address ``params`` of its parameters: its wrench into ``f_cmd``."""
    call_at(address, params, (t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd))


_CALLBACKS = {}  # (function, parameters' Numba type) -> LawCallback, compiled once per process


def law_callback(law: CompiledLaw) -> LawCallback:
    """The C callback of ``law``: its own (a baseline's, cached on disk), or one that calls
    ``law.function`` with the measurement and the parameters it unpacks and writes its 6 values;
    a law that raises leaves NaN (the exception is not lost: the step API calls the law
    again from Python at that step).  Compiled once per function, parameters' type and process
    (not cached on disk: the cache's index would name the user's module)."""
    if law.callback is not None:
        return law.callback
    kind = numba.typeof(law.params)
    key = (law.function, kind)
    if key not in _CALLBACKS:
        _CALLBACKS[key] = LawCallback(_compile_callback(law.function, kind), kind)
    return _CALLBACKS[key]


def _compile_callback(function, kind):
    @numba.cfunc(SIGNATURE)
    def callback(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd, params):
        signal(f_cmd, 6)[:] = np.nan
        try:
            wrench = function(t, measured(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot),
                              unpack_params(params, kind))
        except Exception:  # noqa: BLE001 - the NaN tells the loop; the step API raises it again
            return
        give_wrench(wrench, f_cmd)

    return callback


@block
def measured(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot):
    """The ``Measurement`` at time ``t`` (s) of a law's C callback, from the pointers to the
    loop's signals it is given (``SIGNATURE``)."""
    return Measurement(t, signal(x_hat, 6), signal(eta_hat, 7), signal(wind_hat, 3), signal(eta_d, 7),
                       signal(eta_d_dot, 7), signal(eta_d_ddot, 7))


@block
def give_wrench(wrench, f_cmd):
    """The 6 values of ``wrench`` into the callback's ``f_cmd`` pointer."""
    f = signal(f_cmd, 6)
    for i in range(6):
        f[i] = wrench[i]


@block
def baseline_step(into, kind, t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd, params):
    """The body of a baseline's C callback: ``into(m, p)`` writes the wrench of the measurement
    into ``p.out``, ``p`` the parameters of Numba type ``kind`` at ``params``."""
    p = unpack_params(params, kind)
    into(measured(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot), p)
    give_wrench(p.out, f_cmd)
