"""Positioning with a virtual circular target (section II.B, IV.A; Azinheira et al. 2006).

The reference position is the point of a horizontal circle of radius ``R`` around the point of
interest that is nearest the airship (the airship itself once inside the circle), at the target
altitude; the reference attitude is level with the nose towards the point of interest.  The
wind pushes the airship to the circle's downwind side, where "towards the point" is "into the
wind": one degree of freedom is left to the final position, and the airship settles nose into
the wind, a condition of its stability.  ``eta_d`` is treated as constant (``eta_d_dot = 0``), as
in the paper's positioning task.
"""

import math

from airshipsim.jit import kernel

HEADING_HOLD_RADIUS = 0.5  # m: closer than this to the point, the reference heading is held


@kernel
def level_quaternion(psi, out):
    """Unit quaternion of a level attitude with heading ``psi`` (rad)."""
    out[0] = math.cos(0.5 * psi)
    out[1] = 0.0
    out[2] = 0.0
    out[3] = math.sin(0.5 * psi)


@kernel
def circle_reference(target, radius, eta, heading, eta_d):
    """Fill ``eta_d`` (7,) for the airship at ``eta``; returns the reference heading (rad).

    ``target`` is the NED point of interest (m), ``radius`` the virtual circle (m), ``heading``
    the previous reference heading (held near the point).
    """
    dN = eta[0] - target[0]
    dE = eta[1] - target[1]
    d = math.sqrt(dN * dN + dE * dE)
    if d > radius:
        eta_d[0] = target[0] + radius * dN / d
        eta_d[1] = target[1] + radius * dE / d
    else:
        eta_d[0] = eta[0]
        eta_d[1] = eta[1]
    eta_d[2] = target[2]
    psi = math.atan2(-dE, -dN) if d > HEADING_HOLD_RADIUS else heading
    level_quaternion(psi, eta_d[3:7])
    return psi
