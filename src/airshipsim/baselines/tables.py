"""The baselines' gains tables, ``[controller.pid]`` and ``[controller.lqr]`` of a scenario: the
registry of controllers names them (``control/registry.py``: ``Controller.table``), so that the
scenario's schema takes them from it.  Pydantic only, so that a scenario's validation imports no
baseline (nor what they design with)."""

from airshipsim.io.tables import Strict, key, within
from airshipsim.model.ranges import MAX_AIRSPEED, MAX_GAIN


class PIDGains(Strict):
    """The cascaded PID baseline's gains (baselines/pid.py); the defaults fly every bundled scenario."""

    position_gain: float = key(0.2, "1/s", "position error to velocity command", ge=0, le=MAX_GAIN)
    max_speed: float = key(5.0, "m/s", "horizontal velocity command limit", gt=0, le=MAX_AIRSPEED)
    max_climb: float = key(1.0, "m/s", "vertical velocity command limit", gt=0, le=10)
    velocity_gain: float = key(40.0, "N s/m", "velocity error to force (at most 100 times the default)", ge=0, le=4000)
    velocity_integral: float = key(4.0, "N/m", "integral of the velocity error to force (at most 100 times the "
                                   "default)", ge=0, le=400)
    integral_limit: float = key(30.0, "N", "the integral term's bound (anti-windup; at most ten times the 150 N "
                                "limit)", ge=0, le=1500)
    attitude_gain: list[within(0, 2e4)] = key([20.0, 200.0, 60.0], "N m/rad", "on the roll, pitch, yaw errors "
                                              "(each at most 100 times the largest default)", min_length=3,
                                              max_length=3)
    rate_gain: list[within(0, 4e4)] = key([40.0, 400.0, 200.0], "N m s/rad", "on the rates p, q, r (each at most "
                                          "100 times the largest default)", min_length=3, max_length=3)


class LQRWeights(Strict):
    """The LQR baseline's schedule and Bryson weights (baselines/lqr.py)."""

    airspeeds: list[within(0, MAX_AIRSPEED)] = key([0.0, 2.0, 4.0, 6.0, 8.0], "m/s", "the trim airspeeds of the "
                                                    "gain schedule (each within the model's airspeeds)",
                                                    min_length=1, max_length=100)
    max_velocity_error: float = key(1.0, "m/s", "Bryson's largest velocity error", gt=0, le=MAX_AIRSPEED)
    max_rate_error: float = key(0.2, "rad/s", "Bryson's largest rate error", gt=0, le=10)
    max_position_error: float = key(5.0, "m", "Bryson's largest position error", gt=0, le=1000)
    max_angle_error: float = key(0.2, "rad", "Bryson's largest attitude error", gt=0, le=3.2)
