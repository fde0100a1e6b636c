"""The paper's claims of section IV, each checked by paired margins computed from the runs.

A claim is a function of one draw's runs (``{case: Dataset}``, every controller flown in the same
turbulence and noise) and their metrics (``{case: row}``) returning ``(values, margins)``: the
values that document it and its *parts*, each a ``Margin``
in the metric's unit, positive on the claimed side, with the smallest effect that matters
(``RELEVANCE``, each with its reason, fixed before any run).
``airshipsim.reproduce.statistics`` turns the margins over the seeds into a verdict by one
rule.  Nothing is typed in; the notes of ``claims.csv`` are computed too.
"""

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from airshipsim.metrics.run import flown, held_from, horizontal_distance_to_target, moving_mean, overshoot
from airshipsim.reproduce.cases import CONTROLLERS, EPSILONS
from airshipsim.reproduce.statistics import Margin

AXES = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
PAPER_LIMITS = dict(zip(AXES, (150.0, 30.0, 35.0, 10.0, 90.0, 90.0)))  # N, N m (results.tex, IV.B)


class Relevance(NamedTuple):
    value: float
    unit: str
    reason: str


# The smallest effect that matters, per kind of margin, fixed from physical reasons before any run
# (docs/claims.md lists them).  A part's interval must clear it for "holds" (statistics.py).
RELEVANCE = {
    "position": Relevance(0.3, "m", "the GPS position noise (1 sigma per axis): a smaller difference is below what "
                                    "the law knows of its position at a fix"),
    "ideal position": Relevance(0.02, "m", "2 % of a 1 m axis, the narrowest position axis of the paper's ideal "
                                           "figures (the altitude for three epsilons): less cannot be read there; the "
                                           "ideal runs have no sensor noise"),
    "phase plane": Relevance(0.3, "m", "2 % of the 15 m North axis of the paper's ideal phase planes: a slide "
                                       "shorter than that cannot be seen there"),
    "time": Relevance(0.5, "s", "the actuators' first-order time constant (results.tex, IV.B): a response sooner "
                                "by less is not resolved by the actuators"),
    "airspeed": Relevance(0.1, "m/s", "the Pitot noise (1 sigma)"),
    "velocity": Relevance(0.1, "m/s", "the GPS velocity noise (1 sigma per axis)"),
    "yaw rate": Relevance(0.005, "rad/s", "the gyro noise (1 sigma)"),
    "normalised gap": Relevance(0.02, "1", "2 % of the phase plane's axis (the gap is over the initial error)"),
    "count": Relevance(1.0, "crossings", "one crossing: fewer is no oscillation"),
    "band": Relevance(0.0, "", "the margin is the distance inside a band fixed from the claim's words (its bounds "
                               "are the tolerance), positive inside"),
}
WRENCH_RELEVANCE_SHARE = 0.05  # of the axis limit: a twentieth of the span the paper's force figures draw
SATURATION_RELEVANCE_SHARE = 0.02  # of the window judged, at least the actuators' time constant: what its figure shows
EFFORT_RELEVANCE_SHARE = 0.05  # of the run's duration: 5 % of one axis's limit held over the whole run (s)
CHATTERING_RELEVANCE_SWITCH = 0.01  # a switch by 1 % of the limit once a second: an index of 2 * 0.01 * dt / 1 s

HOVER_HEADING_DEG = 15.0  # claim 5: "heading wind": the wind within 15 deg of the nose (side share sin 15 = 0.26)
AIRSPEED_AT_REST = 0.05  # m/s, claim 5: "equal to V_t = 1 m/s", read to the paper's next digit (1.0 +- 0.05)
APPROACH_SHARE = 0.25  # claim 15: "long": Fy beyond its limit for at least a quarter of the approach
RESTING_WINDOW_S = 10.0  # claims 11, 12: the resting point is the mean position over the last 10 s
FINAL_WINDOW_S = 20.0  # claim 19: the distance to the target averaged over the last 20 s
OSCILLATION_BAND = 0.05  # m/s, claim 22: a swing counts past +-5 % of the mission's 1 m/s climb speed
AIRSPEED_ABOUT_1 = (0.5, 1.5)  # m/s, claim 23: "about 1 m/s": what rounds to 1
AIRSPEED_NEARLY_8 = (7.5, 8.5)  # m/s, claim 23: "nearly 8 m/s": what rounds to 8


def margin(value, kind) -> Margin:
    """A part's margin of the kind ``kind`` of ``RELEVANCE``."""
    r = RELEVANCE[kind]
    return Margin(float(value), r.unit, r.value, kind)


def within(value, kind) -> Margin:
    """A part that ``value`` stays below the relevance of ``kind`` (a band from 0 to it)."""
    r = RELEVANCE[kind]
    return Margin(float(r.value - value), r.unit, 0.0, f"within {kind}")


def in_band(value, band, unit) -> Margin:
    """A part that ``value`` lies in ``band``: the distance inside it."""
    return Margin(float(min(value - band[0], band[1] - value)), unit, 0.0, "band")


