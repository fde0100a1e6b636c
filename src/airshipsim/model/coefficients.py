"""Static aerodynamic coefficients of hull, fins and the whole airship over alpha and beta.

The wrench ``F_a1`` of ``airshipsim.model.aerodynamics.aerodynamic_wrench`` at zero body
rates, in body axes FRD, at airspeed ``V_t`` and the reference density: forces on
``qbar V^(2/3)``, moments on ``qbar V`` about the centre of volume, ``qbar = 1/2 rho V_t^2``, with
``v_a = V_t [cos a cos b, sin b, sin a cos b]``.  The parts split the same terms: ``hull`` (axial
drag, potential flow, cross flow, rotational damping), ``fins`` (lift and cross flow of the four
fins), ``total`` (both).  ``airshipsim airship --coefficients`` prints and writes the table
(docs/model.md compares it with JSBSim's ZLT-NT).
"""

import math

import numpy as np

from airshipsim.model.aerodynamics import aerodynamic_wrench

COLUMNS = ("part", "alpha_deg", "beta_deg", "CX", "CY", "CZ", "Cl", "Cm", "Cn")
DEFAULT_ANGLES_DEG = tuple(float(a) for a in range(-20, 21, 2))


def part_parameters(P) -> dict:
    """Plant parameters keeping only the hull's or only the fins' terms, and all of them."""
    hull = P._replace(fin_lift=0.0, fin_crossflow=0.0)
    fins = P._replace(drag_area=0.0, crossflow_area=0.0, crossflow_moment=0.0, potential_area=0.0,
                      potential_volume=0.0)
    return {"hull": hull, "fins": fins, "total": P}


def static_coefficients(airship, airspeed: float = 5.0, alphas_deg=DEFAULT_ANGLES_DEG,
                        betas_deg=DEFAULT_ANGLES_DEG) -> list[dict]:
    """Rows of ``COLUMNS`` for every part, angle of attack and sideslip (deg) at ``airspeed`` (m/s)."""
    if not airspeed > 0:
        raise ValueError(f"airspeed {airspeed} m/s: the coefficients need a positive airspeed")
    rho, V = airship.rho_ref, airship.volume
    qbar = 0.5 * rho * airspeed**2
    force_ref, moment_ref = qbar * V ** (2 / 3), qbar * V
    rows = []
    for part, P in part_parameters(airship.params).items():
        for alpha_deg in alphas_deg:
            for beta_deg in betas_deg:
                a, b = math.radians(alpha_deg), math.radians(beta_deg)
                x = airspeed * np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b), 0, 0, 0])
                out = np.array(aerodynamic_wrench(P, x, rho))
                coefficients = np.concatenate([out[0:3] / force_ref, out[3:6] / moment_ref])
                rows.append(dict(zip(COLUMNS, (part, float(alpha_deg), float(beta_deg), *map(float, coefficients)))))
    return rows


def format_cuts(rows: list[dict]) -> str:
    """The alpha sweep at beta = 0 and the beta sweep at alpha = 0, as a fixed-width table."""
    head = f"{'part':6s} {'alpha':>6s} {'beta':>6s}" + "".join(f"{c:>9s}" for c in COLUMNS[3:])
    lines = [head]
    for row in rows:
        if row["beta_deg"] == 0.0 or row["alpha_deg"] == 0.0:
            lines.append(f"{row['part']:6s} {row['alpha_deg']:6.1f} {row['beta_deg']:6.1f}"
                         + "".join(f"{row[c]:9.4f}" for c in COLUMNS[3:]))
    return "\n".join(lines)
