"""The paper's claims of section IV, each checked by paired margins computed from the runs.

A claim is a function of one draw's runs (``{case: Dataset}``, every controller flown in the same
turbulence and noise) and their metrics (``{case: row}``) returning ``(values, margins)``: the
values that document it and its *parts*, each a margin in the metric's unit, positive on the
claimed side.  :mod:`airshipsim.reproduce.statistics` turns the margins over the seeds into a
verdict by one rule.  Nothing is typed in; the notes of ``claims.csv`` are computed too.
"""

import math
from dataclasses import dataclass

import numpy as np

from airshipsim.reproduce.cases import CONTROLLERS, EPSILONS
from airshipsim.reproduce.metrics import SLIDING_BAND, flown, held_from, horizontal_distance_to_target

AXES = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
APPROACH_SHARE = 0.25  # claim 15: Fy at its limit for at least this share of the approach
HOVER_HEADING_DEG = 15.0  # claim 5: the nose within this of the wind at the end
RESTING_WINDOW_S = 10.0  # claims 11, 12: the resting point is the mean position over the last 10 s
FINAL_WINDOW_S = 20.0  # claim 19: the distance to the target averaged over the last 20 s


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
       "North error left when |sigma_N| < 0.01 m/s for good (m); margin: error - 3 m", "ideal")
def _c1(runs, m):
    """results.tex: "for the SMC controller, the state error approaches, in finite time, this
    sliding surface (z2 = 0), and then slides asymptotically toward the origin" """
    t, d = m["ideal-smc"]["sliding_reached_s"], m["ideal-smc"]["distance_at_sliding_m"]
    return {"reached_s": t, "N_error_at_reach_m": d}, {"far_from_origin": d - 3.0 if np.isfinite(t) else -3.0}


@claim(2, "IV.A", "BS evolves like a stable node, off the surface",
       "North error left when BS's sigma_N enters the band for good (m; margin 0.5 m - error); sign changes of "
       "the North error (margin 1.5 - changes)", "ideal")
def _c2(runs, m):
    """results.tex: "The error of the BS controller case evolves like a typical stable node
    atraction in the state space." """
    d = m["ideal-bs"]["distance_at_sliding_m"]
    changes = _sign_changes(runs["ideal-bs"].z1.sel(eta="N").values)
    return {"N_error_at_reach_m": d, "sign_changes": changes}, \
        {"off_surface": 0.5 - d if np.isfinite(d) else 0.5, "no_oscillation": 1.5 - changes}


@claim(3, "IV.A", "BSMC first evolves like a node, then is attracted by the surface (dual behaviour)",
       "North error when BSMC's sigma_N enters the band for good (m): above 0.3 m and below SMC's; it crossed "
       "the band before (+1/-1)", "ideal")
def _c3(runs, m):
    """results.tex: "the state error for the BSMC controller evolves initially like a stable node,
    but later it is attracted by the sliding surface, sliding toward the origin." """
    d = {c: m[f"ideal-{c}"]["distance_at_sliding_m"] for c in CONTROLLERS}
    sigma = runs["ideal-bsmc"].sigma.sel(eta="N").values
    k = held_from(sigma, SLIDING_BAND)
    crossed_before = bool(np.any(np.abs(sigma[: max(k - 10, 1)]) < SLIDING_BAND))
    return {**{f"{c}_m": v for c, v in d.items()}, "crossed_before": crossed_before}, \
        {"node_first": d["bsmc"] - 0.3, "then_surface": d["smc"] - d["bsmc"],
         "crossed_before": 1.0 if crossed_before else -1.0}


@claim(4, "IV.A", "BS and BSMC respond slightly faster than SMC", "90 % rise time of the distance to the target (s)",
       "ideal")
def _c4(runs, m):
    """results.tex: "Note that the BS and BSMC responses are slightly faster than those of SMC." """
    r = _per(m, "ideal", "rise_time_s")
    return r, {"bs": r["smc"] - r["bs"], "bsmc": r["smc"] - r["bsmc"]}


def _heading_off_wind_deg(ds):
    """|psi - psi_wind| (deg) at the end: the nose against the wind's direction of origin."""
    w = ds.wind.values[-1]
    into = math.atan2(-w[1], -w[0])
    psi = float(ds.psi.values[-1])
    return abs(math.degrees((psi - into + math.pi) % (2 * math.pi) - math.pi))


@claim(5, "IV.A", "V_t is about 1 m/s at the start and at the end (heading wind)",
       "airspeed at the end (m/s; margin 0.15 - |V_t - 1|) and the heading off the wind at the end "
       f"(deg; margin {HOVER_HEADING_DEG:g} - off): in hover V_t equals the wind at any heading", "ideal")
