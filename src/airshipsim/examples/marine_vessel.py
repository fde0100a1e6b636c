"""The unified framework on a system that is not an airship: a 3-DOF marine surface vessel.

Fossen's horizontal-plane model, pose ``eta = [x, y, psi]`` (NED, rad) and body velocity
``nu = [u, v, r]``:

    eta_dot = R(psi) nu,      M nu_dot + C(nu) nu + D nu = tau

In the two-block form ``x1 = eta``, ``x2 = eta_dot = R nu``:

    x2_dot = R_dot nu + R M^-1 (-C nu - D nu)  +  R M^-1 tau  =  f2(x1, x2) + g2(x1, x2) u

so ``airshipsim.control.framework.TwoBlockLaw`` applies with ``u = tau``.  The numbers are
those of a small supply-vessel model (mass 23.8 t scaled to a 1:70 model, Fossen 2011 ch. 6),
rounded; the example tracks a circle at 0.2 m/s.
"""

import numpy as np

from airshipsim.control.framework import Gains, SwitchingLaw, TwoBlockLaw

M = np.array([[25.8, 0.0, 0.0], [0.0, 33.8, 1.0], [0.0, 1.0, 2.76]])  # rigid body + added mass
D = np.array([[2.0, 0.0, 0.0], [0.0, 7.0, 0.1], [0.0, 0.1, 0.5]])  # linear damping
M_INV = np.linalg.inv(M)


def rotation(psi):
    c, s = np.cos(psi), np.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def coriolis(nu):
    """Coriolis-centripetal matrix ``C(nu)`` of the symmetric ``M`` (Fossen eq. 6.43)."""
    u, v, r = nu
    c13 = -M[1, 1] * v - M[1, 2] * r
    c23 = M[0, 0] * u
    return np.array([[0.0, 0.0, c13], [0.0, 0.0, c23], [-c13, -c23, 0.0]])


def body_velocity(x1, x2):
    return rotation(x1[2]).T @ x2


def f2(x1, x2, t):
    nu = body_velocity(x1, x2)
    R = rotation(x1[2])
    R_dot = R @ np.array([[0.0, -nu[2], 0.0], [nu[2], 0.0, 0.0], [0.0, 0.0, 0.0]])
    return R_dot @ nu + R @ M_INV @ (-(coriolis(nu) + D) @ nu)


def g2(x1, x2, t):
    return rotation(x1[2]) @ M_INV


def circle(t, radius=5.0, speed=0.2):
    """Reference ``(eta_d, eta_d_dot, eta_d_ddot)`` on a circle, heading along it."""
    w = speed / radius
    p = radius * np.array([np.sin(w * t), 1 - np.cos(w * t)])
    p_dot = speed * np.array([np.cos(w * t), np.sin(w * t)])
    p_ddot = speed * w * np.array([-np.sin(w * t), np.cos(w * t)])
    return (np.array([p[0], p[1], w * t]), np.array([p_dot[0], p_dot[1], w]),
            np.array([p_ddot[0], p_ddot[1], 0.0]))


def run(variant="bsmc", t_end=120.0, dt=0.01, plot=False):
    """Track the circle from a 2 m, 30 deg offset; returns ``(t, errors)`` with the position and
    heading errors ``z1`` (n, 3)."""
    gains = Gains(K1=np.full(3, 0.5), Lambda1=np.full(3, 0.2), Lambda2=np.full(3, 1.0),
                  Lambda_s=np.full(3, 0.05), switching=SwitchingLaw.SAT, epsilon=0.05)
    law = TwoBlockLaw(f2, g2, gains, variant)
    steps = int(round(t_end / dt))
    t = dt * np.arange(steps + 1)
    x1, x2 = np.array([-2.0, 0.0, np.radians(30.0)]), np.zeros(3)
    errors = np.empty((steps + 1, 3))

    def rhs(state, t_k, tau):
        a, b = state[:3], state[3:]
        return np.concatenate([b, f2(a, b, t_k) + g2(a, b, t_k) @ tau])

    for k in range(steps + 1):
        tau, (z1, *_rest) = law(t[k], x1, x2, circle)
        errors[k] = z1
        if k == steps:
            break
        s = np.concatenate([x1, x2])
        k1 = rhs(s, t[k], tau)
        k2 = rhs(s + 0.5 * dt * k1, t[k], tau)
        k3 = rhs(s + 0.5 * dt * k2, t[k], tau)
        k4 = rhs(s + dt * k3, t[k], tau)
        s = s + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        x1, x2 = s[:3], s[3:]
    if plot:
        import matplotlib.pyplot as plt

        plt.plot(t, errors)
        plt.xlabel("time (s)")
        plt.ylabel("z1 (m, m, rad)")
        plt.show()
    return t, errors
