"""The paper's claims of section IV, each checked by a number computed from the runs.

Every claim is a function of the runs (``{case: Dataset}``) and their metrics (``{case: row}``)
returning a :class:`Verdict`; nothing is typed in.  Where a claim does not hold in this model,
the note says which difference of model or scenario explains it.
"""

from dataclasses import dataclass

import numpy as np

from airshipsim.reproduce.cases import CONTROLLERS, EPSILONS
from airshipsim.reproduce.metrics import SLIDING_BAND, held_from


@dataclass
class Verdict:
    id: int
    section: str
    claim: str
    metric: str
    values: dict
    holds: bool
    note: str = ""

    def row(self) -> dict:
        values = "; ".join(f"{k}={_fmt(v)}" for k, v in self.values.items())
        return {"id": self.id, "section": self.section, "claim": self.claim, "metric": self.metric,
                "values": values, "verdict": "holds" if self.holds else "does not hold", "note": self.note}


def _fmt(v):
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v))
    if isinstance(v, (float, np.floating)):
        return f"{v:.3g}"
    return str(v)


def _per(metrics, group, key, controllers=CONTROLLERS):
    return {c: metrics[f"{group}-{c}"][key] for c in controllers}


def _window(ds, name, t0, t1, axis=None):
    sel = ds[name].sel(time=slice(t0, t1))
    return sel.sel(axis=axis).values if axis else sel.values


def _smoothed_response_time(ds, axis, window_s=1.0, horizon_s=30.0):
    """Time at which the 1 s moving average of |f_cmd| first reaches 90 % of its peak."""
    f = np.abs(ds.force_cmd.sel(axis=axis).values)
    dt = float(ds.time[1] - ds.time[0])
    n = max(1, int(window_s / dt))
    smooth = np.convolve(f, np.ones(n) / n, mode="same")[: int(horizon_s / dt)]
    return float(np.argmax(smooth >= 0.9 * smooth.max()) * dt)


def _sign_changes(values):
    s = np.sign(values[np.abs(values) > 1e-3])
    return int(np.sum(s[1:] != s[:-1]))


CLAIMS = []


def claim(id, section, text, metric, note_if_not=""):
    def register(function):
        CLAIMS.append((id, section, text, metric, note_if_not, function))
        return function

    return register


@claim(1, "IV.A", "SMC reaches the sliding surface in finite time and then slides to the origin",
       "time after which |sigma_N| < 0.01 m/s for good, and the North error left then",
       "with this model SMC does not hold the surface far from the target")
def _c1(runs, m):
    t, d = m["ideal-smc"]["sliding_reached_s"], m["ideal-smc"]["distance_at_sliding_m"]
    return {"reached_s": t, "N_error_at_reach_m": d}, bool(np.isfinite(t) and d > 3.0)


@claim(2, "IV.A", "BS evolves like a stable node, off the surface",
       "North error left when BS's sigma_N enters the band for good; sign changes of the North error",
       "BS slid on z2 = 0 far from the target")
def _c2(runs, m):
    d = m["ideal-bs"]["distance_at_sliding_m"]
    changes = _sign_changes(runs["ideal-bs"].z1.sel(eta="N").values)
    return {"N_error_at_reach_m": d, "sign_changes": changes}, bool((not np.isfinite(d) or d < 0.5) and changes <= 1)


@claim(3, "IV.A", "BSMC first evolves like a node, then is attracted by the surface (dual behaviour)",
       "North error when BSMC's sigma_N enters the band for good: between BS's and SMC's; it crossed the band before",
       "the fixed switching gain did not produce the dual behaviour in this model")
def _c3(runs, m):
    d = {c: m[f"ideal-{c}"]["distance_at_sliding_m"] for c in CONTROLLERS}
    sigma = runs["ideal-bsmc"].sigma.sel(eta="N").values
    k = held_from(sigma, SLIDING_BAND)
    crossed_before = bool(np.any(np.abs(sigma[: max(k - 10, 1)]) < SLIDING_BAND))
    holds = bool(0.3 < d["bsmc"] < d["smc"] and crossed_before)
    return {**{f"{c}_m": v for c, v in d.items()}, "crossed_before": crossed_before}, holds