def wrench_margin(value, axis) -> Margin:
    return Margin(float(value), "N" if axis.startswith("F") else "N m", WRENCH_RELEVANCE_SHARE * PAPER_LIMITS[axis],
                  "wrench")


def saturation_margin(value, window_s) -> Margin:
    relevance = max(SATURATION_RELEVANCE_SHARE * window_s, RELEVANCE["time"].value)
    return Margin(float(value), "s", relevance, "saturation")


@dataclass(frozen=True)
class Claim:
    id: int
    section: str
    claim: str
    metric: str
    group: str  # the draw it reads: "ideal" (deterministic) or a turbulent group
    function: object


CLAIMS: list[Claim] = []


def claim(id, section, text, metric, group):
    def register(function):
        CLAIMS.append(Claim(id, section, text, metric, group, function))
        return function

    return register


def _per(metrics, group, key, controllers=CONTROLLERS):
    return {c: metrics[f"{group}-{c}"][key] for c in controllers}


def _window(ds, name, t0, t1, axis=None):
    sel = ds[name].sel(time=slice(t0, t1))
    return sel.sel(axis=axis).values if axis else sel.values


def _duration(ds):
    return float(ds.time.values[-1] - ds.time.values[0])


def _settling_time(ds, axis, band=0.1):
    """Time after which ``f_cmd`` stays within ``band`` of its peak around its final value (s)."""
    f = ds.force_cmd.sel(axis=axis).values
    t = ds.time.values
    final = float(np.mean(f[t >= t[-1] - 5.0]))
    deviation = np.abs(f - final)
    k = held_from(deviation, band * max(deviation.max(), 1e-9))
    return float(t[min(k, len(t) - 1)])


def _sign_changes(values):
    s = np.sign(values[np.abs(values) > 1e-3])
    return int(np.sum(s[1:] != s[:-1]))


def _others_max(values, key):
    return max(v for k, v in values.items() if k != key)


@claim(1, "IV.A", "SMC reaches the sliding surface in finite time and then slides to the origin",
       "time left after SMC's sigma_N enters the band |sigma_N| < 0.01 m/s for good (s), and the North error "
       "then (m): the slide", "ideal")
def _c1(runs, m):
    """results.tex: "for the SMC controller, the state error approaches, in finite time, this
    sliding surface (z2 = 0), and then slides asymptotically toward the origin".  Finite time:
    reached before the run ends (by more than the time relevance); a slide: the error then is one
    the phase plane shows (2 % of its 15 m axis).  Never reached: no time left, no slide."""
    t, d = m["ideal-smc"]["sliding_reached_s"], m["ideal-smc"]["distance_at_sliding_m"]
    end = float(runs["ideal-smc"].time.values[-1])
    reached = np.isfinite(t)
    return {"reached_s": t, "N_error_at_reach_m": d}, \
        {"finite_time": margin(end - t if reached else 0.0, "time"), "slides": margin(d if reached else 0.0,
                                                                                     "phase plane")}


@claim(2, "IV.A", "BS evolves like a stable node, off the surface",
       "North error when BS's sigma_N enters the band for good (m, within the phase plane's resolution); sign "
       "changes of the North error (at most one: margin 1.5 - changes)", "ideal")
def _c2(runs, m):
    """results.tex: "The error of the BS controller case evolves like a typical stable node
    atraction in the state space."  A node does not slide: BS meets the surface only at the
    origin (within the phase plane's resolution); and it crosses zero at most once."""
    d = m["ideal-bs"]["distance_at_sliding_m"]
    changes = _sign_changes(runs["ideal-bs"].z1.sel(eta="N").values)
    return {"N_error_at_reach_m": d, "sign_changes": changes}, \
        {"off_surface": within(d if np.isfinite(d) else 0.0, "phase plane"),
         "no_oscillation": Margin(1.5 - changes, "crossings", 0.0, "band")}


@claim(3, "IV.A", "BSMC first evolves like a node, then is attracted by the surface (dual behaviour)",
       "North error when sigma_N enters the band for good (m): BSMC's below SMC's (a node first) and a slide the "
       "phase plane shows (attracted later)", "ideal")
def _c3(runs, m):
    """results.tex: "the state error for the BSMC controller evolves initially like a stable node,
    but later it is attracted by the sliding surface, sliding toward the origin."  Node first:
    BSMC meets the surface nearer the origin than SMC, which meets it in finite time far out; then
    attracted: it still slides a distance the phase plane shows (2 % of its 15 m axis)."""
    d = {c: m[f"ideal-{c}"]["distance_at_sliding_m"] for c in CONTROLLERS}
    d = {c: v if np.isfinite(v) else 0.0 for c, v in d.items()}
    return {f"{c}_m": v for c, v in d.items()}, \
        {"node_first": margin(d["smc"] - d["bsmc"], "phase plane"), "then_surface": margin(d["bsmc"], "phase plane")}


