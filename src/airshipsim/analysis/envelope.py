"""The reachable wrench: what the ten actuators can give each wrench axis, over airspeed.

In level flight at airspeed ``V`` (body velocity ``(V, 0, 0)``, no rates, the reference altitude's
air density) the actuators' wrench is linear in the virtual inputs, ``f = B(V) nu``
(``airshipsim.model.propulsion``): the tail surfaces' columns scale with ``V^2``, the thrusters'
do not depend on ``V``.  Three extents per axis ``i`` (N or N m):

* ``alone``: the largest ``|f_i|`` with every other axis free, each thruster anywhere in its thrust
  disc ``X^2 + Z^2 <= delta_max^2`` and each surface within its deflection: in closed form,
  ``sum_surfaces |B_ij| delta_max + sum_thrusters delta_max |(B_iX, B_iZ)|``;
* ``low_at_trim``, ``high_at_trim``: the range of ``f_i`` with the five other axes held at the
  wrench that trims level flight at ``V`` (``airshipsim.analysis.trim.trim``), a linear
  programme on the discs replaced by their inscribed ``DISC_SIDES``-gons (within 0.1 %);
  NaN where the actuators cannot trim that flight at all;
* ``allocation``: the extent within the allocation's own bounds, the disc's inscribed square
  (``airshipsim.model.allocation.axis_reach``): what a flight in actuator mode, or in wrench
  mode with ``actuation.limits = "actuators"``, bounds the law's wrench by.

None of the actuators gives a side force but the rudders: Fy is zero at hover and grows as
``V^2``, where the paper grants 30 N at every speed (a lateral thrust source this model does not
have).  The thrusters' moment arms give Mx far beyond the paper's 10 N m.
"""

import math

import numpy as np
from scipy.optimize import linprog

from airshipsim.analysis.trim import trim
from airshipsim.io.outputs import save_figure
from airshipsim.model.airship import Airship, load_airship
from airshipsim.model.allocation import wrench_reach
from airshipsim.model.propulsion import effectiveness_matrix

AXES = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
UNITS = ("N", "N", "N", "N m", "N m", "N m")
DISC_SIDES = 64  # the thrust disc's inscribed polygon in the held-axes programme (cos(pi/64): 0.12 % inside)
COLUMNS = ("airspeed_m_s", "axis", "unit", "alone", "low_at_trim", "high_at_trim", "allocation", "paper_limit")


def _effectiveness(airship: Airship, airspeed: float) -> np.ndarray:
    B = np.zeros((6, 10))
    effectiveness_matrix(airship.params, np.array([airspeed, 0, 0, 0, 0, 0]), airship.rho_ref, B)
    return B


def alone_reach(airship: Airship, airspeed: float) -> np.ndarray:
    """The ``alone`` extent (6,) at ``airspeed`` (m/s): see the module docstring."""
    P, B = airship.params, _effectiveness(airship, airspeed)
    surfaces = np.abs(B[:, 0:2]) @ P.u_max[0:2]
    thrusters = sum(P.u_max[2 + i] * np.hypot(B[:, 2 + 2 * i], B[:, 3 + 2 * i]) for i in range(4))
    return surfaces + thrusters


def _disc_constraints(airship: Airship):
    """``A_ub nu <= b_ub`` of the four thrust discs' inscribed polygons, and the surfaces' bounds."""
    P = airship.params
    angles = 2 * math.pi * np.arange(DISC_SIDES) / DISC_SIDES
    rows, bounds = [], []
    for i in range(4):
        block = np.zeros((DISC_SIDES, 10))
        block[:, 2 + 2 * i], block[:, 3 + 2 * i] = np.cos(angles), np.sin(angles)
        rows.append(block)
    A_ub = np.vstack(rows)
    b_ub = np.repeat(P.u_max[2:6] * math.cos(math.pi / DISC_SIDES), DISC_SIDES)
    bounds = [(-P.u_max[0], P.u_max[0]), (-P.u_max[1], P.u_max[1])] + [(None, None)] * 8
    return A_ub, b_ub, bounds


