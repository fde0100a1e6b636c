"""How a closed-loop flight ended: its message (the result's ``message`` attribute, from which
``airshipsim.sim.result.exit_status`` reads its ``status``)."""

import math

import numpy as np

from airshipsim.model.state import DOWN, EAST, NORTH
from airshipsim.sim.blocks.ground import GroundParams
from airshipsim.sim.integrate import is_diverged
from airshipsim.sim.open_loop import divergence_message
from airshipsim.sim.result import ExitStatus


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


def ground_message(t: float, X: np.ndarray, X_before: np.ndarray, dt: float, ground: GroundParams) -> str:
    """``touched down ...`` or ``crashed ...`` at time ``t`` (s), the speeds over the last step from
    ``X_before`` to ``X`` (the state rows of the record)."""
    descent = (X[DOWN] - X_before[DOWN]) / dt
    horizontal = math.hypot(X[NORTH] - X_before[NORTH], X[EAST] - X_before[EAST]) / dt
    touched = descent <= ground.landing_speed
    how, into = (ExitStatus.TOUCHED_DOWN, "on") if touched else (ExitStatus.CRASHED, "into")
    return (f"{how.value} {into} the ground at t = {t:.2f} s, descending at {descent:.2f} m/s (landing limit "
            f"{ground.landing_speed:g} m/s) and moving at {horizontal:.2f} m/s over the ground; position "
            f"N={X[NORTH]:.2f} m, E={X[EAST]:.2f} m")
