"""The elements of the metrics' sums over a flight (``airshipsim.metrics.run``), formed
in one compiled pass over its arrays by the very operations of the NumPy expressions they stand
for, so that NumPy's sums of them (in NumPy's own order) give those expressions' values bit for
bit, without the dozen temporary arrays the expressions would build."""

import math

import numpy as np

from airshipsim.jit import entry, kernel


@kernel
def _nan_max(current, value):
    """``max`` that keeps a NaN once met, as ``np.max`` does."""
    return current if math.isnan(current) or value <= current else value


@entry
def metric_elements(position, position_ref, v_ground, v_ref, force, force_cmd, force_demand, limits, tail_start,
                    merge_steps):
    """What ``airshipsim.metrics.run.run_metrics`` sums over a flight of ``k`` rows.

    ``position`` and ``position_ref`` are (N, E, D) triples of (k,) arrays (m), ``v_ground`` and
    ``v_ref`` (k, 3) m/s, ``force``, ``force_cmd`` and ``force_demand`` (the wrench entering the
    saturation) (k, 6) N and N m, ``limits`` (6,); ``tail_start`` is the first row of the last
    fifth of the flight; saturation episodes apart by fewer than ``merge_steps`` samples are one.
    Returns, with ``d`` the distance to the reference ``sqrt(sum((x - x_ref)**2))``:

    * ``d**2`` (k,), ``d.max()`` and ``d[-1]``;
    * ``-(D - D_ref)`` over the tail (k - tail_start,);
    * ``np.sum((v_ground - v_ref)**2, axis=1)`` (k,);
    * ``np.abs(force).T`` (6, k), each row contiguous like ``np.abs(force[:, j])``, the count of
      samples with ``np.abs(force_demand[:, j]) > limits[j]`` (6,), and the number of episodes
      of such samples (6,);
    * ``np.abs(force) / limits`` (k, 6) and ``np.abs(np.diff(force_cmd, n=2, axis=0)) / limits``
      (k - 2, 6).
    """
    k = force.shape[0]
    (N, E, D), (N_ref, E_ref, D_ref) = position, position_ref
    d2, d_max, d = np.empty(k), -math.inf, math.nan
    for i in range(k):
        e0, e1, e2 = N[i] - N_ref[i], E[i] - E_ref[i], D[i] - D_ref[i]
        d = math.sqrt((e0 * e0 + e1 * e1) + e2 * e2)
        d2[i] = d * d
        d_max = _nan_max(d_max, d)
    tail = np.empty(k - tail_start)
    for i in range(tail_start, k):
        tail[i - tail_start] = -(D[i] - D_ref[i])
    v_error2 = np.empty(k)
    for i in range(k):
        e0, e1, e2 = v_ground[i, 0] - v_ref[i, 0], v_ground[i, 1] - v_ref[i, 1], v_ground[i, 2] - v_ref[i, 2]
        v_error2[i] = (e0 * e0 + e1 * e1) + e2 * e2
    abs_force, saturated, over_limits = np.empty((6, k)), np.zeros(6), np.empty((k, 6))
    episodes, last_beyond = np.zeros(6), np.full(6, -1 - merge_steps)
    for i in range(k):
        for j in range(6):
            a = abs(force[i, j])
            abs_force[j, i] = a
            over_limits[i, j] = a / limits[j]
            if abs(force_demand[i, j]) > limits[j]:
                saturated[j] += 1
                episodes[j] += i - last_beyond[j] > merge_steps
                last_beyond[j] = i
    chattering = np.empty((max(k - 2, 0), 6))
    for i in range(k - 2):
        for j in range(6):
            second = (force_cmd[i + 2, j] - force_cmd[i + 1, j]) - (force_cmd[i + 1, j] - force_cmd[i, j])
            chattering[i, j] = abs(second) / limits[j]
    return d2, d_max, d, tail, v_error2, abs_force, saturated, episodes, over_limits, chattering
