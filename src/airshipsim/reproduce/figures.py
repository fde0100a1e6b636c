"""The figures of section IV, drawn from the runs (``{case name: Dataset}``); the paper's figures belong to the reproduction.

Every function returns a ``matplotlib.figure.Figure`` whose lines carry the data they show
(the tests read them back); ``FIGURES`` maps each figure's name to its function, the
paper's label and caption.
"""

import numpy as np

from airshipsim.io.outputs import save_figure
from airshipsim.model.airship import WRENCH_NAMES
from airshipsim.plots.run import north_phase, sliding_line
from airshipsim.plots.style import COLUMN_WIDTH_IN, LIMIT_STYLE, controller_colour, controller_label, figure, trace
from airshipsim.reproduce.cases import BASELINES, CONTROLLERS, EPSILONS

ANGLES = ("phi", "theta", "psi", "alpha", "beta")  # drawn in degrees, unwrapped


def _limits(ds):
    """The wrench limits of the airship the run flew (N, N m)."""
    return np.asarray(ds.attrs["wrench_limits"], dtype=float)


def _time(ds):
    return ds.time.values


def _compared(runs, group):
    """The paper's three laws and, where flown, the baselines (drawn beside them, dashed)."""
    return CONTROLLERS + tuple(b for b in BASELINES if f"{group}-{b}" in runs)


def _style(controller):
    return {"ls": "--", "lw": 0.7} if controller in BASELINES else {}


def _legend(ax, ncol=4):
    """The legend above the axes, off the data."""
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=ncol, frameon=False, borderaxespad=0.2,
              handlelength=1.5, columnspacing=1.0)


def _band(ax, bands, case, variable, controller, sign=1.0):
    """The 5-95 % range across seeds of ``variable`` of ``case``, shaded in the controller's colour."""
    if not bands or case not in bands:
        return
    t, low, high = bands[case][variable]
    lo, hi = sorted((sign * low, sign * high), key=lambda x: np.nanmean(x))
    ax.fill_between(t, lo, hi, color=controller_colour(controller), alpha=0.15, lw=0)


def _mean_wind(ds, after_shift=False):
    """``(speed m/s, from deg)`` of the scenario's mean wind (its shifted wind with ``after_shift``)."""
    if after_shift and np.isfinite(ds.attrs["shift_time"]):
        return float(ds.attrs["shift_speed"]), float(ds.attrs["shift_from_deg"])
    return float(ds.attrs["wind_speed"]), float(ds.attrs["wind_from_deg"])


def _wind_arrow(ax, ds, after_shift=False, at=(0.85, 0.2)):
    """An arrow at ``at`` (axes fraction, clear of the data) the way the mean wind blows (East
    right, North up)."""
    speed, from_deg = _mean_wind(ds, after_shift)
    if speed == 0.0:
        return
    to = np.radians(from_deg + 180.0)
    (x, y), dx, dy = at, 0.07 * np.sin(to), 0.07 * np.cos(to)
    ax.annotate("", xy=(x + dx, y + dy), xytext=(x - dx, y - dy), xycoords="axes fraction",
                arrowprops=dict(arrowstyle="->", color="0.2", lw=0.8))
    ax.text(x, y - 0.14, f"wind {speed:g} m/s", transform=ax.transAxes, ha="center", fontsize=5, color="0.2")


def _phase_plane(ax, runs, group, zoom=False):
    """True North error z1 = N - N_ref against its rate for the three controllers, with the
    sliding line z1_dot + K1 z1 = 0 of the runs' K1 (the law's own z1 carries the sensor noise in
    the actual runs)."""
    for c in CONTROLLERS:
        trace(ax, *north_phase(runs[f"{group}-{c}"]), c)
    k1 = runs[f"{group}-bsmc"].attrs["K1"][0]
    lim = sliding_line(ax, k1)
    if zoom:
        from matplotlib.ticker import MaxNLocator

        inset = ax.inset_axes([0.24, 0.13, 0.36, 0.3])  # under the curves: the data stays clear
        for line in ax.lines[:3]:
            inset.plot(line.get_xdata(), line.get_ydata(), color=line.get_color(), lw=0.6)
        inset.plot(lim, -k1 * lim, "k:", lw=0.6)  # the sliding line again
        inset.set_xlim(-0.6, 0.1)
        inset.set_ylim(-0.1, 0.25)
        inset.tick_params(labelsize=4.5, pad=1, length=2)
        inset.xaxis.set_major_locator(MaxNLocator(2))
        inset.yaxis.set_major_locator(MaxNLocator(3))
        inset.set_title("zoom", fontsize=5, pad=2)


