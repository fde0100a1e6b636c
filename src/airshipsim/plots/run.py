"""The standard figures of any run (``airshipsim plot RESULT.nc --kind KIND``), from the result
alone: its variables and its attributes (limits, gains, target)."""

import numpy as np

from airshipsim.model.airship import WRENCH_NAMES
from airshipsim.plots.style import LIMIT_STYLE, figure, plt


def north_phase(ds):
    """``(z1, z1_dot)``: the true North error ``N - N_ref`` (m) and its rate (m/s)."""
    return ds.N.values - ds.N_ref.values, (ds.v_ground - ds.v_ref).sel(ned="N").values


def sliding_line(ax, k1: float) -> np.ndarray:
    """The line ``z2 = z1_dot + K1 z1 = 0`` across the axes' z1 range; returns that range."""
    lim = np.array(ax.get_xlim())
    ax.plot(lim, -k1 * lim, "k:", lw=0.8, label="z2 = 0")
    ax.set_xlabel("z1 = N error (m)")
    ax.set_ylabel("dz1/dt (m/s)")
    return lim


def _title(ds) -> str:
    return f"{ds.attrs.get('scenario_name', '')} / {ds.attrs.get('controller', '')} ({ds.attrs.get('status', '')})"


def path(ds):
    fig, ax = figure(1, 1, 3.2)
    ax.plot(ds.E_ref, ds.N_ref, "k--", lw=0.8, label="reference")
    ax.plot(ds.E, ds.N, lw=1.0, label="flown")
    if ds.attrs.get("mission_kind") == "positioning":
        north, east, _ = ds.attrs["target_ned"]
        ax.add_patch(plt.Circle((east, north), ds.attrs["radius"], fill=False, ls=":", color="0.4"))
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend()
    ax.set_title(_title(ds))
    return fig


def path3d(ds):
    fig = plt.figure(figsize=(3.5, 3.2), constrained_layout=True)
    ax = fig.add_subplot(projection="3d")
    ax.plot(ds.E_ref, ds.N_ref, -ds.D_ref, "k--", lw=0.8, label="reference")
    ax.plot(ds.E, ds.N, -ds.D, lw=1.0, label="flown")
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.set_zlabel("altitude (m)")
    ax.legend()
    ax.set_title(_title(ds))
    return fig


def responses(ds):
    fig, axes = figure(4, 1, 5.0, sharex=True)
    t = ds.time.values
    for ax, (name, ref, label) in zip(axes[:3], (("N", "N_ref", "North (m)"), ("E", "E_ref", "East (m)"),
                                                   ("D", "D_ref", "altitude (m)"))):
        sign = -1.0 if name == "D" else 1.0
        ax.plot(t, sign * ds[ref].values, "k--", lw=0.8)
        ax.plot(t, sign * ds[name].values, lw=1.0)
        ax.set_ylabel(label)
    for name in ("phi", "theta", "psi"):
        axes[3].plot(t, np.degrees(np.unwrap(ds[name].values)), lw=0.8, label=name)
    axes[3].set_ylabel("attitude (deg)")
    axes[3].set_xlabel("time (s)")
    axes[3].legend(ncol=3)
    axes[0].set_title(_title(ds))
    return fig


def forces(ds):
    """The acting wrench and the command, with the limits the run flew with."""
    fig, axes = figure(3, 2, 4.5, sharex=True)
    limits = np.asarray(ds.attrs["wrench_limits"], dtype=float)
    t = ds.time.values
    for i, (ax, axis) in enumerate(zip(axes.T.flat, WRENCH_NAMES)):
        ax.plot(t, ds.force_cmd.sel(axis=axis), lw=0.5, color="0.6", label="commanded")
        ax.plot(t, ds.force.sel(axis=axis), lw=0.9, label="acting")
        for sign in (-1, 1):
            ax.axhline(sign * limits[i], **LIMIT_STYLE)
        ax.set_ylabel(f"{axis} ({'N' if i < 3 else 'N m'})")
    axes[-1, 0].set_xlabel("time (s)")
    axes[-1, 1].set_xlabel("time (s)")
    axes[0, 0].legend()
    fig.suptitle(_title(ds))
    return fig


def phase(ds):
    fig, ax = figure(1, 1, 3.0)
    ax.plot(*north_phase(ds), lw=0.9)
    sliding_line(ax, ds.attrs["K1"][0])
    ax.legend()
    ax.set_title(_title(ds))
    return fig


def lyapunov(ds):
    if "lyapunov" not in ds:
        raise ValueError("this run has no Lyapunov diagnostics (it was flown with simulation.diagnostics = false)")
    fig, (v, v_dot) = figure(2, 1, 3.6, sharex=True)
    v.semilogy(ds.time, ds.lyapunov)
    v.set_ylabel("V")
    v_dot.plot(ds.time, ds.lyapunov_dot, lw=0.7)
    v_dot.axhline(0.0, color="k", lw=0.6)
    v_dot.set_ylabel("dV/dt (1/s)")
    v_dot.set_xlabel("time (s)")
    v.set_title(_title(ds))
    return fig


FIGURES = {"path": path, "path3d": path3d, "responses": responses, "forces": forces, "phase": phase,
           "lyapunov": lyapunov}