@claim(4, "IV.A", "BS and BSMC respond slightly faster than SMC", "90 % rise time of the distance to the target (s)",
       "ideal")
def _c4(runs, m):
    """results.tex: "Note that the BS and BSMC responses are slightly faster than those of SMC." """
    r = _per(m, "ideal", "rise_time_s")
    return r, {"bs": margin(r["smc"] - r["bs"], "time"), "bsmc": margin(r["smc"] - r["bsmc"], "time")}


def _heading_off_wind_deg(ds):
    """|psi - psi_wind| (deg) at the end: the nose against the wind's direction of origin."""
    w = ds.wind.values[-1]
    into = math.atan2(-w[1], -w[0])
    psi = float(ds.psi.values[-1])
    return abs(math.degrees((psi - into + math.pi) % (2 * math.pi) - math.pi))


@claim(5, "IV.A", "V_t is 1 m/s at the start and at the end, the wind on the nose",
       f"airspeed at the start and the end (m/s; within {AIRSPEED_AT_REST:g} of 1: at rest in the 1 m/s wind) and "
       f"the heading off the wind at the end (deg; within {HOVER_HEADING_DEG:g})", "ideal")
def _c5(runs, m):
    """results.tex: "the true airspeed signal, which is equal to V_t = 1 m/s at the initial and
    final instant of times due to the heading wind."  In hover V_t equals the wind speed at any
    heading, so the sentence says two things: the airship is at rest over the ground at both ends
    (V_t = 1 m/s read to the next digit) and its nose is into the wind at the end (the virtual
    circle lets it weathervane), within 15 deg, where the wind's side share is at most a quarter."""
    values, margins = {}, {}
    for c in CONTROLLERS:
        ds = runs[f"ideal-{c}"]
        v_start, v_end, off = float(ds.airspeed.values[0]), float(ds.airspeed.values[-1]), _heading_off_wind_deg(ds)
        values[f"{c}_Vt_start"], values[f"{c}_Vt_end"], values[f"{c}_heading_off_deg"] = v_start, v_end, off
        margins[f"{c}_Vt_start"] = in_band(v_start, (1.0 - AIRSPEED_AT_REST, 1.0 + AIRSPEED_AT_REST), "m/s")
        margins[f"{c}_Vt_end"] = in_band(v_end, (1.0 - AIRSPEED_AT_REST, 1.0 + AIRSPEED_AT_REST), "m/s")
        margins[f"{c}_heading"] = in_band(off, (0.0, HOVER_HEADING_DEG), "deg")
    return values, margins


@claim(6, "IV.A", "BS keeps an altitude offset; ideal SMC and BSMC none",
       "|steady altitude error| (m), last 20 % of the run: BS's one the figure shows, SMC's and BSMC's within its "
       "resolution", "ideal")
def _c6(runs, m):
    """results.tex: "there is an offset error in altitude for the BS, not seen in the ideal SMC and
    BSMC due to the switching term compensation."  Not seen: below what the figure resolves."""
    e = {c: abs(v) for c, v in _per(m, "ideal", "steady_altitude_error_m").items()}
    return e, {"bs_offset": margin(e["bs"], "ideal position"), "smc_none": within(e["smc"], "ideal position"),
               "bsmc_none": within(e["bsmc"], "ideal position")}


@claim(7, "IV.A", "Fx, My and Fz respond sooner with BSMC",
       "settling time of f_cmd to within 10 % of its swing around its final value (s); margin: the others' "
       "earliest - BSMC's, per channel", "ideal")
def _c7(runs, m):
    """results.tex: "the response time is slightly shorter, in the BSMC case for the three control
    inputs F_x, M_y and F_z" """
    values, margins = {}, {}
    for axis in ("Fx", "My", "Fz"):
        t = {c: _settling_time(runs[f"ideal-{c}"], axis) for c in CONTROLLERS}
        values.update({f"{axis}_{c}": v for c, v in t.items()})
        margins[axis] = margin(min(t["bs"], t["smc"]) - t["bsmc"], "time")
    return values, margins


@claim(8, "IV.A", "With K1 = 2.0, SMC behaves like BS and BSMC",
       "RMS gap of SMC's North error to BS's and BSMC's, over the initial error: smaller with K1 = 2.0 than with "
       "the default K1", "ideal")
def _c8(runs, m):
    """results.tex: "with an increased K1 gain, the SMC controller tends to behave like a BS or
    BSMC, as this gain modifies the slope of the sliding surface": the gap between their North
    errors shrinks, by more than the phase plane resolves."""
    def gap(group):
        smc = runs[f"{group}-smc"].z1.sel(eta="N").values
        others = [runs[f"{group}-{c}"].z1.sel(eta="N").values for c in ("bs", "bsmc")]
        return float(np.mean([np.sqrt(np.mean((smc - o) ** 2)) for o in others]) / abs(smc[0]))

    g_default, g_k1 = gap("ideal"), gap("gains-a")
    return {"gap_default": g_default, "gap_K1_2": g_k1}, {"closer": margin(g_default - g_k1, "normalised gap")}


