"""Four tilting thrusters and the tail surfaces: the actuator wrench ``f(u)``.

Actuator vector (modeling.tex) ``u = [delta_e, delta_r, delta_1..4, delta_v1..4]``: elevator and
rudder deflections (rad), thrusts ``delta_i`` (N, >= 0) and vectoring angles ``delta_vi`` (rad)
about body ``y``.  Thruster ``i`` at ``r_i`` pushes ``[cos dv, 0, -sin dv] delta_i``: ``dv = 0``
forward, ``dv = +90 deg`` up.  Allocation works with the virtual pair
``X_i = delta_i cos dv_i``, ``Z_i = -delta_i sin dv_i`` (physics.md section 5), in which the
wrench is linear: ``f = B(x) nu`` with ``nu = [delta_e, delta_r, X_1, Z_1, ..., X_4, Z_4]``.
"""

import math

from airshipsim.jit import block, kernel
from airshipsim.model.aerodynamics import surface_effectiveness


@block
def effectiveness_matrix(P, x, rho, B):
    """``B(x)`` (6, 10) with ``f = B nu``; the tail-surface columns scale with ``u_f |u_f|``."""
    surface_effectiveness(P, x, rho, B[:, 0:2])
    for i in range(4):
        r = P.thruster_position[i]
        cx = 2 + 2 * i
        cz = cx + 1
        B[0, cx], B[1, cx], B[2, cx] = 1.0, 0.0, 0.0
        B[3, cx], B[4, cx], B[5, cx] = 0.0, r[2], -r[1]
        B[0, cz], B[1, cz], B[2, cz] = 0.0, 0.0, 1.0
        B[3, cz], B[4, cz], B[5, cz] = r[1], -r[0], 0.0


@kernel
def virtual_inputs(u, nu):
    """``nu = [delta_e, delta_r, X_1, Z_1, ...]`` of the actuator vector ``u`` (10,)."""
    nu[0] = u[0]
    nu[1] = u[1]
    for i in range(4):
        nu[2 + 2 * i] = u[2 + i] * math.cos(u[6 + i])
        nu[3 + 2 * i] = -u[2 + i] * math.sin(u[6 + i])


@kernel
def actuator_inputs(nu, u):
    """Inverse of ``virtual_inputs``: ``delta_i = |(X, Z)|``, ``delta_vi = atan2(-Z, X)``."""
    u[0] = nu[0]
    u[1] = nu[1]
    for i in range(4):
        X, Z = nu[2 + 2 * i], nu[3 + 2 * i]
        u[2 + i] = math.sqrt(X * X + Z * Z)
        u[6 + i] = math.atan2(-Z, X)


@block
def virtual_wrench(P, x, rho, nu, B, out):
    """Wrench ``f = B(x) nu`` (6,) of the virtual inputs ``nu`` (10,); ``B`` (6, 10) scratch."""
    effectiveness_matrix(P, x, rho, B)
    for i in range(6):
        acc = 0.0
        for j in range(10):
            acc += B[i, j] * nu[j]
        out[i] = acc


@block
def actuator_wrench(P, x, rho, u, B, nu, out):
    """Wrench ``f(u)`` (6,) of thrusters and tail surfaces; ``B`` (6, 10), ``nu`` (10,) scratch."""
    virtual_inputs(u, nu)
    virtual_wrench(P, x, rho, nu, B, out)
