"""The plant's state and its named parts (DESIGN.md's conventions; eq. ``dinamica:airship:reformulada``).

``X = [x; eta]`` (13,): the paper's ``x = [u_a, v_a, w_a, p, q, r]``, the air velocity in body
axes (m/s) and the body rates (rad/s), and ``eta = [N, E, D, q0, q1, q2, q3]``, the NED position
(m) and the attitude's unit quaternion (scalar first).  The compiled code indexes the state by
these names (Numba takes them as constants).
"""

STATE_NAMES = ("u_a", "v_a", "w_a", "p", "q", "r", "N", "E", "D", "q0", "q1", "q2", "q3")
N_STATE = 13

VELOCITY = slice(0, 6)  # x: air velocity and body rates
AIR_VELOCITY = slice(0, 3)  # v_a = (u_a, v_a, w_a), m/s, body axes
RATES = slice(3, 6)  # omega = (p, q, r), rad/s
POSE = slice(6, 13)  # eta: position and attitude
POSITION = slice(6, 9)  # (N, E, D), m
QUATERNION = slice(9, 13)  # (q0, q1, q2, q3)
NORTH, EAST, DOWN = 6, 7, 8  # the position's components (D: positive down, the altitude is -X[DOWN])
Q2 = 11  # the quaternion's y component (level flight: pitch = 2 asin q2)