def chattering_margin(value, dt) -> Margin:
    """A chattering-index margin: relevant beyond the index of a command that switches by
    ``CHATTERING_RELEVANCE_SWITCH`` of its limit once a second (``2 * share * dt / 1 s``)."""
    return Margin(float(value), "1", 2.0 * CHATTERING_RELEVANCE_SWITCH * dt, "chattering")


@claim(9, "IV.A", "A larger epsilon gives less chattering and a larger altitude offset",
       "chattering index (mean second difference of f_cmd over its limit) and |steady altitude error| (m), "
       "epsilon = 0.1, 0.5, 1.0: each step down in chattering and up in offset", "ideal")
def _c9(runs, m):
    """results.tex: "the greater the epsilon value, the less will be the chattering in the control
    signal, with corresponding greater offset errors in the controlled variables."  Less
    chattering: by more than a switch of 1 % of the limit once a second."""
    values, margins = {}, {}
    dt = float(runs["ideal-bs"].time.values[1] - runs["ideal-bs"].time.values[0])
    for c in ("smc", "bsmc"):
        chat = [m[f"epsilon-{c}-{e:g}"]["chattering_index"] for e in EPSILONS]
        off = [abs(m[f"epsilon-{c}-{e:g}"]["steady_altitude_error_m"]) for e in EPSILONS]
        values.update({f"{c}_chat_{e:g}": v for e, v in zip(EPSILONS, chat)})
        values.update({f"{c}_offset_{e:g}": v for e, v in zip(EPSILONS, off)})
        for i in range(len(EPSILONS) - 1):
            margins[f"{c}_chat_{i}"] = chattering_margin(chat[i] - chat[i + 1], dt)
            margins[f"{c}_offset_{i}"] = margin(off[i + 1] - off[i], "ideal position")
    return values, margins


@claim(10, "IV.A", "SMC degrades most with epsilon and is worse than BS at 0.5 and 1.0; BSMC's degradation is mitigated",
       "|steady altitude error| (m) of SMC and BSMC at epsilon 0.5, 1.0 against BS (ideal, sign)", "ideal")
def _c10(runs, m):
    """results.tex: "the performance is degraded for higher epsilon values in the SMC case, becoming
    even worse than BS case for epsilon = 0.5 and 1.0. However, ... the same does not happen for the
    BSMC controller, where the degradation is mitigated." """
    bs = abs(m["ideal-bs"]["steady_altitude_error_m"])
    values, margins = {"bs": bs}, {}
    for e in (0.5, 1.0):
        smc = abs(m[f"epsilon-smc-{e:g}"]["steady_altitude_error_m"])
        bsmc = abs(m[f"epsilon-bsmc-{e:g}"]["steady_altitude_error_m"])
        values[f"smc_{e:g}"], values[f"bsmc_{e:g}"] = smc, bsmc
        margins[f"smc_worse_{e:g}"] = margin(smc - bs, "ideal position")
        margins[f"bsmc_mitigated_{e:g}"] = margin(smc - bsmc, "ideal position")
    return values, margins


def north_overshoot(ds):
    """``(overshoot, duration)`` (m, s): the first excursion of North past the resting point (the
    mean North over the last ``RESTING_WINDOW_S``; the target is a 2.5 m circle, and the
    airship rests where it meets it), from crossing to return
    (``overshoot``); an excursion within the GPS noise is none,
    and a run without overshoot has ``(0, 0)``."""
    t, north = ds.time.values, ds.N.values
    rest = float(np.mean(north[t >= t[-1] - RESTING_WINDOW_S]))
    return overshoot(t, north - rest, RELEVANCE["position"].value)


@claim(11, "IV.B", "BS and BSMC are more aggressive than SMC (higher airspeed, North overshoot)",
       "maximum of the airspeed's 2 s moving mean (m/s) and the first North overshoot past the resting point (m; "
       "none is 0 m), BS and BSMC each against SMC", "actual")
def _c11(runs, m):
    """results.tex: "BS and BSMC controllers yield a more aggressive response than the SMC case,
    with higher airspeeds and with an oveshoot in North direction" """
    v = _per(m, "actual", "max_airspeed_m_s")
    o = {c: north_overshoot(runs[f"actual-{c}"])[0] for c in CONTROLLERS}
    values = {**{f"Vt_{c}": x for c, x in v.items()}, **{f"overshoot_{c}": x for c, x in o.items()}}
    margins = {}
    for c in ("bs", "bsmc"):
        margins[f"airspeed_{c}"] = margin(v[c] - v["smc"], "airspeed")
        margins[f"overshoot_{c}"] = margin(o[c] - o["smc"], "position")
    return values, margins


@claim(12, "IV.B", "The North overshoot is bigger and longer with BS than with BSMC",
       "first North overshoot past the resting point (m) and its duration from crossing to return (s); a run "
       "without overshoot counts 0 m and 0 s", "actual")
