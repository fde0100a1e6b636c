"""The gains a tuner may search, per controller, beside the gains tables of ``sim/scenario.py``
(``[controller]``, ``[controller.pid]``, ``[controller.lqr]``): each a name, a range (log-uniform
where a gain spans decades), and the scenario keys a value sets, with the constraints the law's
theory puts on them (``check_ranges``).

The paper's law searches its diagonal gain matrices by block, the position block (N, E, D) and
the attitude block (q0..q3), as eq. ``ganha:padrao`` sets them: BS ``K1, Lambda1, Lambda2`` (its
``Lambda_s`` is 0), SMC ``K1, Lambda2, Lambda_s, epsilon`` (no ``Lambda1 z1`` term), BSMC all of
them.  Every range spans the paper's value a decade or more either way.
"""

import math
from typing import NamedTuple

from airshipsim.io.errors import InputError

POSITION, ATTITUDE = 3, 4  # the blocks of the 7-axis diagonal gains (N, E, D and q0..q3)
G = 9.80665  # m/s^2


class Gain(NamedTuple):
    name: str
    low: float
    high: float
    log: bool
    unit: str
    meaning: str


def _blocks(symbol, low, high, unit):
    return [Gain(f"{symbol}_position", low[0], high[0], True, unit, f"{symbol} on N, E, D"),
            Gain(f"{symbol}_attitude", low[1], high[1], True, unit, f"{symbol} on q0..q3")]


K1 = _blocks("K1", (0.02, 0.02), (2.0, 2.0), "1/s")
LAMBDA1 = _blocks("Lambda1", (0.005, 0.02), (0.5, 2.0), "1/s^2")
LAMBDA2 = _blocks("Lambda2", (0.05, 0.05), (5.0, 5.0), "1/s")
LAMBDA_S = _blocks("Lambda_s", (0.01, 0.02), (1.0, 2.0), "m/s^2 or 1/s^2")
EPSILON = [Gain("epsilon", 0.01, 1.0, True, "m/s or 1/s", "boundary layer of the sat smoothing")]

SPACES = {
    "bs": K1 + LAMBDA1 + LAMBDA2,
    "smc": K1 + LAMBDA2 + LAMBDA_S + EPSILON,
    "bsmc": K1 + LAMBDA1 + LAMBDA2 + LAMBDA_S + EPSILON,
    "bsmc1": K1 + LAMBDA2 + LAMBDA_S + EPSILON,
    "pid": [Gain("position_gain", 0.02, 2.0, True, "1/s", "position error to velocity command"),
            Gain("velocity_gain", 4.0, 400.0, True, "N s/m", "velocity error to force"),
            Gain("velocity_integral", 0.4, 40.0, True, "N/m", "integral of the velocity error to force"),
            Gain("attitude_scale", 0.1, 10.0, True, "1", "factor on the default attitude gains"),
            Gain("rate_scale", 0.1, 10.0, True, "1", "factor on the default rate gains")],
    "lqr": [Gain("max_velocity_error", 0.1, 10.0, True, "m/s", "Bryson's largest velocity error"),
            Gain("max_rate_error", 0.02, 2.0, True, "rad/s", "Bryson's largest rate error"),
            Gain("max_position_error", 0.5, 50.0, True, "m", "Bryson's largest position error"),
            Gain("max_angle_error", 0.02, 2.0, True, "rad", "Bryson's largest attitude error")],
}
PID_ATTITUDE, PID_RATE = (20.0, 200.0, 60.0), (40.0, 400.0, 200.0)  # [controller.pid]'s defaults, scaled


SWITCHING_MARGIN = 1.5  # the declared Lambda_s range starts at least this far above the disturbance bound


def space(controller: str, ranges: dict | None = None, bound: float = 0.0) -> list[Gain]:
    """The gains of ``controller`` with ``ranges`` (``{name: (low, high)}``) over the declared ones;
    the declared range of ``Lambda_s_position`` starts ``SWITCHING_MARGIN`` times above the
    disturbance ``bound`` (m/s^2) where the declared low end is below (a range given in ``ranges``
    is checked, ``check_ranges``, not moved)."""
    if controller not in SPACES:
        raise InputError(f"controller {controller!r}: no search space; expected one of {', '.join(SPACES)}")
    gains = {g.name: g for g in SPACES[controller]}
    switching = gains.get("Lambda_s_position")
    if switching is not None and switching.low <= SWITCHING_MARGIN * bound:
        gains[switching.name] = switching._replace(low=SWITCHING_MARGIN * bound)
    for name, (low, high) in (ranges or {}).items():
        if name not in gains:
            raise InputError(f"--range {name}: not a gain of {controller} (its gains: {', '.join(gains)})")
        gains[name] = gains[name]._replace(low=float(low), high=float(high))
    return list(gains.values())