def _c5(runs, m):
    """results.tex: "the true airspeed signal, which is equal to V_t = 1 m/s at the initial and
    final instant of times due to the heading wind." """
    values, margins = {}, {}
    for c in CONTROLLERS:
        ds = runs[f"ideal-{c}"]
        v_end, off = float(ds.airspeed.values[-1]), _heading_off_wind_deg(ds)
        values[f"{c}_Vt_end"], values[f"{c}_heading_off_deg"] = v_end, off
        margins[f"{c}_Vt"] = 0.15 - abs(v_end - 1.0)
        margins[f"{c}_heading"] = HOVER_HEADING_DEG - off
    return values, margins


@claim(6, "IV.A", "BS keeps an altitude offset; ideal SMC and BSMC none",
       "|steady altitude error| (m), last 20 % of the run: BS above 0.05 m and 5 times the others'", "ideal")
def _c6(runs, m):
    """results.tex: "there is an offset error in altitude for the BS, not seen in the ideal SMC and
    BSMC due to the switching term compensation." """
    e = {c: abs(v) for c, v in _per(m, "ideal", "steady_altitude_error_m").items()}
    return e, {"bs_offset": e["bs"] - 0.05, "others_none": e["bs"] - 5 * max(e["smc"], e["bsmc"])}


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
        margins[axis] = min(t["bs"], t["smc"]) - t["bsmc"]
    return values, margins


@claim(8, "IV.A", "With K1 = 2.0, SMC behaves like BS and BSMC",
       "RMS gap of SMC's North error to BS's and BSMC's, over the initial error; margin: half the default's gap "
       "- the K1 = 2.0 gap", "ideal")
def _c8(runs, m):
    """results.tex: "with an increased K1 gain, the SMC controller tends to behave like a BS or
    BSMC, as this gain modifies the slope of the sliding surface" """
    def gap(group):
        smc = runs[f"{group}-smc"].z1.sel(eta="N").values
        others = [runs[f"{group}-{c}"].z1.sel(eta="N").values for c in ("bs", "bsmc")]
        return float(np.mean([np.sqrt(np.mean((smc - o) ** 2)) for o in others]) / abs(smc[0]))

    g_default, g_k1 = gap("ideal"), gap("gains-a")
    return {"gap_default": g_default, "gap_K1_2": g_k1}, {"closer": 0.5 * g_default - g_k1}


@claim(9, "IV.A", "A larger epsilon gives less chattering and a larger altitude offset",
       "chattering index (mean second difference of f_cmd over its limit) and |steady altitude error| (m), "
       "epsilon = 0.1, 0.5, 1.0: each step down in chattering and up in offset", "ideal")
def _c9(runs, m):
    """results.tex: "the greater the epsilon value, the less will be the chattering in the control
    signal, with corresponding greater offset errors in the controlled variables." """
    values, margins = {}, {}
    for c in ("smc", "bsmc"):
        chat = [m[f"epsilon-{c}-{e:g}"]["chattering_index"] for e in EPSILONS]
        off = [abs(m[f"epsilon-{c}-{e:g}"]["steady_altitude_error_m"]) for e in EPSILONS]
        values.update({f"{c}_chat_{e:g}": v for e, v in zip(EPSILONS, chat)})
        values.update({f"{c}_offset_{e:g}": v for e, v in zip(EPSILONS, off)})
        for i in range(len(EPSILONS) - 1):
            margins[f"{c}_chat_{i}"] = chat[i] - chat[i + 1]
            margins[f"{c}_offset_{i}"] = off[i + 1] - off[i]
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
        margins[f"smc_worse_{e:g}"], margins[f"bsmc_mitigated_{e:g}"] = smc - bs, smc - bsmc
    return values, margins


def _overshoot_past_rest(ds):
    """North overshoot past the resting point (the mean North over the last 10 s) and its duration."""
    t, north = ds.time.values, ds.N.values
    rest = float(np.mean(north[t >= t[-1] - RESTING_WINDOW_S]))
    side = np.sign(north[0] - rest)
    beyond = -side * (north - rest)
    return float(max(beyond.max(), 0.0)), float(np.sum(beyond > 0.05) * (t[1] - t[0]))


@claim(11, "IV.B", "BS and BSMC are more aggressive than SMC (higher airspeed, North overshoot)",
       "maximum airspeed (m/s) and North overshoot past the resting point (m)", "actual")