def _c12(runs, m):
    """results.tex: "the overshoot in North is bigger (from the path plot) and longer (from the
    North plot) for the BS controller, as compared with the overshoot of BSMC." """
    o = {c: north_overshoot(runs[f"actual-{c}"]) for c in ("bs", "bsmc")}
    return {"bs_m": o["bs"][0], "bsmc_m": o["bsmc"][0], "bs_s": o["bs"][1], "bsmc_s": o["bsmc"][1]}, \
        {"bigger": margin(o["bs"][0] - o["bsmc"][0], "position"), "longer": margin(o["bs"][1] - o["bsmc"][1], "time")}


@claim(13, "IV.B", "BSMC is slightly faster than SMC", "90 % rise time of the distance to the target (s)", "actual")
def _c13(runs, m):
    """results.tex: "when we compare SMC with BSMC, we see that this last one generates a slightly
    faster response" """
    r = _per(m, "actual", "rise_time_s")
    return r, {"faster": margin(r["smc"] - r["bsmc"], "time")}


@claim(14, "IV.B", "Every controller keeps a steady altitude error, largest with SMC, smallest with BSMC",
       "|steady altitude error| (m), last 20 % of the run", "actual")
def _c14(runs, m):
    """results.tex: "The final altitude shows a steady-state error for all controllers ... this
    error is bigger for the SMC case, and smaller for the BSMC case." """
    e = {c: abs(v) for c, v in _per(m, "actual", "steady_altitude_error_m").items()}
    return e, {**{f"{c}_error": margin(v, "position") for c, v in e.items()},
               "smc_largest": margin(e["smc"] - max(e["bs"], e["bsmc"]), "position"),
               "bsmc_smallest": margin(min(e["bs"], e["smc"]) - e["bsmc"], "position")}


@claim(15, "IV.B", "Fy saturates for a long time with every controller",
       f"per controller: time the commanded Fy is beyond its limit (s): the longest of the six axes, and at least "
       f"{APPROACH_SHARE:.0%} of the approach (the 90 % rise time)", "actual")
def _c15(runs, m):
    """results.tex: "We can see the long saturation time in the lateral force for all nonlinear
    controllers, due to the reduced airship lateral actuation."  Saturation is the command beyond
    the limit (``force_demand``), not the lagged force at it."""
    values, margins = {}, {}
    for c in CONTROLLERS:
        sat = {a: m[f"actual-{c}"][f"saturated_{a}_s"] for a in AXES}
        approach = m[f"actual-{c}"]["rise_time_s"]
        values[f"Fy_{c}_s"], values[f"approach_{c}_s"] = sat["Fy"], approach
        values[f"Fy_{c}_episodes"] = m[f"actual-{c}"]["saturation_episodes_Fy"]
        margins[f"{c}_longest"] = saturation_margin(sat["Fy"] - _others_max(sat, "Fy"), _duration(runs[f"actual-{c}"]))
        share = sat["Fy"] / approach if np.isfinite(approach) else 0.0
        margins[f"{c}_long"] = Margin(share - APPROACH_SHARE, "1", 0.0, "band")
    return values, margins


@claim(16, "IV.B", "The My amplitude over 0 to 20 s is largest with BSMC", "peak-to-peak My over 0-20 s (N m)", "actual")
def _c16(runs, m):
    """results.tex: "comparing the amplitude range of the pitch moment M_y, between t=0 and t=20s
    ... the amplitude change in this control signal is bigger for BSMC when compared to both SMC and
    BS." """
    a = {c: float(np.ptp(_window(runs[f"actual-{c}"], "force", 0, 20, "My"))) for c in CONTROLLERS}
    return a, {"largest": wrench_margin(a["bsmc"] - _others_max(a, "bsmc"), "My")}


def activity(values):
    """How much a signal moves: its total variation, the sum of ``|f[k+1] - f[k]|`` (its size
    does not count, its changes do)."""
    return float(np.sum(np.abs(np.diff(values))))


@claim(17, "IV.B", "Fz is more active with BSMC than with SMC in the first 10 s",
       "total variation of the acting Fz over 0-10 s (N)", "actual")
def _c17(runs, m):
    """results.tex: "in the first 10 seconds of flight, the vertical force F_z is much more active
    for BSMC than for SMC": activity is how much the force moves (``activity``), not its size."""
    r = {c: activity(_window(runs[f"actual-{c}"], "force", 0, 10, "Fz")) for c in ("smc", "bsmc")}
    return r, {"more_active": wrench_margin(r["bsmc"] - r["smc"], "Fz")}


@claim(18, "IV.B", "Mz over 0 to 20 s is higher with BSMC than with BS, and so is the yaw rate near 10 s",
       "mean |Mz| over 0-20 s (N m) and mean |r| over 8-12 s (rad/s)", "actual")
