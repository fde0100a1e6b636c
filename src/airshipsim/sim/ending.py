"""How a closed-loop flight ended: its message (the result's ``message`` attribute, from which
``airshipsim.sim.result.exit_status`` reads its ``status``)."""

from airshipsim.sim.blocks.ground import ground_message
from airshipsim.sim.integrate import is_diverged
from airshipsim.sim.open_loop import divergence_message


def flight_message(loop, done: int) -> str:
    """``completed``, or where and how the flight of ``loop`` (a drawn
    ``Loop``) that completed ``done`` steps ended: diverged
    (``divergence_message``) or on the ground
    (``ground_message``), its state the record's row ``done``."""
    if done == len(loop.t) - 1:
        return "completed"
    spec, X = loop.spec, loop.record.X[done]
    if is_diverged(X, spec.max_airspeed, spec.max_rate):
        return divergence_message(loop.t[done], X)
    return ground_message(loop.t[done], X, loop.record.X[done - 1], spec.dt, spec.ground.params)