@claim(4, "IV.A", "BS and BSMC respond slightly faster than SMC", "90 % rise time of the distance to the target (s)",
       "the proportional term Lambda1 z1 did not make BS and BSMC faster here")
def _c4(runs, m):
    r = _per(m, "ideal", "rise_time_s")
    return r, bool(r["bs"] < r["smc"] and r["bsmc"] < r["smc"])


@claim(5, "IV.A", "V_t is about 1 m/s at the start and at the end (heading wind)", "airspeed at t = 0 and at the end (m/s)",
       "the final heading is not into the wind")
def _c5(runs, m):
    values, ok = {}, True
    for c in CONTROLLERS:
        v = runs[f"ideal-{c}"].airspeed.values
        values[f"{c}_start"], values[f"{c}_end"] = v[0], v[-1]
        ok &= abs(v[0] - 1.0) < 0.15 and abs(v[-1] - 1.0) < 0.15
    return values, bool(ok)


@claim(6, "IV.A", "BS keeps an altitude offset; ideal SMC and BSMC none", "steady altitude error (m), last 20 % of the run",
       "the law's model error (0.3 kg of buoyancy) is what leaves BS an offset; with an exact model none has one")
def _c6(runs, m):
    e = {c: abs(v) for c, v in _per(m, "ideal", "steady_altitude_error_m").items()}
    return e, bool(e["bs"] > 0.05 and e["bs"] > 5 * max(e["smc"], e["bsmc"]))


@claim(7, "IV.A", "Fx, My and Fz respond sooner with BSMC",
       "time for the 1 s average of |f_cmd| to reach 90 % of its peak (s), per channel",
       "in ideal positioning BS and BSMC share the proportional term Lambda1 z1 that the paper credits for the quicker response; their only difference, the switching term, is small against the initial P-D demand, so their force envelopes peak at nearly the same time")
def _c7(runs, m):
    values, sooner = {}, 0
    for axis in ("Fx", "My", "Fz"):
        t = {c: _smoothed_response_time(runs[f"ideal-{c}"], axis) for c in CONTROLLERS}
        values.update({f"{axis}_{c}": v for c, v in t.items()})
        sooner += t["bsmc"] <= min(t["bs"], t["smc"])
    return values, bool(sooner >= 2)


@claim(8, "IV.A", "With K1 = 2.0, SMC behaves like BS and BSMC",
       "RMS gap of SMC's North error to BS's and BSMC's, over the initial error, K1 = 2.0 against default",
       "the steeper surface did not bring SMC's response to the others'")
def _c8(runs, m):
    def gap(group):
        smc = runs[f"{group}-smc"].z1.sel(eta="N").values
        others = [runs[f"{group}-{c}"].z1.sel(eta="N").values for c in ("bs", "bsmc")]
        return float(np.mean([np.sqrt(np.mean((smc - o) ** 2)) for o in others]) / abs(smc[0]))

    g_default, g_k1 = gap("ideal"), gap("gains-a")
    return {"gap_default": g_default, "gap_K1_2": g_k1}, bool(g_k1 < 0.5 * g_default)


@claim(9, "IV.A", "A larger epsilon gives less chattering and a larger altitude offset",
       "chattering index (mean second difference of f_cmd over its limit) and |steady altitude error| (m), "
       "epsilon = 0.1, 0.5, 1.0",
       "the boundary layer did not trade chattering for accuracy monotonically here")