def _c18(runs, m):
    """results.tex: "the yaw moment M_z, in the time interval of t=0-20, shows a sustained higher
    value for BSMC when compared to BS ..., resulting in a higher yaw rate around t=10s" """
    mz = {c: float(np.mean(np.abs(_window(runs[f"actual-{c}"], "force", 0, 20, "Mz")))) for c in ("bs", "bsmc")}
    r = {c: float(np.mean(np.abs(_window(runs[f"actual-{c}"], "r", 8, 12)))) for c in ("bs", "bsmc")}
    return {"Mz_bs": mz["bs"], "Mz_bsmc": mz["bsmc"], "r_bs": r["bs"], "r_bsmc": r["bsmc"]}, \
        {"Mz": wrench_margin(mz["bsmc"] - mz["bs"], "Mz"), "yaw_rate": margin(r["bsmc"] - r["bs"], "yaw rate")}


def _shift_time(ds):
    return float(ds.attrs["shift_time"])


@claim(19, "IV.B", "All three controllers reject the wind shift and return to the target",
       f"horizontal distance to the point of interest averaged over the last {FINAL_WINDOW_S:g} s (m): within the "
       "2.5 m circle plus the GPS noise", "windshift")
def _c19(runs, m):
    """results.tex: "We can see that the 3 controllers are robust to reject the perturbation":
    back on the virtual circle, within what the law knows of its position."""
    d, reach = {}, float(runs["windshift-bsmc"].attrs["radius"]) + RELEVANCE["position"].value
    for c in CONTROLLERS:
        ds = runs[f"windshift-{c}"]
        t = ds.time.values
        d[c] = float(np.mean(horizontal_distance_to_target(flown(ds))[t >= t[-1] - FINAL_WINDOW_S]))
    return d, {c: in_band(v, (0.0, reach), "m") for c, v in d.items()}


@claim(20, "IV.B", "SMC has the largest distance error while repositioning",
       "maximum distance to the target after the shift (m)", "windshift")
def _c20(runs, m):
    """results.tex: "but the SMC case shows a higher distance error during the repositioning phase." """
    d = {}
    for c in CONTROLLERS:
        ds = runs[f"windshift-{c}"]
        d[c] = float(horizontal_distance_to_target(flown(ds))[ds.time.values >= _shift_time(ds)].max())
    return d, {"smc_largest": margin(d["smc"] - _others_max(d, "smc"), "position")}


@claim(21, "IV.C", "Tracking errors in distance and velocity are slightly lower with BSMC, whose control effort is larger",
       "RMS distance (m) and velocity (m/s) errors; effort: sum over axes of integral |f| / limit (s)", "mission")
def _c21(runs, m):
    """results.tex: "the tracking errors, both in distance to the trajectory as well as the
    commanded velocities are slightly lower for the BSMC controller, despite its greater control
    effort."  Effort relevance: 5 % of one axis's limit held over the whole flight."""
    d, v = _per(m, "mission", "rms_distance_m"), _per(m, "mission", "rms_velocity_error_m_s")
    effort = _per(m, "mission", "effort_over_limits_s")
    values = {**{f"dist_{c}": x for c, x in d.items()}, **{f"vel_{c}": x for c, x in v.items()},
              **{f"effort_{c}": x for c, x in effort.items()}}
    relevance = EFFORT_RELEVANCE_SHARE * _duration(runs["mission-bsmc"])
    return values, {"distance": margin(min(d["bs"], d["smc"]) - d["bsmc"], "position"),
                    "velocity": margin(min(v["bs"], v["smc"]) - v["bsmc"], "velocity"),
                    "effort": Margin(effort["bsmc"] - max(effort["bs"], effort["smc"]), "s", relevance, "effort")}


def _altitude_change_window(ds):
    climbing = np.abs(np.gradient(ds.D_ref.values, ds.time.values)) > 0.01
    cruise = ds.time.values > 60.0
    t = ds.time.values[climbing & cruise]
    return (float(t[0]), float(t[-1])) if len(t) else (np.nan, np.nan)


def swings(values, band):
    """Crossings of a signal between ``-band`` and ``+band`` (a hysteresis: a wobble inside the
    band is none): the half-periods of an oscillation larger than ``band``."""
    count, side = 0, 0
    for x in values:
        now = 1 if x > band else (-1 if x < -band else side)
        count += side != 0 and now != side
        side = now
    return count


def _oscillations(ds, t0, t1, smoothing_s=1.0):
    """Swings of the vertical velocity error, averaged over 1 s, between ``t0`` and ``t1``, past
    ``OSCILLATION_BAND``."""
    err = (ds.v_ground - ds.v_ref).sel(ned="D").values
    smooth = moving_mean(ds.time.values, err, smoothing_s)
    window = (ds.time.values >= t0) & (ds.time.values <= t1)
    return swings(smooth[window], OSCILLATION_BAND)


@claim(22, "IV.C", "SMC and BSMC velocities oscillate slightly during the altitude change",
       f"swings of the vertical velocity error (1 s mean) past +-{OSCILLATION_BAND:g} m/s during the altitude change, "
       "SMC and BSMC against BS", "mission")
