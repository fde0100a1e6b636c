"""The law block's variant for a law that is not the paper's: a user's compiled law called back
from inside the loop, and the paper's errors recorded for any outside law.

Contract of a user's compiled law inside the loop: a C callback of :data:`SIGNATURE`,
``law(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd)``, the time (s) and
pointers to the loop's signals (:class:`~airshipsim.sim.blocks.signals.Signals`: 6, 7, 3, 7, 7
and 7 values), writing the 6 wrench values (N, N m) into ``f_cmd``.
:func:`airshipsim.sim.stepper.c_callback` makes one of a Numba ``law(t, m)``.  The loop holds
its address (an integer), so that one compiled loop, cached on disk, serves every user's law: the
loop is the paper's own (:func:`airshipsim.sim.closed_loop.fly_steps`), with no reference counting
and no per-step call of the step with the loop's tuples (the cost the step API's loop pays).
"""

import math

from llvmlite import ir
from numba import types
from numba.extending import intrinsic

from airshipsim.control.airship_law import tracking_errors
from airshipsim.jit import block
from airshipsim.model.frames import earth_to_body

SIGNATURE = types.void(types.float64, *[types.CPointer(types.float64)] * 7)
PAPER_LAW = 0  # the address that stands for no callback: the loop flies the paper's law


@intrinsic
def call_law(typingctx, address, t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd):
    """Call the C function at ``address`` (:data:`SIGNATURE`) with ``t`` and the data pointers of
    the seven float64 arrays (C-contiguous, as the loop's signals are)."""
    arrays = (x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd)
    if not isinstance(address, types.Integer) or not all(
            isinstance(a, types.Array) and a.dtype == types.float64 and a.layout == "C" for a in arrays):
        return None

    def codegen(context, builder, signature, args):
        double = ir.DoubleType()
        function = builder.inttoptr(args[0], ir.FunctionType(ir.VoidType(), [double] + [double.as_pointer()] * 7)
                                    .as_pointer())
        pointers = [context.make_array(kind)(context, builder, value).data for kind, value in zip(arrays, args[2:])]
        builder.call(function, [args[1], *pointers])
        return context.get_dummy_value()

    return types.void(address, types.float64, *arrays), codegen


@block
def errors_for_record(s):
    """``z1, z2, sigma`` of what the loop measured, for the record of a law that is not the
    paper's (eq. ``imple:1``-``imple:4``)."""
    bus, S = s.bus, s.LW.S
    earth_to_body(bus.eta_hat[3:7], S)
    tracking_errors(s.G, bus.x_hat, bus.eta_hat, bus.wind_hat, bus.eta_d, bus.eta_d_dot, S, bus.z1, bus.z1_dot,
                    bus.z2, bus.sigma)


@block
def own_law(s, address, t):
    """The user's law at ``address`` on what the loop measured at time ``t`` (s): its wrench into
    ``bus.f_cmd`` and the paper's errors into the record's signals; returns whether the wrench is
    finite (a callback whose law raised leaves NaN)."""
    bus = s.bus
    call_law(address, t, bus.x_hat, bus.eta_hat, bus.wind_hat, bus.eta_d, bus.eta_d_dot, bus.eta_d_ddot, bus.f_cmd)
    for i in range(6):
        if not math.isfinite(bus.f_cmd[i]):
            return False
    errors_for_record(s)
    return True
