"""The reference block: the desired position and attitude ``eta_d`` and its derivatives.

Kinds (``mission.kind``):

* ``positioning`` (``CIRCLE``): the nearest point of the virtual circle around the target,
  the nose towards it (``airshipsim.guidance.positioning.circle_reference``), at rest;
* ``mission-3d``, ``velocity``, ``hold`` (``SAMPLED_PATH``): a reference sampled before the
  flight at half steps (``airshipsim.guidance``), with a heading law (``mission.heading``):
  the path's own, the crab or the least crab (``crab_heading``).

Contract: ``reference_at`` writes ``eta_d``, ``eta_d_dot``, ``eta_d_ddot`` of the
``Signals`` from the measured (or, within continuous RK4
stages, the true) pose; ``follow_wind`` keeps the crab heading's low-passed wind in
``ReferenceWork``, from the start ``start_crab_wind`` gives it.  Records ``eta_ref`` and ``v_ref`` (``record_reference``).
"""

import math
from typing import Annotated, Literal, NamedTuple

import numpy as np
from pydantic import BeforeValidator, SerializeAsAny

from airshipsim.guidance.mission import MissionGeometry, mission_3d
from airshipsim.guidance.paths import hold_point, straight_line
from airshipsim.guidance.positioning import circle_reference
from airshipsim.io.errors import InputError
from airshipsim.io.tables import Strict, key, key_error, within
from airshipsim.jit import block
from airshipsim.model.allocation import wrench_reach
from airshipsim.model.ranges import MAX_ANGLE_DEG, MAX_DISTANCE, MAX_WIND
from airshipsim.sim.blocks.context import BuildContext
from airshipsim.sim.integrate import copy_into, wrap_angle

CIRCLE, SAMPLED_PATH = 0, 1
HEADING_PATH, HEADING_CRAB, HEADING_LEAST_CRAB = 0, 1, 2  # ReferenceParams.crab
HEADINGS = {"path": HEADING_PATH, "crab": HEADING_CRAB, "least-crab": HEADING_LEAST_CRAB}  # mission.heading
CRAB_WIND_TIME_CONSTANT = 5.0  # s: the crab heading follows the wind estimate low-passed over this time
MAX_TURN_SIDESLIP = 0.26  # rad (15 deg): the turn sideslip of the crab heading is clipped here


class ReferenceParams(NamedTuple):
    kind: int  # CIRCLE or SAMPLED_PATH
    target: np.ndarray  # (3,) NED point of interest (positioning)
    radius: float  # m, virtual circle
    eta: np.ndarray  # (2n + 1, 7) sampled reference at half steps (path tracking)
    eta_dot: np.ndarray
    eta_ddot: np.ndarray
    crab: int  # HEADING_PATH, HEADING_CRAB or HEADING_LEAST_CRAB of a sampled path (crab_heading)
    crab_decay: float  # exp(-dt / tau) of the low-pass filter on the wind the crab heading uses
    turn_gain: float  # M_yy / (1/2 rho dY/dbeta), m: turn sideslip = turn_gain a_lat / |v_a|^2 (rad)
    sideslip_gain: float  # share Fy_max / (1/2 rho dY/dbeta), m^2/s^2: least-crab sideslip limit |v_a|^-2 (rad)
    sideslip_floor: float  # rad, share (Fy reach / V^2) / (1/2 rho dY/dbeta): the rudders' part of that limit


class ReferenceWork(NamedTuple):
    crab_wind: np.ndarray  # (3,) low-passed wind estimate of the crab heading, NED (m/s)


def side_force_slope(airship) -> float:
    """``1/2 rho dY/dbeta`` (N per rad per (m/s)^2): the side force per radian of sideslip and unit
    ``qbar`` is ``2 (potential_area + fin_lift)`` (hull potential flow and the two vertical fins,
    linear terms of ``airshipsim.model.aerodynamics.aerodynamic_wrench``)."""
    P = airship.params
    return float(0.5 * airship.rho_ref * 2.0 * (P.potential_area + P.fin_lift))


