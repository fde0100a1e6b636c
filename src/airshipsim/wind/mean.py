"""Mean wind: constant, or with a shift (step or ramp of speed and direction)."""

import math
from dataclasses import dataclass

import numpy as np


def wind_vector(speed: float, from_deg: float) -> np.ndarray:
    """NED wind velocity (m/s) of a horizontal wind of ``speed`` blowing *from* ``from_deg``
    (deg clockwise from North: a wind from the North, 0 deg, blows towards the South)."""
    psi = math.radians(from_deg)
    return -speed * np.array([math.cos(psi), math.sin(psi), 0.0])


@dataclass(frozen=True)
class WindShift:
    """A change of the mean wind to ``speed`` from ``from_deg`` starting at ``time`` (s),
    reached after ``duration`` seconds (0: a step).  Direction turns the short way round."""

    time: float
    speed: float
    from_deg: float
    duration: float = 0.0


@dataclass(frozen=True)
class MeanWind:
    """Mean horizontal wind, ``speed`` (m/s) from ``from_deg`` (deg), with an optional shift."""

    speed: float = 0.0
    from_deg: float = 0.0
    shift: WindShift | None = None

    def sample(self, t: np.ndarray) -> np.ndarray:
        """NED wind (m/s) at the times ``t`` (s): an array of shape ``(len(t), 3)``."""
        t = np.asarray(t, dtype=float)
        speed = np.full(t.shape, self.speed)
        direction = np.full(t.shape, self.from_deg)
        if self.shift is not None:
            s = self.shift
            if s.duration > 0:
                progress = np.clip((t - s.time) / s.duration, 0.0, 1.0)
            else:
                progress = (t >= s.time).astype(float)
            turn = (s.from_deg - self.from_deg + 180.0) % 360.0 - 180.0
            speed = speed + progress * (s.speed - self.speed)
            direction = direction + progress * turn
        psi = np.radians(direction)
        return -speed[:, None] * np.stack([np.cos(psi), np.sin(psi), np.zeros_like(psi)], axis=1)