def _c11(runs, m):
    """results.tex: "BS and BSMC controllers yield a more aggressive response than the SMC case,
    with higher airspeeds and with an oveshoot in North direction" """
    v = _per(m, "actual", "max_airspeed_m_s")
    o = {c: _overshoot_past_rest(runs[f"actual-{c}"])[0] for c in CONTROLLERS}
    values = {**{f"Vt_{c}": x for c, x in v.items()}, **{f"overshoot_{c}": x for c, x in o.items()}}
    return values, {"airspeed": min(v["bs"], v["bsmc"]) - v["smc"], "overshoot": min(o["bs"], o["bsmc"]) - o["smc"]}


@claim(12, "IV.B", "The North overshoot is bigger and longer with BS than with BSMC",
       "North overshoot past the resting point (m) and its duration (s)", "actual")
def _c12(runs, m):
    """results.tex: "the overshoot in North is bigger (from the path plot) and longer (from the
    North plot) for the BS controller, as compared with the overshoot of BSMC." """
    o = {c: _overshoot_past_rest(runs[f"actual-{c}"]) for c in ("bs", "bsmc")}
    return {"bs_m": o["bs"][0], "bsmc_m": o["bsmc"][0], "bs_s": o["bs"][1], "bsmc_s": o["bsmc"][1]}, \
        {"bigger": o["bs"][0] - o["bsmc"][0], "longer": o["bs"][1] - o["bsmc"][1]}


@claim(13, "IV.B", "BSMC is slightly faster than SMC", "90 % rise time of the distance to the target (s)", "actual")
def _c13(runs, m):
    """results.tex: "when we compare SMC with BSMC, we see that this last one generates a slightly
    faster response" """
    r = _per(m, "actual", "rise_time_s")
    return r, {"faster": r["smc"] - r["bsmc"]}


@claim(14, "IV.B", "Every controller keeps a steady altitude error, largest with SMC, smallest with BSMC",
       "|steady altitude error| (m), last 20 % of the run", "actual")
def _c14(runs, m):
    """results.tex: "The final altitude shows a steady-state error for all controllers ... this
    error is bigger for the SMC case, and smaller for the BSMC case." """
    e = {c: abs(v) for c, v in _per(m, "actual", "steady_altitude_error_m").items()}
    return e, {"every_one": min(e.values()) - 0.05, "smc_largest": e["smc"] - max(e["bs"], e["bsmc"]),
               "bsmc_smallest": min(e["bs"], e["smc"]) - e["bsmc"]}


@claim(15, "IV.B", "Fy saturates for a long time with every controller",
       f"per controller: Fy the longest-saturated axis (s, margin over the next) and at its limit for at least "
       f"{APPROACH_SHARE:.0%} of the approach (the 90 % rise time)", "actual")
def _c15(runs, m):
    """results.tex: "We can see the long saturation time in the lateral force for all nonlinear
    controllers, due to the reduced airship lateral actuation." """
    values, margins = {}, {}
    for c in CONTROLLERS:
        sat = {a: m[f"actual-{c}"][f"saturated_{a}_s"] for a in AXES}
        approach = m[f"actual-{c}"]["rise_time_s"]
        values[f"Fy_{c}_s"], values[f"approach_{c}_s"] = sat["Fy"], approach
        margins[f"{c}_longest"] = sat["Fy"] - _others_max(sat, "Fy")
        margins[f"{c}_share"] = sat["Fy"] / approach - APPROACH_SHARE if np.isfinite(approach) else -APPROACH_SHARE
    return values, margins


@claim(16, "IV.B", "The My amplitude over 0 to 20 s is largest with BSMC", "peak-to-peak My over 0-20 s (N m)", "actual")
def _c16(runs, m):
    """results.tex: "comparing the amplitude range of the pitch moment M_y, between t=0 and t=20s
    ... the amplitude change in this control signal is bigger for BSMC when compared to both SMC and
    BS." """
    a = {c: float(np.ptp(_window(runs[f"actual-{c}"], "force", 0, 20, "My"))) for c in CONTROLLERS}
    return a, {"largest": a["bsmc"] - _others_max(a, "bsmc")}


@claim(17, "IV.B", "Fz is more active with BSMC than with SMC in the first 10 s", "RMS of Fz over 0-10 s (N)", "actual")
def _c17(runs, m):
    """results.tex: "in the first 10 seconds of flight, the vertical force F_z is much more active
    for BSMC than for SMC" """
    r = {c: float(np.sqrt(np.mean(_window(runs[f"actual-{c}"], "force", 0, 10, "Fz") ** 2))) for c in ("smc", "bsmc")}
    return r, {"more_active": r["bsmc"] - r["smc"]}