def _c22(runs, m):
    """results.tex: "we can see a slightly oscillatory response (for SMC and BSMC) during the
    altitude shift, in the middle of the mission."  A swing counts past 5 % of the 1 m/s climb
    speed: a smaller wobble is no oscillation the velocity figure shows."""
    values = {}
    for c in CONTROLLERS:
        ds = runs[f"mission-{c}"]
        t0, t1 = _altitude_change_window(ds)
        values[c] = _oscillations(ds, t0, t1) if np.isfinite(t0) else math.nan
    return values, {"smc": margin(values["smc"] - values["bs"], "count"),
                    "bsmc": margin(values["bsmc"] - values["bs"], "count")}


@claim(23, "IV.C", "V_t ranges from about 1 to nearly 8 m/s",
       f"minimum and maximum of the airspeed's 2 s moving mean (m/s): in {AIRSPEED_ABOUT_1} and {AIRSPEED_NEARLY_8} "
       "(what rounds to 1 and to 8), per controller", "mission")
def _c23(runs, m):
    """results.tex: "the V_t airspeed response ... varies from about 1m/s to nearly 8m/s during the
    overall path."  The figure's signal, not the gusts' extremes: the 2 s moving mean
    (``AIRSPEED_WINDOW_S``); about 1 and nearly 8: the values
    that round to them."""
    lo, hi = _per(m, "mission", "min_airspeed_m_s"), _per(m, "mission", "max_airspeed_m_s")
    values = {**{f"min_{c}": x for c, x in lo.items()}, **{f"max_{c}": x for c, x in hi.items()}}
    margins = {}
    for c in CONTROLLERS:
        margins[f"min_{c}"] = in_band(lo[c], AIRSPEED_ABOUT_1, "m/s")
        margins[f"max_{c}"] = in_band(hi[c], AIRSPEED_NEARLY_8, "m/s")
    return values, margins


def turns(ds):
    """Where the reference turns (a boolean per sample): its horizontal lateral acceleration above
    half its largest (0 on the oval's legs, ``V^2 / R`` in its turns)."""
    t, v = ds.time.values, ds.v_ref.values[:, 0:2]
    a = np.gradient(v, t, axis=0)
    speed = np.hypot(v[:, 0], v[:, 1])
    lateral = np.abs(v[:, 0] * a[:, 1] - v[:, 1] * a[:, 0]) / np.maximum(speed, 1e-9)
    lateral[speed < 0.5] = 0.0
    return lateral > 0.5 * lateral.max() if lateral.max() > 0 else np.zeros(len(t), dtype=bool)


def saturated_time(ds, axis, where):
    """Time (s) the wrench entering the saturation is beyond the limit of ``axis``, where ``where``."""
    limit = float(np.asarray(ds.attrs["wrench_limits"])[AXES.index(axis)])
    beyond = np.abs(ds.force_demand.sel(axis=axis).values) > limit
    return float(np.sum(beyond & where) * (ds.time.values[1] - ds.time.values[0]))


@claim(24, "IV.C", "Saturation occurs mainly in Fy and Mz, somewhat in Fz; in the turns Fy saturates longest with BS "
       "and shortest with SMC",
       "time the command is beyond the limit per axis, summed over the controllers (s): Fy and Mz above Fz and every "
       "other axis, Fz above the relevance; Fy in the turns: BS > BSMC > SMC", "mission")
def _c24(runs, m):
    """results.tex: "We can observe the saturations, mainly in the lateral force F_y and the yaw
    moment M_z, but somehow on the vertical force F_z. The saturation in the lateral force, during
    the circular maneuvers, lasts longer for the BS controller and less for the SMC controller."
    Somehow on Fz: some saturation (beyond the relevance), less than the main two."""
    sat = {a: sum(m[f"mission-{c}"][f"saturated_{a}_s"] for c in CONTROLLERS) for a in AXES}
    flown_s = sum(_duration(runs[f"mission-{c}"]) for c in CONTROLLERS)
    turning = {c: turns(runs[f"mission-{c}"]) for c in CONTROLLERS}  # one reference, one mask per run's times
    in_turns = {c: saturated_time(runs[f"mission-{c}"], "Fy", turning[c]) for c in CONTROLLERS}
    t = runs["mission-bsmc"].time.values
    turns_s = float(np.sum(turning["bsmc"]) * (t[1] - t[0]))
    rest = max(sat[a] for a in ("Fx", "Mx", "My"))
    values = {**{f"all_{a}": v for a, v in sat.items()}, **{f"Fy_turns_{c}": v for c, v in in_turns.items()},
              "turns_s": turns_s}
    return values, {"Fy_main": saturation_margin(sat["Fy"] - max(rest, sat["Fz"]), flown_s),
                    "Mz_main": saturation_margin(sat["Mz"] - max(rest, sat["Fz"]), flown_s),
                    "Fz_some": saturation_margin(sat["Fz"], flown_s),
                    "turns_bs_over_bsmc": saturation_margin(in_turns["bs"] - in_turns["bsmc"], turns_s),
                    "turns_bsmc_over_smc": saturation_margin(in_turns["bsmc"] - in_turns["smc"], turns_s)}