def _c9(runs, m):
    values, ok = {}, True
    for c in ("smc", "bsmc"):
        chat = [m[f"epsilon-{c}-{e:g}"]["chattering_index"] for e in EPSILONS]
        off = [abs(m[f"epsilon-{c}-{e:g}"]["steady_altitude_error_m"]) for e in EPSILONS]
        values.update({f"{c}_chat_{e:g}": v for e, v in zip(EPSILONS, chat)})
        values.update({f"{c}_offset_{e:g}": v for e, v in zip(EPSILONS, off)})
        ok &= bool(np.all(np.diff(chat) < 0) and np.all(np.diff(off) > 0))
    return values, ok


@claim(10, "IV.A", "SMC degrades most with epsilon and is worse than BS at 0.5 and 1.0; BSMC's degradation is mitigated",
       "|steady altitude error| (m) of SMC and BSMC at epsilon 0.5, 1.0 against BS (ideal, sign)",
       "SMC's boundary layer did not cost it more accuracy than BS's missing switching term")
def _c10(runs, m):
    bs = abs(m["ideal-bs"]["steady_altitude_error_m"])
    values, ok = {"bs": bs}, True
    for e in (0.5, 1.0):
        smc = abs(m[f"epsilon-smc-{e:g}"]["steady_altitude_error_m"])
        bsmc = abs(m[f"epsilon-bsmc-{e:g}"]["steady_altitude_error_m"])
        values[f"smc_{e:g}"], values[f"bsmc_{e:g}"] = smc, bsmc
        ok &= smc > bs and bsmc < smc
    return values, bool(ok)


@claim(11, "IV.B", "BS and BSMC are more aggressive than SMC (higher airspeed, North overshoot)",
       "maximum airspeed (m/s) and North overshoot (m)", "BS and BSMC do fly faster than SMC, but only BS overshoots North: in our model the switching term of BSMC brakes the final approach enough to stop on the circle, as SMC does")
def _c11(runs, m):
    v, o = _per(m, "actual", "max_airspeed_m_s"), _per(m, "actual", "overshoot_N_m")
    values = {**{f"Vt_{c}": x for c, x in v.items()}, **{f"overshoot_{c}": x for c, x in o.items()}}
    return values, bool(min(v["bs"], v["bsmc"]) > v["smc"] and min(o["bs"], o["bsmc"]) > o["smc"])


@claim(12, "IV.B", "The North overshoot is bigger and longer with BS than with BSMC", "North overshoot (m) and its duration (s)",
       "BS overshoots further than BSMC, but BSMC stays beyond the target longer: inside the sat boundary layer its switching term fades, and the slow return is set by the same P-D gains as BS")
def _c12(runs, m):
    o, d = _per(m, "actual", "overshoot_N_m"), _per(m, "actual", "overshoot_N_s")
    return {"bs_m": o["bs"], "bsmc_m": o["bsmc"], "bs_s": d["bs"], "bsmc_s": d["bsmc"]}, \
        bool(o["bs"] > o["bsmc"] and d["bs"] > d["bsmc"])


@claim(13, "IV.B", "BSMC is slightly faster than SMC", "90 % rise time of the distance to the target (s)",
       "SMC reached the target as fast as BSMC")
def _c13(runs, m):
    r = _per(m, "actual", "rise_time_s")
    return r, bool(r["bsmc"] < r["smc"])


@claim(14, "IV.B", "Every controller keeps a steady altitude error, largest with SMC, smallest with BSMC",
       "|steady altitude error| (m), last 20 % of the run", "the ordering of the altitude errors differs")
def _c14(runs, m):
    e = {c: abs(v) for c, v in _per(m, "actual", "steady_altitude_error_m").items()}
    return e, bool(min(e.values()) > 0.05 and e["smc"] == max(e.values()) and e["bsmc"] == min(e.values()))


@claim(15, "IV.B", "Fy saturates for a long time with every controller", "time with |Fy| at its 30 N limit (s)",
       "Fy saturates during the first turn towards the target only: the reference heading points the nose at the target, so in this model the lateral error is flown out with Fx once the airship has turned, and the 10 s threshold taken for a long time is not reached by every controller")