def turn_gain(airship) -> float:
    """``M_yy / (1/2 rho dY/dbeta)`` (m) of the crab heading's turn sideslip."""
    return float(airship.params.M[1, 1] / side_force_slope(airship))


def sideslip_limits(airship, share, actuators: bool) -> tuple[float, float]:
    """``(sideslip_gain, sideslip_floor)`` of the least-crab heading, whose largest sideslip is
    ``sideslip_gain / |v_a|^2 + sideslip_floor`` (rad): where the linear side force
    ``1/2 rho dY/dbeta beta |v_a|^2`` is ``share`` of the Fy limit.

    The paper's fixed limit (``actuators`` false) gives ``share Fy_max / (1/2 rho dY/dbeta)`` (m^2/s^2)
    and no floor.  On the airship's own actuators Fy comes from the rudders alone, whose reach
    grows as ``|v_a|^2`` (``wrench_reach`` at 1 m/s): the limit is
    then the constant ``share (Fy reach at 1 m/s) / (1/2 rho dY/dbeta)``, 2.7 deg for NOAMAY at one
    half, so that the nose is kept close to the air velocity at every speed."""
    if not actuators:
        return float(share * airship.params.wrench_max[1] / side_force_slope(airship)), 0.0
    P = airship.params
    reach_per_speed2 = wrench_reach(P, np.array([1.0, 0, 0, 0, 0, 0]), airship.rho_ref)[1]
    return 0.0, float(share * reach_per_speed2 / side_force_slope(airship))


def _mission_3d(scenario, target, dt, duration):
    geometry = MissionGeometry(radius=scenario.mission.turn_radius)
    if duration < geometry.duration - 0.5 * dt and not scenario.mission.partial:
        raise InputError(f"scenario {scenario.name}: key 'simulation.duration' = {duration:g} s stops the 3-D "
                         f"mission ({geometry.duration:.1f} s) mid-flight; fly at least that long or set "
                         "mission.partial = true")
    return mission_3d(dt, scenario.wind.from_deg, geometry, t_end=duration)


def _velocity(scenario, target, dt, duration):
    return straight_line(dt, duration, target, scenario.mission.velocity)


def _hold(scenario, target, dt, duration):
    return hold_point(dt, duration, target, math.radians(scenario.mission.heading_deg))


# mission.kind -> its reference sampled before the flight, (scenario, target NED, dt, duration) -> SampledReference
# (the registry of sampled missions; "positioning" is the CIRCLE computed in flight)
SAMPLED_MISSIONS = {"mission-3d": _mission_3d, "velocity": _velocity, "hold": _hold}


def mission_kinds() -> tuple[str, ...]:
    """Every ``mission.kind`` a scenario may name: ``positioning`` (computed in flight) and the
    sampled missions (``SAMPLED_MISSIONS``, with those ``register_mission`` added)."""
    return ("positioning", *SAMPLED_MISSIONS)


def register_mission(kind: str, sample):
    """Add the mission ``kind`` (a scenario's ``mission.kind``) from outside the package.

    Parameters
    ----------
    kind : str
        Its name, not yet taken.
    sample : callable
        ``sample(scenario, target, dt, duration)`` returning its reference sampled at half steps
        from 0 to ``duration`` s (a ``guidance.paths.SampledReference``: ``half_step_times`` and
        ``assemble`` build one), ``target`` the NED point of ``mission.target`` (m).  It is flown
        like the bundled paths, with the heading law of ``mission.heading``.
    """
    if kind in mission_kinds():
        raise ValueError(f"a mission kind named {kind!r} is already registered")
    SAMPLED_MISSIONS[kind] = sample