def disturbance_bound(scenario, airship) -> float:
    """The matched disturbance the switching gain must dominate on the position block (m/s^2): the
    law's buoyancy error ``controller.model_error.weighting_mass`` (kg) times g over the heave
    mass ``M[2, 2]`` (rigid and added, kg); the sliding surface is reached and kept only if
    ``Lambda_s`` exceeds it (the reaching condition of the unified framework)."""
    return abs(scenario.controller.model_error.weighting_mass) * G / float(airship.params.M[2, 2])


def check_ranges(controller: str, gains: list[Gain], bound: float) -> None:
    """The theory's constraints on a search space, before any trial flies: every range ordered and
    finite; the paper's gains positive (positive definite diagonal matrices); a switching law's
    ``Lambda_s`` on the position block above the disturbance bound over its whole range."""
    for g in gains:
        if not (math.isfinite(g.low) and math.isfinite(g.high) and g.low < g.high):
            raise InputError(f"--range {g.name} = {g.low:g}:{g.high:g}: expected finite LOW < HIGH")
        if g.low <= 0:
            raise InputError(f"--range {g.name} = {g.low:g}:{g.high:g}: the gain must stay positive "
                             "(positive definite gain matrices; log-uniform ranges)")
    switching = {g.name: g for g in gains}.get("Lambda_s_position")
    if switching is not None and switching.low <= bound:
        raise InputError(f"--range Lambda_s_position = {switching.low:g}:{switching.high:g}: the switching gain "
                         f"must exceed the disturbance bound {bound:.3g} m/s^2 (the law's buoyancy error over the "
                         f"heave mass) over its whole range; its low end must be above it ({controller})")


def overrides(controller: str, values: dict) -> dict:
    """The scenario keys (dotted) that the gains ``values`` (``{name: value}``) set."""
    if controller == "pid":
        keys = {f"controller.pid.{k}": v for k, v in values.items() if not k.endswith("_scale")}
        if "attitude_scale" in values:
            keys["controller.pid.attitude_gain"] = [values["attitude_scale"] * g for g in PID_ATTITUDE]
        if "rate_scale" in values:
            keys["controller.pid.rate_gain"] = [values["rate_scale"] * g for g in PID_RATE]
        return keys
    if controller == "lqr":
        return {f"controller.lqr.{k}": v for k, v in values.items()}
    keys = {}
    for symbol in ("K1", "Lambda1", "Lambda2", "Lambda_s"):
        if f"{symbol}_position" in values:
            keys[f"controller.{symbol}"] = ([values[f"{symbol}_position"]] * POSITION
                                            + [values[f"{symbol}_attitude"]] * ATTITUDE)
    if "epsilon" in values:
        keys["controller.epsilon"] = values["epsilon"]
    return keys


def current(controller: str, scenario) -> dict:
    """The values of the searched gains in ``scenario`` (the paper's, or the scenario's own)."""
    c = scenario.controller
    if controller == "pid":
        pid = c.gains_of("pid")
        return {"position_gain": pid.position_gain, "velocity_gain": pid.velocity_gain,
                "velocity_integral": pid.velocity_integral,
                "attitude_scale": pid.attitude_gain[0] / PID_ATTITUDE[0], "rate_scale": pid.rate_gain[0] / PID_RATE[0]}
    if controller == "lqr":
        lqr = c.gains_of("lqr")
        return {g.name: getattr(lqr, g.name) for g in SPACES["lqr"]}
    values = {}
    for g in SPACES[controller]:
        symbol, _, block = g.name.rpartition("_")
        values[g.name] = c.epsilon if g.name == "epsilon" else getattr(c, symbol)[0 if block == "position" else POSITION]
    return values
