"""The airship's modes from the eigenvalues of the linearised plant over an airspeed range.

Each eigenvalue is named after its eigenvector, with velocities scaled by 1 m/s, rates and
angles by 0.1 rad/s and 0.1 rad, the altitude by the climb rate ``|lambda| D`` it implies
(positions N, E are neutral and left out).  The eigenvector is first longitudinal
(u_a, w_a, q, theta, D) or lateral (v_a, p, r, phi, psi), as in the picture of Cook, Lipscombe
and Goineau ("Analysis of the stability modes of the non-rigid airship", The Aeronautical
Journal, 2000): an oscillation is then the ``pitch pendulum`` or the ``roll pendulum``, except
the slow ``heave`` oscillation of the buoyancy in the density gradient; a real mode is named
after the group that dominates it: ``surge`` (u_a), ``heave`` (w_a, D), ``pitch subsidence``
(theta, q), ``roll subsidence`` (phi, p) or ``yaw-sideslip`` (v_a, r, psi), except two that keep
one name at every airspeed whatever state dominates their weighed eigenvector there:

* ``altitude``: the slow real mode (|lambda| below 1e-2 /s, a time constant of minutes) of the
  altitude alone (its eigenvector, the altitude weighed by 1 m rather than by the climb rate, is
  D above every other state): the buoyancy's return in the density gradient in forward flight;
* ``heave subsidence``: the real longitudinal mode in which w_a holds at least a quarter of the
  weight and w_a with (theta, q) most of it: the angle of attack's subsidence, pure heave at low
  airspeed, with pitch joining it as the fins gain authority (at 15 m/s pitch weighs a little
  more than heave, and the mode was named a pitch subsidence there and heave below).
"""

from dataclasses import dataclass

import numpy as np

from airshipsim.analysis.linearize import EULER_STATE_NAMES, linearize

_SCALE = dict(u_a=1.0, v_a=1.0, w_a=1.0, p=0.1, q=0.1, r=0.1, N=np.inf, E=np.inf, D=1.0,
              phi=0.1, theta=0.1, psi=0.1)  # D is weighed by |lambda|: the climb rate it implies
_LONGITUDINAL = {"surge": ("u_a",), "heave": ("w_a", "D"), "pitch subsidence": ("theta", "q")}
_LATERAL = {"roll subsidence": ("phi", "p"), "yaw-sideslip": ("v_a", "r", "psi")}
SLOW_MODE = 1e-2  # 1/s: a real mode slower than this, of the altitude alone, is the altitude mode
HEAVE_SHARE = 0.25  # of the longitudinal weight: w_a above it, with pitch most of it, is the heave subsidence


@dataclass(frozen=True)
class Mode:
    airspeed: float  # m/s
    name: str
    eigenvalue: complex  # 1/s
    dominant: tuple[str, ...] = ()  # the states of the largest scaled eigenvector entries, largest first

    @property
    def frequency(self) -> float:
        """Natural frequency ``|lambda|`` (rad/s)."""
        return abs(self.eigenvalue)

    @property
    def period(self) -> float:
        """Period (s) of an oscillatory mode, ``inf`` for a real one."""
        return 2 * np.pi / abs(self.eigenvalue.imag) if self.eigenvalue.imag != 0 else np.inf

    @property
    def damping(self) -> float:
        """Damping ratio (negative for an unstable mode)."""
        return -self.eigenvalue.real / abs(self.eigenvalue) if self.eigenvalue != 0 else 0.0

    @property
    def time_constant(self) -> float:
        """``1/|Re(lambda)|`` (s)."""
        return 1.0 / abs(self.eigenvalue.real) if self.eigenvalue.real != 0 else np.inf


def classify(sys, airspeed: float, tolerance: float = 1e-6) -> list[Mode]:
    """Named modes of a linearised plant (one per eigenvalue pair, neutral ones skipped)."""
    values, vectors = np.linalg.eig(sys.A)
    scale = np.array([_SCALE[name] for name in EULER_STATE_NAMES])
    modes = []
    for value, vector in zip(values, vectors.T):
        if abs(value) < tolerance or value.imag < 0:
            continue
        raw = np.abs(vector) / scale
        weight = raw.copy()
        weight[EULER_STATE_NAMES.index("D")] *= abs(value)
        dominant = tuple(EULER_STATE_NAMES[i] for i in np.argsort(-weight)[:3] if weight[i] > 0.1 * weight.max())
        altitude = value.imag == 0 and abs(value) < SLOW_MODE and EULER_STATE_NAMES[int(np.argmax(raw))] == "D"
        modes.append(Mode(airspeed, "altitude" if altitude else mode_name(weight, value), complex(value), dominant))
    return sorted(modes, key=lambda m: (m.name, abs(m.eigenvalue)))


def mode_name(weight: np.ndarray, value: complex) -> str:
    """Name of a mode from its scaled eigenvector magnitudes ``weight`` (one per state)."""
    def energy(states):
        return sum(weight[EULER_STATE_NAMES.index(s)] ** 2 for s in states)

    groups = _LONGITUDINAL if energy(sum(_LONGITUDINAL.values(), ())) >= energy(sum(_LATERAL.values(), ())) \
        else _LATERAL
    score = {name: energy(states) for name, states in groups.items()}
    dominant = max(score, key=score.get)
    if value.imag == 0:
        total = sum(score.values())
        heave = groups is _LONGITUDINAL and score["heave"] >= HEAVE_SHARE * total and (
            score["heave"] + score["pitch subsidence"] >= 0.5 * total)
        return "heave subsidence" if heave else dominant
    if groups is _LATERAL:
        return "roll pendulum"
    return "heave" if dominant == "heave" and score["heave"] > 10 * score["pitch subsidence"] else "pitch pendulum"


def mode_table(airspeeds=None, **trim_options) -> list[Mode]:
    """Modes at each airspeed (m/s) of the given range (default 0 to 15 by 1), in wrench mode
    unless told otherwise."""
    airspeeds = np.arange(0.0, 15.01, 1.0) if airspeeds is None else airspeeds
    table = []
    for V in airspeeds:
        table.extend(classify(linearize(airspeed=float(V), **trim_options), float(V)))
    return table


def plot_modes(table: list[Mode], path):
    """Real part and frequency of every named mode against airspeed, saved to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from airshipsim.io.outputs import save_figure

    fig, (ax_re, ax_im) = plt.subplots(2, 1, figsize=(7.0, 6.0), sharex=True, constrained_layout=True)
    names = sorted({m.name for m in table})
    for colour, name in zip(plt.cm.tab10.colors, names):
        ms = [m for m in table if m.name == name]
        V = [m.airspeed for m in ms]
        ax_re.plot(V, [m.eigenvalue.real for m in ms], "o", color=colour, label=name, ms=4)
        ax_im.plot(V, [abs(m.eigenvalue.imag) for m in ms], "o", color=colour, ms=4)
    ax_re.axhline(0.0, color="k", lw=0.8)
    ax_re.set_ylabel("Re(lambda) (1/s)")
    ax_im.set_ylabel("|Im(lambda)| (rad/s)")
    ax_im.set_xlabel("airspeed V_t (m/s)")
    ax_re.legend(ncol=3, fontsize=8)
    ax_re.set_title("NOAMAY open-loop modes (linearised, level flight into the wind)")
    save_figure(fig, path, dpi=150)
    plt.close(fig)
    return path
