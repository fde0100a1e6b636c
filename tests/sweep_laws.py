"""Users' laws for the sweep tests (``module:function`` controllers)."""

import os
from collections import namedtuple
from pathlib import Path

import numba
import numpy as np

from airshipsim.control.law_contract import CompiledLaw
from airshipsim.io.tables import Strict, key

KILL_MARKER = "AIRSHIPSIM_TEST_KILL_MARKER"


def hold(t, m):
    """A PD on the position error and the attitude (enough to stay near the target)."""
    e = m.eta_d[:3] - m.eta_hat[:3]
    f = np.zeros(6)
    f[0:3] = 20.0 * e - 40.0 * m.x_hat[0:3]
    f[3:6] = -200.0 * m.x_hat[3:6]
    return f


def raising(t, m):
    """Fails after one second of flight."""
    if t > 1.0:
        raise RuntimeError("this law gives up after 1 s")
    return hold(t, m)


def kills_its_worker_once(t, m):
    """Kills its process the first time any process flies it (the marker file says it did)."""
    marker = Path(os.environ[KILL_MARKER])
    if not marker.exists():
        marker.write_text("killed")
        os._exit(9)
    return hold(t, m)


def pushes_hard(t, m):
    """A wrench no airship survives unsaturated (the ideal configuration): it diverges."""
    return np.array([1e5, 0.0, 0.0, 0.0, 0.0, 0.0])


IntegralParams = namedtuple("IntegralParams", "integral out")


@numba.njit
def _integrating(t, m, p):
    """:func:`hold` plus an integral of the position error, kept in ``p.integral``: a state."""
    for i in range(3):
        e = m.eta_d[i] - m.eta_hat[i]
        p.integral[i] += e * 0.01
        p.out[i] = 20.0 * e + 2.0 * p.integral[i] - 40.0 * m.x_hat[i]
        p.out[3 + i] = -200.0 * m.x_hat[3 + i]
    return p.out


integrating = CompiledLaw(_integrating, IntegralParams(np.zeros(3), np.zeros(6)), "integrating")


def pd_law(scenario):
    """A registered controller's factory (tests/test_registry.py): :func:`hold` for any scenario."""
    return hold


class PDGains(Strict):
    """``[controller.pdg]``: the gains of a registered controller's own table (tests/test_registry.py)."""

    kp: float = key(20.0, "N/m", "position error to force", ge=0)
    kd: float = key(40.0, "N s/m", "air velocity to force", ge=0)


def pd_gains_law(scenario):
    """A registered controller's factory whose gains are its ``[controller.pdg]`` table: :func:`hold`
    with those gains."""
    gains = scenario.controller.gains_of("pdg")

    def law(t, m):
        e = m.eta_d[:3] - m.eta_hat[:3]
        f = np.zeros(6)
        f[0:3] = gains.kp * e - gains.kd * m.x_hat[0:3]
        f[3:6] = -200.0 * m.x_hat[3:6]
        return f

    return law