def ideal_trajectory(runs):
    fig, (path, phase) = figure(1, 2, 2.0)
    ds = runs["ideal-bsmc"]
    trace(path, ds.E.values, ds.N.values, "bsmc")
    path.add_patch(_circle(runs["ideal-bsmc"]))
    path.set_xlabel("East (m)")
    path.set_ylabel("North (m)")
    path.set_aspect("equal", adjustable="datalim")
    _phase_plane(phase, runs, "ideal", zoom=True)
    _wind_arrow(path, ds)
    _legend(phase, ncol=2)
    return fig


def _circle(ds):
    import matplotlib.patches as patches

    north, east, _ = ds.attrs["target_ned"]
    return patches.Circle((east, north), ds.attrs["radius"], fill=False, ls="--", color="0.5")


def ideal_responses(runs):
    fig, axes = figure(3, 1, 3.6, sharex=True)
    for c in CONTROLLERS:
        ds = runs[f"ideal-{c}"]
        trace(axes[0], _time(ds), ds.N.values, c)
        trace(axes[1], _time(ds), -ds.D.values, c)
        trace(axes[2], _time(ds), ds.airspeed.values, c)
    for ax, label in zip(axes, ("N (m)", "-D (m)", "V_t (m/s)")):
        ax.set_ylabel(label)
    axes[-1].set_xlabel("time (s)")
    _legend(axes[0])
    return fig


def ideal_epsilon(runs):
    fig, axes = figure(2, 1, 3.0, sharex=True)
    styles = dict(zip(EPSILONS, ("-", "--", ":")))
    for ax, c in zip(axes, ("smc", "bsmc")):
        bs = runs["ideal-bs"]
        trace(ax, _time(bs), -bs.D.values, "bs", lw=0.8)
        for eps in EPSILONS:
            ds = runs[f"epsilon-{c}-{eps:g}"]
            line = trace(ax, _time(ds), -ds.D.values, c, ls=styles[eps])
            line.set_label(f"{controller_label(c)}, epsilon = {eps:g}")
        ax.set_ylabel("-D (m)")
        _legend(ax, ncol=2)
    axes[-1].set_xlabel("time (s)")
    return fig


def _force_panels(runs, group, channels, height, limits=False, controllers=CONTROLLERS):
    fig, axes = figure(len(channels), 1, height, sharex=True)
    wrench_max = _limits(runs[f"{group}-{controllers[0]}"])
    for ax, name in zip(np.atleast_1d(axes), channels):
        i = WRENCH_NAMES.index(name)
        for c in controllers:
            ds = runs[f"{group}-{c}"]
            trace(ax, _time(ds), ds.force.sel(axis=name).values, c, lw=0.7)
        if limits:
            ax.axhline(wrench_max[i], **LIMIT_STYLE)
            ax.axhline(-wrench_max[i], **LIMIT_STYLE)
        ax.set_ylabel(f"{name} ({'N' if name.startswith('F') else 'N m'})")
    np.atleast_1d(axes)[-1].set_xlabel("time (s)")
    _legend(np.atleast_1d(axes)[0])
    return fig


def ideal_forces(runs):
    return _force_panels(runs, "ideal", ("Fx", "My", "Fz"), 3.4)


# with K1 = 2.0 the three laws' phase curves nearly coincide: BS is drawn wide and pale beneath
# the others, BSMC dashed above, so that each stays visible
GAINS_STYLES = {"bs": {"lw": 3.0, "alpha": 0.45}, "smc": {"lw": 1.0}, "bsmc": {"lw": 1.0, "ls": "--"}}