def _c15(runs, m):
    s = _per(m, "actual", "saturated_Fy_s")
    return s, bool(min(s.values()) > 10.0)


@claim(16, "IV.B", "The My amplitude over 0 to 20 s is largest with BSMC", "peak-to-peak My over 0-20 s (N m)",
       "another controller moved the pitch moment more")
def _c16(runs, m):
    a = {c: float(np.ptp(_window(runs[f"actual-{c}"], "force", 0, 20, "My"))) for c in CONTROLLERS}
    return a, bool(a["bsmc"] == max(a.values()))


@claim(17, "IV.B", "Fz is more active with BSMC than with SMC in the first 10 s", "RMS of Fz over 0-10 s (N)",
       "SMC's vertical force was as active")
def _c17(runs, m):
    r = {c: float(np.sqrt(np.mean(_window(runs[f"actual-{c}"], "force", 0, 10, "Fz") ** 2))) for c in ("smc", "bsmc")}
    return r, bool(r["bsmc"] > r["smc"])


@claim(18, "IV.B", "Mz over 0 to 20 s is higher with BSMC than with BS, and so is the yaw rate near 10 s",
       "mean |Mz| over 0-20 s (N m) and mean |r| over 8-12 s (rad/s)", "in this model the airship is weathercock-unstable in yaw (the Munk moment outweighs the fins) and BS, without the switching term, needs more yaw moment to hold its heading than BSMC")
def _c18(runs, m):
    mz = {c: float(np.mean(np.abs(_window(runs[f"actual-{c}"], "force", 0, 20, "Mz")))) for c in ("bs", "bsmc")}
    r = {c: float(np.mean(np.abs(_window(runs[f"actual-{c}"], "r", 8, 12)))) for c in ("bs", "bsmc")}
    return {"Mz_bs": mz["bs"], "Mz_bsmc": mz["bsmc"], "r_bs": r["bs"], "r_bsmc": r["bsmc"]}, \
        bool(mz["bsmc"] > mz["bs"] and r["bsmc"] > r["bs"])


def _shift_time(ds):
    import tomllib

    return tomllib.loads(ds.attrs["scenario"])["wind"]["shift"]["time"]


@claim(19, "IV.B", "All three controllers reject the wind shift and return to the target",
       "horizontal distance to the point of interest at the end (m), against the 2.5 m circle + 1 m",
       "a controller did not return to the circle within the run")
def _c19(runs, m):
    from airshipsim.reproduce.metrics import horizontal_distance_to_target

    d = {c: float(horizontal_distance_to_target(runs[f"windshift-{c}"])[-1]) for c in CONTROLLERS}
    return d, bool(max(d.values()) < 3.5)


@claim(20, "IV.B", "SMC has the largest distance error while repositioning", "maximum distance to the target after the shift (m)",
       "another controller strayed further after the shift")
def _c20(runs, m):
    from airshipsim.reproduce.metrics import horizontal_distance_to_target

    d = {}
    for c in CONTROLLERS:
        ds = runs[f"windshift-{c}"]
        d[c] = float(horizontal_distance_to_target(ds)[ds.time.values >= _shift_time(ds)].max())
    return d, bool(d["smc"] == max(d.values()))


@claim(21, "IV.C", "Tracking errors in distance and velocity are slightly lower with BSMC, whose control effort is larger",
       "RMS distance (m) and velocity (m/s) errors, total effort (sum over axes of integral |f|, relative to BS)",
       "BSMC tracks the path best, but its velocity error is not below SMC's (they are within a few per cent) and BS, not BSMC, spends the most effort: BS corrects larger deviations in the turns, where Fy saturates longest for it")