def resolved_heading(heading: str, on_actuators: bool) -> str:
    """``mission.heading``, with ``"auto"`` resolved: the least crab under the paper's fixed
    limits (its 30 N of Fy at every speed holds the nose on the path), the crab on the
    actuators' reach, whose Fy (the rudders') vanishes at low airspeed and gives a quarter of the
    turns' lateral acceleration at 5 m/s: the airship then turns on its hull's side force
    (docs/results.md, "The 3-D mission on its own actuators")."""
    if heading != "auto":
        return heading
    return "crab" if on_actuators else "least-crab"


def make(table: "MissionBase", context: BuildContext) -> tuple[ReferenceParams, ReferenceWork]:
    """The reference of the ``[mission]`` ``table`` over the ``context.n`` steps of
    ``context.dt`` seconds (sampled once, for the airship of ``context`` and the heading law of
    the ``[actuation]`` table's actuators), and its work (the block's contract,
    ``sim/blocks/context.py``; ``start_crab_wind`` gives it its start)."""
    m, dt, n, airship = table, context.dt, context.n, context.airship
    target = np.array([m.target[0], m.target[1], -m.target[2]])
    on_actuators = context.scenario.actuation.on_actuators
    heading, share = (m.heading, m.sideslip_force_share) if m.kind != "positioning" else ("path", 0.5)
    crab = (HEADINGS[resolved_heading(heading, on_actuators)], math.exp(-dt / CRAB_WIND_TIME_CONSTANT),
            turn_gain(airship), *sideslip_limits(airship, share, on_actuators))
    work = ReferenceWork(np.zeros(3))
    if m.kind == "positioning":  # the circle has no heading law (the crab's numbers are unused)
        empty = np.zeros((1, 7))
        return ReferenceParams(CIRCLE, target, m.radius, empty, empty, empty, 0, *crab[1:]), work
    ref = SAMPLED_MISSIONS[m.kind](context.scenario, target, dt, n * dt)
    return ReferenceParams(SAMPLED_PATH, target, 0.0, np.ascontiguousarray(ref.eta),  # no virtual circle
                           np.ascontiguousarray(ref.eta_dot), np.ascontiguousarray(ref.eta_ddot), *crab), work


def reference_velocity(reference_params: ReferenceParams, m: int) -> np.ndarray:
    """Reference ground velocity ``v_d`` (m/s, NED) at the ``m`` step boundaries (0 for positioning)."""
    if reference_params.kind == CIRCLE:
        return np.zeros((m, 3))
    return reference_params.eta_dot[::2, 0:3][:m]


@block
def reference_at(reference_params, half_index, eta, heading, bus, reference_work):
    """Fill the reference at half-step ``half_index`` for the pose ``eta``; returns the heading
    (rad: the circle's, held near the target)."""
    if reference_params.kind == CIRCLE:
        for i in range(7):
            bus.eta_d_dot[i] = 0.0
            bus.eta_d_ddot[i] = 0.0
        return circle_reference(reference_params.target, reference_params.radius, eta, heading, bus.eta_d)
    elif reference_params.kind == SAMPLED_PATH:
        for i in range(7):
            bus.eta_d[i] = reference_params.eta[half_index, i]
            bus.eta_d_dot[i] = reference_params.eta_dot[half_index, i]
            bus.eta_d_ddot[i] = reference_params.eta_ddot[half_index, i]
        if reference_params.crab:
            crab_heading(reference_params, bus, reference_work)
    return heading


@block
def start_crab_wind(estimated, w_est, wind_true, reference_work):
    """At a flight's start: the crab heading's low-passed wind starts at the wind the law is
    given, the estimator's initial estimate ``w_est`` if ``estimated``, else the true wind
    ``wind_true`` (NED, m/s)."""
    for i in range(3):
        reference_work.crab_wind[i] = w_est[i] if estimated else wind_true[i]