@claim(18, "IV.B", "Mz over 0 to 20 s is higher with BSMC than with BS, and so is the yaw rate near 10 s",
       "mean |Mz| over 0-20 s (N m) and mean |r| over 8-12 s (rad/s)", "actual")
def _c18(runs, m):
    """results.tex: "the yaw moment M_z, in the time interval of t=0-20, shows a sustained higher
    value for BSMC when compared to BS ..., resulting in a higher yaw rate around t=10s" """
    mz = {c: float(np.mean(np.abs(_window(runs[f"actual-{c}"], "force", 0, 20, "Mz")))) for c in ("bs", "bsmc")}
    r = {c: float(np.mean(np.abs(_window(runs[f"actual-{c}"], "r", 8, 12)))) for c in ("bs", "bsmc")}
    return {"Mz_bs": mz["bs"], "Mz_bsmc": mz["bsmc"], "r_bs": r["bs"], "r_bsmc": r["bsmc"]}, \
        {"Mz": mz["bsmc"] - mz["bs"], "yaw_rate": r["bsmc"] - r["bs"]}


def _shift_time(ds):
    return float(ds.attrs["shift_time"])


@claim(19, "IV.B", "All three controllers reject the wind shift and return to the target",
       f"horizontal distance to the point of interest averaged over the last {FINAL_WINDOW_S:g} s (m); margin: "
       "the 2.5 m circle + 1 m - distance", "windshift")
def _c19(runs, m):
    """results.tex: "We can see that the 3 controllers are robust to reject the perturbation" """
    d = {}
    for c in CONTROLLERS:
        ds = runs[f"windshift-{c}"]
        t = ds.time.values
        d[c] = float(np.mean(horizontal_distance_to_target(flown(ds))[t >= t[-1] - FINAL_WINDOW_S]))
    return d, {c: 3.5 - v for c, v in d.items()}


@claim(20, "IV.B", "SMC has the largest distance error while repositioning",
       "maximum distance to the target after the shift (m)", "windshift")
def _c20(runs, m):
    """results.tex: "but the SMC case shows a higher distance error during the repositioning phase." """
    d = {}
    for c in CONTROLLERS:
        ds = runs[f"windshift-{c}"]
        d[c] = float(horizontal_distance_to_target(flown(ds))[ds.time.values >= _shift_time(ds)].max())
    return d, {"smc_largest": d["smc"] - _others_max(d, "smc")}


@claim(21, "IV.C", "Tracking errors in distance and velocity are slightly lower with BSMC, whose control effort is larger",
       "RMS distance (m) and velocity (m/s) errors; effort: sum over axes of integral |f| / limit (s)", "mission")
def _c21(runs, m):
    """results.tex: "the tracking errors, both in distance to the trajectory as well as the
    commanded velocities are slightly lower for the BSMC controller, despite its greater control
    effort." """
    d, v = _per(m, "mission", "rms_distance_m"), _per(m, "mission", "rms_velocity_error_m_s")
    effort = _per(m, "mission", "effort_over_limits_s")
    values = {**{f"dist_{c}": x for c, x in d.items()}, **{f"vel_{c}": x for c, x in v.items()},
              **{f"effort_{c}": x for c, x in effort.items()}}
    return values, {"distance": min(d["bs"], d["smc"]) - d["bsmc"],
                    "velocity": min(v["bs"], v["smc"]) - v["bsmc"],
                    "effort": effort["bsmc"] - max(effort["bs"], effort["smc"])}


def _altitude_change_window(ds):
    climbing = np.abs(np.gradient(ds.D_ref.values, ds.time.values)) > 0.01
    cruise = ds.time.values > 60.0
    t = ds.time.values[climbing & cruise]
    return (float(t[0]), float(t[-1])) if len(t) else (np.nan, np.nan)


def _oscillations(ds, t0, t1, smoothing_s=1.0):
    """Zero crossings of the vertical velocity error, averaged over 1 s, between ``t0`` and ``t1``."""
    err = (ds.v_ground - ds.v_ref).sel(ned="D").values
    dt = float(ds.time[1] - ds.time[0])
    n = max(1, int(smoothing_s / dt))
    smooth = np.convolve(err, np.ones(n) / n, mode="same")
    window = (ds.time.values >= t0) & (ds.time.values <= t1)
    return _sign_changes(smooth[window])


@claim(22, "IV.C", "SMC and BSMC velocities oscillate slightly during the altitude change",
       "zero crossings of the vertical velocity error (1 s average) during the altitude change, SMC and BSMC "
       "against BS", "mission")