def _c21(runs, m):
    d, v = _per(m, "mission", "rms_distance_m"), _per(m, "mission", "rms_velocity_error_m_s")
    effort = {c: sum(m[f"mission-{c}"][f"effort_{a}"] for a in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")) for c in CONTROLLERS}
    rel = {c: effort[c] / effort["bs"] for c in CONTROLLERS}
    values = {**{f"dist_{c}": x for c, x in d.items()}, **{f"vel_{c}": x for c, x in v.items()},
              **{f"effort_{c}": x for c, x in rel.items()}}
    holds = d["bsmc"] == min(d.values()) and v["bsmc"] == min(v.values()) and rel["bsmc"] == max(rel.values())
    return values, bool(holds)


def _altitude_change_window(ds):
    climbing = np.abs(np.gradient(ds.D_ref.values, ds.time.values)) > 0.01
    cruise = ds.time.values > 60.0
    t = ds.time.values[climbing & cruise]
    return (float(t[0]), float(t[-1])) if len(t) else (np.nan, np.nan)


@claim(22, "IV.C", "SMC and BSMC velocities oscillate slightly during the altitude change",
       "RMS of the vertical velocity error during the altitude change (m/s), SMC and BSMC against BS",
       "during the altitude change the three laws have similar vertical velocity errors, BS's the largest: with the sat boundary layer the switching terms smooth the response rather than excite it, and the turbulence dominates what oscillation there is")
def _c22(runs, m):
    values = {}
    for c in CONTROLLERS:
        ds = runs[f"mission-{c}"]
        t0, t1 = _altitude_change_window(ds)
        if not np.isfinite(t0):
            return {"window": "no altitude change in the run"}, False
        err = (ds.v_ground - ds.v_ref).sel(ned="D").sel(time=slice(t0, t1)).values
        values[c] = float(np.sqrt(np.mean(err**2)))
    return values, bool(min(values["smc"], values["bsmc"]) > values["bs"])


@claim(23, "IV.C", "V_t ranges from about 1 to about 8 m/s", "minimum and maximum airspeed (m/s)",
       "SMC and BSMC stay close to the paper's 1 to 8 m/s, but BS exceeds it while recovering from its gust-driven excursions")
def _c23(runs, m):
    lo, hi = _per(m, "mission", "min_airspeed_m_s"), _per(m, "mission", "max_airspeed_m_s")
    values = {**{f"min_{c}": x for c, x in lo.items()}, **{f"max_{c}": x for c, x in hi.items()}}
    return values, bool(max(lo.values()) < 1.6 and all(6.5 < x < 9.5 for x in hi.values()))


@claim(24, "IV.C", "Saturation occurs mainly in Fy and Mz, somewhat in Fz; Fy saturates longest with BS and shortest with SMC",
       "time at the limit per axis (s); Fy: BS > BSMC > SMC", "Fy saturates most, longest with BS and shortest with SMC, as claimed; but Mz hardly saturates (the 100 m turns need less yaw moment than the paper's oval) while Fz and Mx (10 N m) do: the CG 0.8 m below the CV makes every lateral acceleration commanded at the CV ask for a roll moment through the mass matrix")
def _c24(runs, m):
    sat = {a: sum(m[f"mission-{c}"][f"saturated_{a}_s"] for c in CONTROLLERS) for a in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")}
    fy = _per(m, "mission", "saturated_Fy_s")
    main = sorted(sat, key=sat.get, reverse=True)
    holds = set(main[:2]) == {"Fy", "Mz"} and fy["bs"] > fy["smc"] and fy["bs"] >= fy["bsmc"] >= fy["smc"]
    return {**{f"all_{a}": v for a, v in sat.items()}, **{f"Fy_{c}": v for c, v in fy.items()}}, bool(holds)


def evaluate(runs, metrics) -> list[Verdict]:
    """Every claim's verdict, computed from the runs and their metrics."""
    verdicts = []
    for id, section, text, metric, note_if_not, function in sorted(CLAIMS):
        values, holds = function(runs, metrics)
        verdicts.append(Verdict(id, section, text, metric, values, holds, "" if holds else note_if_not))
    return verdicts