@block
def follow_wind(reference_params, bus, reference_work):
    """Low-pass the wind estimate into ``reference_work.crab_wind`` (time constant
    ``CRAB_WIND_TIME_CONSTANT``), for the crab headings."""
    if reference_params.crab:
        for i in range(3):
            lagging = reference_work.crab_wind[i] - bus.wind_hat[i]
            reference_work.crab_wind[i] = bus.wind_hat[i] + reference_params.crab_decay * lagging


@block
def crab_heading(reference_params, bus, reference_work):
    """Crab: a level attitude whose nose points along the reference air velocity ``v_a = v_d -
    w_hat`` (horizontal; ``w_hat`` the wind estimate low-passed in ``reference_work.crab_wind``), so that the
    wind met, mean and slow gusts, needs no side force, turned into the turn by the sideslip
    ``delta = turn_gain a_lat / |v_a|^2`` whose hull and fin side force gives the reference's
    lateral acceleration ``a_lat`` (a coordinated turn; clipped at ``MAX_TURN_SIDESLIP``).

    Least crab: the nose stays on the path (the paper's reference, the turns flown on Fy) unless
    its sideslip from ``v_a``, ``psi_path - psi_a``, exceeds ``beta_max = sideslip_gain / |v_a|^2 +
    sideslip_floor`` (``sideslip_limits``), the sideslip whose linear hull and fin side force
    is the stated share of the Fy limit (the paper's, or the actuators' reach); beyond,
    the nose turns into the wind just enough to keep ``beta_max``.

    Off the path heading the reference attitude is a slowly moving set point (its rates are left
    at 0).  Below 1 m/s of reference air velocity the sampled heading is kept."""
    va_n = bus.eta_d_dot[0] - reference_work.crab_wind[0]
    va_e = bus.eta_d_dot[1] - reference_work.crab_wind[1]
    speed2 = va_n * va_n + va_e * va_e
    if speed2 < 1.0:
        return
    psi_a = math.atan2(va_e, va_n)
    if reference_params.crab == HEADING_LEAST_CRAB:
        beta = wrap_angle(2.0 * math.atan2(bus.eta_d[6], bus.eta_d[3]) - psi_a)
        beta_max = reference_params.sideslip_gain / speed2 + reference_params.sideslip_floor
        if abs(beta) <= beta_max:
            return
        psi = psi_a + math.copysign(beta_max, beta)
    else:
        a_lat = -math.sin(psi_a) * bus.eta_d_ddot[0] + math.cos(psi_a) * bus.eta_d_ddot[1]
        psi = psi_a + min(max(reference_params.turn_gain * a_lat / speed2, -MAX_TURN_SIDESLIP), MAX_TURN_SIDESLIP)
    bus.eta_d[3] = math.cos(0.5 * psi)
    bus.eta_d[4] = 0.0
    bus.eta_d[5] = 0.0
    bus.eta_d[6] = math.sin(0.5 * psi)
    for i in range(3, 7):
        bus.eta_d_dot[i] = 0.0
        bus.eta_d_ddot[i] = 0.0


@block
def record_reference(k, bus, rec):
    """The reference's record fields at step ``k``."""
    copy_into(bus.eta_d, rec.eta_ref[k])
    copy_into(bus.eta_d_dot[0:3], rec.v_ref[k])


# the [mission] table: one table per kind

class MissionBase(Strict):
    """What every ``[mission]`` has: its kind, which selects its table (``MISSION_TABLES``), and its
    target."""

    kind: str = key(..., "", "`positioning` on a virtual circle, the paper's 3-D mission (`mission-3d`), `velocity` "
                    "tracking, `hold` a point, or a kind added with sim/blocks/reference.py::register_mission; "
                    "each kind has its own keys")
    target: list[within(-MAX_DISTANCE, MAX_DISTANCE)] = key(
        [0.0, 0.0, 50.0], "m", "north, east, altitude of the target (positioning, hold) or the start (velocity); "
        "within 100 km, the altitude within the troposphere", min_length=3, max_length=3)