def ideal_gains(runs):
    """The phase planes with K1 = 2.0 (fig:increased); the y-range is the curves' (the sliding
    line leaves it), the legend above the panels."""
    fig, axes = figure(1, 2, 2.3)
    for ax, group, title in zip(axes, ("gains-a", "gains-b"), ("(a) Lambda1 default", "(b) Lambda1 = 0.25 (N, E, D)")):
        for c in CONTROLLERS:
            trace(ax, *north_phase(runs[f"{group}-{c}"]), c, **GAINS_STYLES[c])
        rate = np.concatenate([line.get_ydata() for line in ax.get_lines()])
        sliding_line(ax, runs[f"{group}-bsmc"].attrs["K1"][0])
        pad = 0.1 * max(np.ptp(rate), 1e-6)
        ax.set_ylim(rate.min() - pad, rate.max() + pad)
        ax.set_title(title, fontsize=6)
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside upper center", ncol=4, frameon=False,
               title="K1 = 2.0 I", title_fontsize=6)
    return fig


ZOOM_HALF_WIDTH_M = 5.0  # the actual path's inset: around the resting point, where the North overshoot is


def actual_path(runs):
    """The paths, with an inset around the paper's laws' resting point (their mean final position),
    where claims 11 and 12 read the North overshoot."""
    fig, ax = figure(1, 1, 3.0)
    north = float(np.mean([runs[f"actual-{c}"].N.values[-1] for c in CONTROLLERS]))
    east = float(np.mean([runs[f"actual-{c}"].E.values[-1] for c in CONTROLLERS]))
    inset = ax.inset_axes([0.05, 0.52, 0.4, 0.4])
    for c in _compared(runs, "actual"):
        ds = runs[f"actual-{c}"]
        trace(ax, ds.E.values, ds.N.values, c, **_style(c))
        inset.plot(ds.E.values, ds.N.values, color=controller_colour(c), lw=0.6, **({"ls": "--"} if c in BASELINES else {}))
    ax.add_patch(_circle(runs["actual-bsmc"]))
    inset.add_patch(_circle(runs["actual-bsmc"]))
    inset.set_xlim(east - ZOOM_HALF_WIDTH_M, east + ZOOM_HALF_WIDTH_M)
    inset.set_ylim(north - ZOOM_HALF_WIDTH_M, north + ZOOM_HALF_WIDTH_M)
    inset.set_aspect("equal")
    inset.tick_params(labelsize=4.5, pad=1, length=2)
    inset.set_title("resting point, zoom", fontsize=5, pad=2)
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.set_aspect("equal", adjustable="datalim")
    _wind_arrow(ax, runs["actual-bsmc"])
    _legend(ax)
    return fig


def _paper_laws_ylim(ax, runs, group, values_of, margin=0.1):
    """Set the y-range of ``ax`` from the paper's laws' curves alone (the baselines clipped)."""
    values = np.concatenate([values_of(runs[f"{group}-{c}"]) for c in CONTROLLERS])
    low, high = float(np.nanmin(values)), float(np.nanmax(values))
    pad = margin * max(high - low, 1e-6)
    ax.set_ylim(low - pad, high + pad)


def actual_responses(runs, bands=None):
    """Yaw rate, airspeed, North and altitude; each axis spans the paper's laws (the baselines
    may leave it: claim 14 reads the altitude errors of the paper's laws)."""
    fig, axes = figure(4, 1, 4.4, sharex=True)
    for c in _compared(runs, "actual"):
        ds = runs[f"actual-{c}"]
        for ax, values in zip(axes, (ds.r.values, ds.airspeed.values, ds.N.values, -ds.D.values)):
            trace(ax, _time(ds), values, c, **_style(c))
        for ax, variable, sign in zip(axes[1:], ("airspeed", "N", "D"), (1.0, 1.0, -1.0)):
            _band(ax, bands, f"actual-{c}", variable, c, sign)
    for ax, values_of in zip(axes, (lambda d: d.r.values, lambda d: d.airspeed.values, lambda d: d.N.values,
                                    lambda d: -d.D.values)):
        _paper_laws_ylim(ax, runs, "actual", values_of)
    for ax, label in zip(axes, ("r (rad/s)", "V_t (m/s)", "N (m)", "-D (m)")):
        ax.set_ylabel(label)
    axes[-1].set_xlabel("time (s)")
    _legend(axes[0])
    return fig