def _c22(runs, m):
    """results.tex: "we can see a slightly oscillatory response (for SMC and BSMC) during the
    altitude shift, in the middle of the mission." """
    values = {}
    for c in CONTROLLERS:
        ds = runs[f"mission-{c}"]
        t0, t1 = _altitude_change_window(ds)
        values[c] = _oscillations(ds, t0, t1) if np.isfinite(t0) else math.nan
    return values, {"smc": values["smc"] - values["bs"], "bsmc": values["bsmc"] - values["bs"]}


@claim(23, "IV.C", "V_t ranges from about 1 to about 8 m/s", "minimum (below 1.6) and maximum (6.5 to 9.5) airspeed (m/s)",
       "mission")
def _c23(runs, m):
    """results.tex: "the V_t airspeed response ... varies from about 1m/s to nearly 8m/s during the
    overall path." """
    lo, hi = _per(m, "mission", "min_airspeed_m_s"), _per(m, "mission", "max_airspeed_m_s")
    values = {**{f"min_{c}": x for c, x in lo.items()}, **{f"max_{c}": x for c, x in hi.items()}}
    margins = {"min": 1.6 - max(lo.values()), "max_low": min(hi.values()) - 6.5, "max_high": 9.5 - max(hi.values())}
    return values, margins


@claim(24, "IV.C", "Saturation occurs mainly in Fy and Mz, somewhat in Fz; Fy saturates longest with BS and shortest with SMC",
       "time at the limit per axis, summed over the controllers (s): Fy and Mz above every other axis; Fy: BS > BSMC > SMC",
       "mission")
def _c24(runs, m):
    """results.tex: "We can observe the saturations, mainly in the lateral force F_y and the yaw
    moment M_z, but somehow on the vertical force F_z. The saturation in the lateral force, during
    the circular maneuvers, lasts longer for the BS controller and less for the SMC controller." """
    sat = {a: sum(m[f"mission-{c}"][f"saturated_{a}_s"] for c in CONTROLLERS) for a in AXES}
    fy = _per(m, "mission", "saturated_Fy_s")
    third = max(v for a, v in sat.items() if a not in ("Fy", "Mz"))
    return {**{f"all_{a}": v for a, v in sat.items()}, **{f"Fy_{c}": v for c, v in fy.items()}}, \
        {"Fy_main": sat["Fy"] - third, "Mz_main": sat["Mz"] - third, "bs_over_bsmc": fy["bs"] - fy["bsmc"],
         "bsmc_over_smc": fy["bsmc"] - fy["smc"]}


def evaluate_group(group, runs, metrics) -> dict:
    """``{claim id: (values, margins)}`` of every claim that reads ``group``, from one draw."""
    return {c.id: c.function(runs, metrics) for c in sorted(CLAIMS, key=lambda c: c.id) if c.group == group}


def claims_markdown(verdicts: list[dict] | None = None) -> str:
    """docs/claims.md: every claim (from :data:`CLAIMS`) with, given the rows of a reproduction's
    ``claims.csv``, its verdict over the seeds."""
    by_id = {int(row["id"]): row for row in verdicts or []}
    lines = ["# The paper's claims", "",
             "Each claim of section IV (`results.tex`) is checked by one or more paired margins computed from the "
             "runs, positive on the claimed side (`src/airshipsim/reproduce/claims.py`, each claim's docstring "
             "quotes the paper). Over the seeds, a claim holds when every margin's 95 % Student-t interval lies "
             "above zero, is contradicted when one lies below, and is indeterminate otherwise "
             "(`reproduce/statistics.py`). Generated by `python -m airshipsim.reproduce.claims "
             "results/claims.csv > docs/claims.md` from `airshipsim reproduce`; the verdicts are those of that "
             "run.", ""]
    header = ["id", "section", "claim", "metric", "cases"]
    if by_id:
        header += ["seeds", "holds in", "verdict", "without turbulence"]
    lines += ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    for c in sorted(CLAIMS, key=lambda c: c.id):
        cells = [str(c.id), c.section, c.claim, c.metric, c.group]
        if by_id:
            row = by_id.get(c.id, {})
            share = row.get("share_holds", "")
            cells += [str(row.get("seeds", "")), f"{float(share):.0%}" if share not in ("", None) else "",
                      str(row.get("verdict", "")), str(row.get("verdict_calm", ""))]
        lines.append("| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    import csv
    import sys

    rows = list(csv.DictReader(open(sys.argv[1]))) if len(sys.argv) > 1 else None
    print(claims_markdown(rows), end="")