class Positioning(MissionBase):
    """``kind = "positioning"``: the virtual circle around the target, computed in flight (results.tex IV.A)."""

    kind: Literal["positioning"] = key(..., "", "positioning")
    radius: float = key(2.5, "m", "positioning: radius of the virtual circle", ge=0, le=1000)


class SampledMission(MissionBase):
    """A reference sampled before the flight and flown with a heading law (``sim/blocks/reference.py``):
    the 3-D mission, velocity tracking, a hold, a registered kind (``kind`` any of
    ``register_mission``'s)."""

    heading: Literal["path", "crab", "least-crab", "auto"] = key(
        "path", "", "sampled missions' heading law in cruise: 'path', the nose on the path (the paper's); "
        "'crab', the nose along the reference air velocity in the mean wind (zero sideslip in a steady wind); "
        "'least-crab', the nose on the path unless the sideslip's side force would pass sideslip_force_share "
        "of the Fy limit, then turned into the wind just enough; 'auto', least-crab under the paper's fixed "
        "limits and crab on the actuators' own reach (actuator mode, or actuation.limits = 'actuators'), whose "
        "Fy comes from the rudders alone and vanishes at low airspeed")
    sideslip_force_share: float = key(
        0.5, "1", "least-crab: the share of the Fy limit the steady sideslip may take (assumption: the other "
        "half is left to the gusts and the turns)", gt=0, le=1)


class Mission3D(SampledMission):
    """``kind = "mission-3d"``: the paper's take-off, climb, ovals and landing (results.tex IV.C)."""

    kind: Literal["mission-3d"] = key(..., "", "mission-3d")
    turn_radius: float = key(100.0, "m", "the 3-D mission's turns (the paper's figure: about 100 m)", gt=0, le=10000)
    partial: bool = key(False, "", "3-D mission: allow a duration shorter than the mission (the run is its "
                        "beginning; by default a shorter duration is refused)")


class VelocityTracking(SampledMission):
    """``kind = "velocity"``: a straight line from the target at a constant ground velocity."""

    kind: Literal["velocity"] = key(..., "", "velocity")
    velocity: list[within(-MAX_WIND, MAX_WIND)] = key(
        [5.0, 0.0, 0.0], "m/s", "velocity tracking: the reference ground velocity (NED; each within 20 m/s)",
        min_length=3, max_length=3)


class Hold(SampledMission):
    """``kind = "hold"``: the target held at a heading."""

    kind: Literal["hold"] = key(..., "", "hold")
    heading_deg: float = key(0.0, "deg", "hold: the reference heading", ge=-MAX_ANGLE_DEG, le=MAX_ANGLE_DEG)


MISSION_TABLES = {"positioning": Positioning, "mission-3d": Mission3D, "velocity": VelocityTracking, "hold": Hold}
# mission.kind -> its table; a kind added with register_mission has the keys of SampledMission


def mission_table(value):
    """The ``[mission]`` table ``value`` validated by its kind's table (``MISSION_TABLES``;
    ``SampledMission`` for a registered kind): a key of another kind is refused by name."""
    if not isinstance(value, dict):
        return value
    kind = value.get("kind")
    if kind not in mission_kinds():
        raise key_error("kind", kind, f"expected one of {', '.join(repr(k) for k in mission_kinds())}")
    table = MISSION_TABLES.get(kind, SampledMission)
    for name in value:
        if name not in table.model_fields:
            owners = [k for k, t in MISSION_TABLES.items() if name in t.model_fields]
            if owners:
                raise key_error(name, value[name], f"not a key of a {kind!r} mission (a key of {', '.join(owners)}); "
                              "to change a scenario's kind, give its whole table: --set 'mission={kind=...}'")
    return table.model_validate(value)


Mission = SerializeAsAny[Annotated[MissionBase, BeforeValidator(mission_table)]]  # dumped with its kind's keys