def actual_forces(runs):
    return _force_panels(runs, "actual", WRENCH_NAMES, 6.0, limits=True)


START_WINDOW_S = (0.0, 20.0)  # claims 16 to 18 read the first 20 s (claim 17 the first 10)


def actual_forces_start(runs):
    """Fz, My and Mz over the first 20 s, with the paper's dashed bars: each controller's My range
    (claim 16), and the windows of claims 17 (Fz, 0-10 s) and 18 (Mz, 0-20 s; r near 10 s)."""
    fig = _force_panels(runs, "actual", ("Fz", "My", "Mz"), 3.4, limits=True)
    axes = fig.axes
    for ax in axes:
        ax.set_xlim(*START_WINDOW_S)
    axes[0].axvspan(0.0, 10.0, color="0.9", zorder=0, lw=0)
    for i, c in enumerate(CONTROLLERS):
        ds = runs[f"actual-{c}"]
        my = ds.force.sel(axis="My").sel(time=slice(*START_WINDOW_S)).values
        x = START_WINDOW_S[1] * (0.55 + 0.15 * i)
        for value in (my.min(), my.max()):
            axes[1].hlines(value, x - 2.0, x + 2.0, colors=controller_colour(c), linestyles="--", lw=0.8)
        axes[1].vlines(x, my.min(), my.max(), colors=controller_colour(c), linestyles="--", lw=0.6)
    for ax in axes:  # the y-range of the window, not of the whole run
        values = [line.get_ydata()[(line.get_xdata() >= 0) & (line.get_xdata() <= START_WINDOW_S[1])]
                  for line in ax.lines if len(line.get_xdata()) > 2]
        values = np.concatenate(values) if values else np.zeros(1)
        pad = 0.1 * max(np.ptp(values), 1e-6)
        ax.set_ylim(values.min() - pad, values.max() + pad)
    return fig


def windshift(runs):
    fig, (path, phase) = figure(1, 2, 2.2)
    for c in _compared(runs, "windshift"):
        ds = runs[f"windshift-{c}"]
        trace(path, ds.E.values, ds.N.values, c, **{"lw": 0.7, **_style(c)})
        shift = ds.sel(time=ds.attrs["shift_time"], method="nearest")
        path.plot(float(shift.E), float(shift.N), "o", ms=3, mfc="none", color=controller_colour(c),
                  label="at the shift" if c == CONTROLLERS[-1] else None)
    path.add_patch(_circle(runs["windshift-bsmc"]))
    path.set_xlabel("East (m)")
    path.set_ylabel("North (m)")
    path.set_aspect("equal", adjustable="datalim")
    _wind_arrow(path, runs["windshift-bsmc"], after_shift=True, at=(0.88, 0.86))
    _phase_plane(phase, runs, "windshift")
    fig.legend(*path.get_legend_handles_labels(), loc="outside upper center", ncol=4, frameon=False)
    return fig


