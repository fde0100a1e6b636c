"""The law block's variant for a law that is not the paper's: a compiled law called back from
inside the loop (``airshipsim.control.law_callback``, whose contract it is), and the paper's
errors recorded for any outside law.  The loop holds the callback's and the parameters'
addresses (integers), so that one compiled loop of each shape, cached on disk, serves every law: the loop is
the paper's own (``airshipsim.sim.closed_loop.loop_kernel``), with no reference counting and no
per-step call of the step with the loop's tuples (the cost the step API's loop pays).
"""

from airshipsim.control.airship_law import tracking_errors
from airshipsim.control.law_callback import call_law
from airshipsim.jit import block
from airshipsim.model.frames import earth_to_body
from airshipsim.sim.integrate import all_finite

PAPER_LAW = 0  # the address that stands for no callback: the loop flies the paper's law


@block
def errors_for_record(s):
    """``z1, z2, sigma`` of what the loop measured, for the record of a law that is not the
    paper's (eq. ``imple:1``-``imple:4``)."""
    bus, S = s.bus, s.law.work.S
    earth_to_body(bus.eta_hat[3:7], S)
    tracking_errors(s.law.params.gains, bus.x_hat, bus.eta_hat, bus.wind_hat, bus.eta_d, bus.eta_d_dot, S, bus.z1,
                    bus.z1_dot, bus.z2, bus.sigma)


@block
def own_law(s, address, params, t):
    """The law at ``address`` with its parameters at ``params`` on what the loop measured at time
    ``t`` (s): its wrench into ``bus.f_cmd``; returns whether the wrench is finite (a callback
    whose law raised leaves NaN)."""
    bus = s.bus
    call_law(address, params, t, bus.x_hat, bus.eta_hat, bus.wind_hat, bus.eta_d, bus.eta_d_dot, bus.eta_d_ddot, bus.f_cmd)
    return all_finite(bus.f_cmd)

