"""The signals that pass between the loop's blocks (one set per run, no allocation per step).

The first six are the measurement a law sees (``airshipsim.control.law_contract.Measurement``);
the law writes ``f_cmd`` and the paper's errors; the actuation writes ``f_acting``, the wrench that
acts on the plant over the step.
"""

from typing import NamedTuple

import numpy as np


class Signals(NamedTuple):
    x_hat: np.ndarray  # (6,) measured u_a, v_a, w_a (m/s), p, q, r (rad/s): the sensors and the estimator
    eta_hat: np.ndarray  # (7,) measured N, E, D (m), q0..q3: the sensors
    wind_hat: np.ndarray  # (3,) NED wind the law uses (m/s): the estimator
    eta_d: np.ndarray  # (7,) reference: the reference block
    eta_d_dot: np.ndarray  # (7,)
    eta_d_ddot: np.ndarray  # (7,)
    f_cmd: np.ndarray  # (6,) the law's wrench (N, N m), body axes at the CV
    z1: np.ndarray  # (7,) the paper's errors (eq. imple:1 - imple:4), from the law or errors_for_record
    z1_dot: np.ndarray
    z2: np.ndarray
    z2_dot: np.ndarray
    sigma: np.ndarray
    f_acting: np.ndarray  # (6,) wrench acting over the step: the actuation
    acc: np.ndarray  # (7,) scratch of the Lyapunov diagnostics: eta_ddot
    tmp: np.ndarray  # (7,) scratch


def make_signals() -> Signals:
    z = np.zeros
    return Signals(z(6), z(7), z(3), z(7), z(7), z(7), z(6), z(7), z(7), z(7), z(7), z(7), z(6), z(7), z(7))