def mission_3d(runs, bands=None):
    """The 3-D path of BSMC above, the position errors of the three controllers below."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(COLUMN_WIDTH_IN, 5.6))
    ax3 = fig.add_axes([0.0, 0.52, 1.0, 0.47], projection="3d")
    ds = runs["mission-bsmc"]
    ax3.plot(ds.E.values, ds.N.values, -ds.D.values, color=controller_colour("bsmc"), label=controller_label("bsmc"))
    ax3.plot(ds.E_ref.values, ds.N_ref.values, -ds.D_ref.values, "k:", lw=0.7, label="reference")
    ax3.set_xlabel("E (m)", labelpad=-4)
    ax3.set_ylabel("N (m)", labelpad=-4)
    ax3.set_zlabel("-D (m)", labelpad=-6)
    ax3.tick_params(labelsize=5, pad=-2)
    speed, from_deg = _mean_wind(ds)
    ax3.text2D(0.02, 0.92, f"mean wind {speed:g} m/s from {from_deg:g} deg", transform=ax3.transAxes, fontsize=5)
    ax3.legend(loc="upper right", fontsize=5, frameon=False)
    for row, axis in enumerate(("N", "E", "D")):
        ax = fig.add_axes([0.16, 0.08 + (2 - row) * 0.135, 0.8, 0.115], sharex=fig.axes[1] if row else None)
        for c in _compared(runs, "mission"):
            d = runs[f"mission-{c}"]
            trace(ax, _time(d), d[axis].values - d[f"{axis}_ref"].values, c, **{"lw": 0.7, **_style(c)})
            _band(ax, bands, f"mission-{c}", f"{axis}_error", c)
        ax.plot(_time(ds), np.zeros_like(_time(ds)), "k:", lw=0.7)
        ax.set_ylabel(f"{axis} error (m)")
        if row < 2:
            ax.tick_params(labelbottom=False)
    fig.axes[-1].set_xlabel("time (s)")
    _legend(fig.axes[1])
    return fig


def _mission_grid(runs, names, labels, height, limits=False):
    """One column per controller (the controllers apart), one row per quantity, rows sharing y."""
    fig, axes = figure(len(names), len(CONTROLLERS), height, sharex=True, sharey="row")
    wrench_max = _limits(runs[f"mission-{CONTROLLERS[0]}"])
    for col, c in enumerate(CONTROLLERS):
        ds = runs[f"mission-{c}"]
        axes[0, col].set_title(controller_label(c), color=controller_colour(c))
        for row, name in enumerate(names):
            ax = axes[row, col]
            values = ds.force.sel(axis=name).values if name in WRENCH_NAMES else ds[name].values
            trace(ax, _time(ds), values, c, lw=0.6)
            if limits:
                i = WRENCH_NAMES.index(name)
                ax.axhline(wrench_max[i], **LIMIT_STYLE)
                ax.axhline(-wrench_max[i], **LIMIT_STYLE)
    for row, label in enumerate(labels):
        axes[row, 0].set_ylabel(label)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    return fig


def _mission_states(runs, names, labels, height, bands=None, band_variable=None):
    fig, axes = figure(len(names), 1, height, sharex=True)
    for c in CONTROLLERS:
        ds = runs[f"mission-{c}"]
        for ax, name in zip(axes, names):
            values = np.degrees(np.unwrap(ds[name].values)) if name in ANGLES else ds[name].values
            trace(ax, _time(ds), values, c, lw=0.7)
            if name == band_variable:
                _band(ax, bands, f"mission-{c}", name, c)
    for ax, label in zip(axes, labels):
        ax.set_ylabel(label)
    axes[-1].set_xlabel("time (s)")
    _legend(axes[0])
    return fig


def mission_velocities(runs):
    return _mission_grid(runs, ("u", "v", "w"), ("u (m/s)", "v (m/s)", "w (m/s)"), 3.4)


def mission_euler(runs):
    return _mission_states(runs, ("phi", "theta", "psi"), ("phi (deg)", "theta (deg)", "psi (deg, unwrapped)"), 3.4)


def mission_air(runs, bands=None):
    return _mission_states(runs, ("airspeed", "alpha", "beta"), ("V_t (m/s)", "alpha (deg)", "beta (deg)"), 3.4,
                           bands, "airspeed")


def mission_forces(runs):
    return _mission_grid(runs, ("Fx", "Fy", "Fz"), ("Fx (N)", "Fy (N)", "Fz (N)"), 3.4, limits=True)


def mission_moments(runs):
    return _mission_grid(runs, ("Mx", "My", "Mz"), ("Mx (N m)", "My (N m)", "Mz (N m)"), 3.4, limits=True)


FIGURES = {
    "ideal-trajectory": (ideal_trajectory, "fig:ideal:trajetoria",
                         "Left: positioning with BSMC. Right: phase plane for z1 x dz1/dt, z1 = North error. "
                         "Ideal controllers case."),
    "ideal-responses": (ideal_responses, "fig:ideal:u", "Left: N, -D, V_t. Ideal controllers."),
    "ideal-epsilon": (ideal_epsilon, "fig:ideal:u", "Right: Altitude for different epsilon. Ideal controllers."),
    "ideal-forces": (ideal_forces, "fig:ideal:forca", "Longitudinal actuators signals (Fx, My and Fz). Ideal controllers."),
    "ideal-gains": (ideal_gains, "fig:increased",
                    "Phase planes for North errors (Position x Velocity), with K1 = 2.0 I, Lambda2 = 0.5 I, "
                    "Lambda_s = diag(0.1 0.1 0.1 0.2 0.2 0.2 0.2), and (a) Lambda1 = diag(0.05 0.05 0.05 0.2 0.2 0.2 0.2); "
                    "(b) Lambda1 = diag(0.25 0.25 0.25 0.2 0.2 0.2 0.2)."),
    "actual-path": (actual_path, "fig:pairado:pos:ned1", "Hovering flight path in East x North. Actual controllers."),
    "actual-responses": (actual_responses, "fig:pairado:pos:ned2", "Hovering flight: yaw rate r, airspeed V_t, positions N, -D."),
    "actual-forces": (actual_forces, "fig:pairado:FM:bs",
                      "Control force/moment signals for hovering flight. Actual controllers."),
    "actual-forces-start": (actual_forces_start, "fig:pairado:FM:bs",
                            "The same, 0 to 20 s: Fz (shaded: the first 10 s), My with each controller's range "
                            "(dashed bars) and Mz, the windows claims 16 to 18 read."),
    "windshift": (windshift, "fig:pairado:real:traj",
                  "Left: hovering with windshift disturbance. Right: phase plot for North errors. Actual controllers case."),
    "mission-3d": (mission_3d, "fig:per:ned1", "Airship 3D trajectory and position errors for complete flight mission."),
    "mission-velocities": (mission_velocities, "fig:per:velocidade1", "Linear velocities for the controllers in 3D mission."),
    "mission-euler": (mission_euler, "fig:per:angulo:velocidade1", "Euler angles for 3D mission flight."),
    "mission-air": (mission_air, "fig:per:angulo:velocidade2", "Airspeed V_t and aerodynamic angles for 3D mission flight."),
    "mission-forces": (mission_forces, "fig:per:forca1", "Forces for the controllers in 3D mission flight."),
    "mission-moments": (mission_moments, "fig:per:forca2", "Moments for the controllers in 3D mission flight."),
}


BANDED = {"actual-responses", "mission-3d", "mission-air"}  # figures that draw the 5-95 % range across seeds
WITH_BASELINES = {"actual-path", "actual-responses", "windshift", "mission-3d"}  # draw the PID and LQR too


def save_all(runs_by_figure, folder, bands=None, progress=False):
    """Draw every figure from its runs (``{figure: {case: Dataset}}``, each turbulent figure's from
    its own seed) and write it as PNG and PDF; returns ``{name: png path}``.  ``bands``
    (``{case: {variable: (t, low, high)}}``) shades the spread across seeds where it reads well."""
    import matplotlib.pyplot as plt
    from tqdm import tqdm

    folder.mkdir(parents=True, exist_ok=True)
    written = {}
    for name, (function, _label, _caption) in tqdm(FIGURES.items(), desc="figures", unit="figure",
                                                    disable=not progress):
        runs = runs_by_figure[name]
        fig = function(runs, bands) if name in BANDED else function(runs)
        save_figure(fig, folder / f"{name}.png")
        save_figure(fig, folder / f"{name}.pdf")
        plt.close(fig)
        written[name] = folder / f"{name}.png"
    return written