def evaluate_group(group, runs, metrics) -> dict:
    """``{claim id: (values, margins)}`` of every claim that reads ``group``, from one draw."""
    return {c.id: c.function(runs, metrics) for c in sorted(CLAIMS, key=lambda c: c.id) if c.group == group}


def claims_markdown(verdicts: list[dict] | None = None, parts: list[dict] | None = None) -> str:
    """docs/claims.md: the rule, the relevance of each kind of margin (``RELEVANCE``), every
    claim (``CLAIMS``) and, given the rows of a reproduction's ``claims.csv`` and
    ``claim_parts.csv``, its verdict over the seeds and every part's interval."""
    by_id = {int(row["id"]): row for row in verdicts or []}
    lines = ["# The paper's claims", "",
             "Each claim of section IV (`results.tex`) is checked by one or more paired margins computed from the "
             "runs, positive on the claimed side, each with the smallest effect that matters, its *relevance*, "
             "fixed before the runs (`src/airshipsim/reproduce/claims.py`; each claim's docstring quotes the paper "
             "and says how its words are measured). A part holds when the 95 % bootstrap interval of its mean "
             "margin over the seeds lies above its relevance and the share of seeds above it has its 95 % interval "
             "above one half; it is contradicted in the mirror case, shows no effect when its interval lies within "
             "plus or minus its relevance, and is indeterminate otherwise. A claim holds when every part does (and "
             "all of them together in more than half the seeds), is contradicted when one part is, shows no effect "
             "when one part does (`reproduce/statistics.py`, docs/results.md). Generated by `python -m "
             "airshipsim.reproduce.claims results/claims.csv results/claim_parts.csv > docs/claims.md` from "
             "`airshipsim reproduce`; the verdicts are those of that run.", "",
             "## Relevance", "",
             "| kind | relevance | reason |", "| --- | --- | --- |"]
    for kind, r in RELEVANCE.items():
        lines.append(f"| {kind} | {r.value:g} {r.unit} | {r.reason} |")
    lines += [f"| wrench | {WRENCH_RELEVANCE_SHARE:.0%} of the axis limit | a twentieth of the span the paper's force "
              "figures draw |",
              f"| saturation | {SATURATION_RELEVANCE_SHARE:.0%} of the window judged, at least "
              f"{RELEVANCE['time'].value:g} s | what a figure of that window shows, and no less than the actuators' "
              "time constant |",
              f"| effort | {EFFORT_RELEVANCE_SHARE:.0%} of the run's duration (s) | {EFFORT_RELEVANCE_SHARE:.0%} of "
              "one axis's limit held over the whole run |",
              f"| chattering | 2 x {CHATTERING_RELEVANCE_SWITCH:g} x dt | the index of a command switching by "
              f"{CHATTERING_RELEVANCE_SWITCH:.0%} of its limit once a second |", "",
              "## Claims", ""]
    header = ["id", "section", "claim", "metric", "cases"]
    if by_id:
        header += ["seeds", "verdict", "holds in (95 %)", "seed-dependent", "without turbulence"]
    lines += ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    for c in sorted(CLAIMS, key=lambda c: c.id):
        cells = [str(c.id), c.section, c.claim, c.metric, c.group]
        if by_id:
            row = by_id.get(c.id, {})
            share = (f"{float(row['share_holds']):.0%} ({float(row['share_low']):.0%} to "
                     f"{float(row['share_high']):.0%})") if row.get("share_holds") not in ("", None) else ""
            dependent = "yes" if str(row.get("seed_dependent")) == "True" else ""
            cells += [str(row.get("seeds", "")), str(row.get("verdict", "")), share, dependent,
                      str(row.get("verdict_calm", ""))]
        lines.append("| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |")
    if parts:
        lines += ["", "## Every part", "",
                  "| id | part | effect | 95 % interval | relevance | share above it (95 %) | verdict | calm |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for p in parts:
            unit = p["unit"]
            lines.append(f"| {p['id']} | {p['part']} | {float(p['effect']):.3g} {unit} | {float(p['ci_low']):.3g} to "
                         f"{float(p['ci_high']):.3g} | {float(p['relevance']):.3g} ({p['relevance_kind']}) | "
                         f"{float(p['share']):.0%} ({float(p['share_low']):.0%} to {float(p['share_high']):.0%}) | "
                         f"{p['verdict']} | {p['verdict_calm']} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    import csv
    import sys

    rows = list(csv.DictReader(open(sys.argv[1]))) if len(sys.argv) > 1 else None
    part_rows = list(csv.DictReader(open(sys.argv[2]))) if len(sys.argv) > 2 else None
    print(claims_markdown(rows, part_rows), end="")