def held_range(airship: Airship, airspeed: float) -> tuple[np.ndarray, np.ndarray]:
    """``(low_at_trim, high_at_trim)`` (6,) at ``airspeed``: each axis's range with the other
    five at the level-flight trim wrench (NaN where that trim is out of reach)."""
    B = _effectiveness(airship, airspeed)
    held = trim(airspeed=airspeed, airship=airship).wrench
    A_ub, b_ub, bounds = _disc_constraints(airship)
    low, high = np.full(6, np.nan), np.full(6, np.nan)
    for axis in range(6):
        others = [j for j in range(6) if j != axis]
        for sign, out in ((1.0, high), (-1.0, low)):
            solution = linprog(-sign * B[axis], A_ub=A_ub, b_ub=b_ub, A_eq=B[others], b_eq=held[others],
                               bounds=bounds, method="highs")
            if solution.status == 0:
                out[axis] = float(B[axis] @ solution.x)
    return low, high


def wrench_envelope(airspeeds, airship: Airship | None = None) -> list[dict]:
    """One row per airspeed (m/s) and axis, with the ``COLUMNS`` (module docstring)."""
    airship = airship or load_airship()
    if not all(math.isfinite(V) and V >= 0 for V in airspeeds):
        raise ValueError(f"airspeeds {list(airspeeds)} m/s: expected finite, non-negative airspeeds")
    P, rows = airship.params, []
    for V in airspeeds:
        alone = alone_reach(airship, V)
        low, high = held_range(airship, V)
        allocation = wrench_reach(P, np.array([V, 0, 0, 0, 0, 0]), airship.rho_ref)
        for i, axis in enumerate(AXES):
            rows.append({"airspeed_m_s": float(V), "axis": axis, "unit": UNITS[i], "alone": float(alone[i]),
                         "low_at_trim": float(low[i]), "high_at_trim": float(high[i]),
                         "allocation": float(allocation[i]), "paper_limit": float(P.wrench_max[i])})
    return rows


def format_envelope(rows: list[dict]) -> str:
    """The envelope as a text table, one line per airspeed and axis."""
    lines = [f"{'V (m/s)':>7s} {'axis':4s} {'alone':>8s} {'at trim: low':>12s} {'high':>8s} {'allocation':>10s} "
             f"{'paper':>6s}  unit"]
    for r in rows:
        lines.append(f"{r['airspeed_m_s']:7.1f} {r['axis']:4s} {r['alone']:8.1f} {r['low_at_trim']:12.1f} "
                     f"{r['high_at_trim']:8.1f} {r['allocation']:10.1f} {r['paper_limit']:6.0f}  {r['unit']}")
    return "\n".join(lines)


def plot_envelope(rows: list[dict], path) -> None:
    """Each axis's reach against airspeed beside the paper's fixed limit, to the image ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True, constrained_layout=True)
    for ax, axis, unit in zip(axes.flat, AXES, UNITS):
        mine = [r for r in rows if r["axis"] == axis]
        V = [r["airspeed_m_s"] for r in mine]
        ax.plot(V, [r["alone"] for r in mine], label="alone (thrust discs)")
        ax.plot(V, [r["allocation"] for r in mine], "--", label="allocation's bounds")
        ax.fill_between(V, [r["low_at_trim"] for r in mine], [r["high_at_trim"] for r in mine], alpha=0.25,
                        label="range, others at trim")
        ax.axhline(mine[0]["paper_limit"], color="k", lw=1, label="paper's limit")
        ax.axhline(-mine[0]["paper_limit"], color="k", lw=1)
        ax.set_title(f"{axis} ({unit})")
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("airspeed (m/s)")
    axes[0, 0].legend(fontsize=7)
    save_figure(fig, path, dpi=110)
    plt.close(fig)
