"""A Gymnasium environment of the airship on the step API (``sim/stepper.py``).

Action: a normalised wrench ``a`` in ``[-1, 1]^6``, the wrench ``a * wrench_max`` (N, N m,
body axes at the centre of volume) going through the scenario's actuation (saturation, lag, or
allocation to the actuators); with ``action = "actuators"`` (the scenario flies in actuator mode)
the ten actuators, each mapped linearly from ``[-1, 1]`` onto its range.  The action is held for
``frame_skip`` control periods (``simulation.dt`` each).

Observation (23 values, float32), from what the sensors and the estimator give (not the true
state) and the reference:

==========  =====  ========================================================================
index       unit   meaning
==========  =====  ========================================================================
0-2         m      position error ``eta_hat - eta_d`` (N, E, D)
3-6         1      measured attitude quaternion ``q0..q3``
7-10        1      reference attitude quaternion
11-13       m/s    measured air-relative velocity ``u_a, v_a, w_a`` (body axes)
14-16       rad/s  measured rates ``p, q, r``
17-19       m/s    wind estimate (NED)
20-22       m/s    reference ground velocity (NED)
==========  =====  ========================================================================

Reward per step (dimensionless, between -1.11 and 0): ``-|e| / (|e| + 10 m) - 0.1 (theta_e / pi)^2
- 0.01 |a|^2 / n``, with ``e`` the position error, ``theta_e`` the angle between the measured and
the reference attitudes and ``a`` the ``n`` normalised action values, averaged over the frames of
a step: of order one whatever ``frame_skip``, its position term near -1 far from the reference and
falling as ``|e| / 10 m`` near it.  An episode terminates when the
simulation diverges, leaves the region (position error beyond ``max_distance``) or ends on the
ground (``touched down`` or ``crashed``: ``airshipsim.sim.blocks.ground``), and is truncated at
the mission's end.  ``reset(seed=...)`` seeds everything: the
randomised conditions (mean wind speed and direction, turbulence intensity, the plant's payload,
hence its buoyancy; ``Randomization``) and the seed of the turbulence and the sensor noise.
``info`` holds plain values only: at reset the scenario's name, the seed drawn and the conditions
(``wind_speed`` m/s, ``wind_from_deg``, ``turbulence_sigma`` m/s, ``payload_kg``), at each step
``t`` (s) and ``status``; the episode's full scenario is ``env.unwrapped.scenario``.

Render modes: ``"rgb_array"`` returns a frame (``airshipsim.envs.render``: the reference path
and the track flown seen from above, the airship at its heading, the altitude and the time);
``"human"`` shows the same frames in a Matplotlib window, where a display exists.
"""

import math
import os
import sys
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from airshipsim.envs.tasks import DEFAULT_FRAME_SKIP
from airshipsim.io.tables import integer
from airshipsim.model.state import POSITION
from airshipsim.sim.open_loop import MAX_AIRSPEED, MAX_RATE
from airshipsim.sim.scenario import resolve_scenario
from airshipsim.sim.stepper import CRASHED, DIVERGED, RUNNING, TOUCHED_DOWN, Simulator

POSITION_SCALE = 10.0  # m: the reward's position error at which its term is -1/2
ATTITUDE_WEIGHT, EFFORT_WEIGHT = 0.1, 0.01
ENDS = (DIVERGED, TOUCHED_DOWN, CRASHED)  # the simulator's statuses that terminate an episode


@dataclass(frozen=True)
class Randomization:
    """Ranges drawn uniformly at each reset (``None``: the scenario's own value)."""

    wind_speed: tuple[float, float] | None = (0.0, 2.0)  # m/s, mean wind
    wind_from_deg: tuple[float, float] | None = (0.0, 360.0)  # deg, direction it blows from
    turbulence_sigma: tuple[float, float] | None = (0.0, 1.0)  # m/s, Dryden intensity
    payload_kg: tuple[float, float] | None = (-0.5, 0.5)  # kg added to a mass component: the buoyancy's margin
    payload_key: str = "mass.component.2.mass"  # which (NOAMAY: the gondola's, 22 kg)


def observation_bounds(max_distance: float) -> np.ndarray:
    """The largest magnitude of each observation: the region plus one step's travel at the divergence
    airspeed, unit quaternions, the divergence bounds of the velocities and rates, winds up to that
    airspeed."""
    reach = max_distance + MAX_AIRSPEED
    return np.array([reach] * 3 + [1.0] * 8 + [MAX_AIRSPEED] * 3 + [MAX_RATE] * 3 + [MAX_AIRSPEED] * 6,
                    dtype=np.float32)


class AirshipEnv(gym.Env):
    """The airship flying ``scenario`` (a bundled name, a file or a Scenario); see the module."""

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 10}

    def __init__(self, scenario="positioning-actual", action: str = "wrench", frame_skip: int = DEFAULT_FRAME_SKIP,
                 randomization: Randomization | None = Randomization(), max_distance: float = 200.0,
                 overrides: dict | None = None, render_mode: str | None = None):
        if action not in ("wrench", "actuators"):
            raise ValueError(f"action must be 'wrench' or 'actuators', got {action!r}")
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        modes = ["rgb_array", "human"] if has_display() else ["rgb_array"]
        if render_mode not in (None, *modes):
            raise ValueError("render_mode 'human' needs a display (none here: no DISPLAY or WAYLAND_DISPLAY); "
                             "use render_mode='rgb_array' for frames")
        self.render_mode, self.screen = render_mode, None
        extra = {"actuation__mode": "actuator"} if action == "actuators" else {}
        self.base = resolve_scenario(scenario, overrides={**extra, **(overrides or {})})
        self.action_kind, self.frame_skip = action, integer("frame_skip", frame_skip, low=1)
        self.metadata = {"render_modes": modes, "render_fps": 1.0 / (self.base.simulation.dt * self.frame_skip)}
        self.randomization, self.max_distance = randomization, float(max_distance)
        self.sim = None
        from airshipsim.model.airship import default_airship_path, load_airship

        P = load_airship(self.base.airship, self.base.airship_changes).params
        if randomization is not None and randomization.payload_kg is not None:
            self.payload = _file_value(self.base.airship or default_airship_path(), randomization.payload_key)
        self.wrench_max = P.wrench_max.copy()
        self.u_low, self.u_high = P.u_min.copy(), P.u_max.copy()
        size = 10 if action == "actuators" else 6
        self.action_space = gym.spaces.Box(-1.0, 1.0, (size,), dtype=np.float32)
        self.observation_space = gym.spaces.Box(-observation_bounds(self.max_distance),
                                                observation_bounds(self.max_distance), dtype=np.float32)

    def _scenario(self):
        """The base scenario with this episode's randomised conditions, and those conditions."""
        r, draw = self.randomization, {}
        if r is not None:
            def uniform(bounds):
                return float(self.np_random.uniform(*bounds))

            if r.wind_speed is not None:
                draw["wind__speed"] = uniform(r.wind_speed)
            if r.wind_from_deg is not None:
                draw["wind__from_deg"] = uniform(r.wind_from_deg)
            if r.turbulence_sigma is not None and self.base.wind.turbulence is not None:
                draw["wind__turbulence__sigma"] = uniform(r.turbulence_sigma)
            if r.payload_kg is not None:
                changes = dict(self.base.airship_changes)
                changes[r.payload_key] = self.payload + uniform(r.payload_kg)
                draw["airship_changes"] = changes
        draw["simulation__seed"] = int(self.np_random.integers(0, 2**31 - 1))
        scenario = resolve_scenario(self.base, overrides=draw)
        turbulence = scenario.wind.turbulence
        payload = (draw["airship_changes"][r.payload_key] - self.payload) if "airship_changes" in draw else 0.0
        conditions = {"scenario": scenario.name, "seed": scenario.simulation.seed, "wind_speed": scenario.wind.speed,
                      "wind_from_deg": scenario.wind.from_deg,
                      "turbulence_sigma": turbulence.sigma if turbulence is not None else 0.0, "payload_kg": payload}
        return scenario, conditions

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.scenario, conditions = self._scenario()
        self.sim = Simulator(self.scenario, label=f"gymnasium-{self.action_kind}")
        self.m = self.sim.reset()
        self.track = [self.sim.X[POSITION].copy()]
        if self.render_mode == "human":
            self.render()
        return self._observation(), {"t": self.m.t, **conditions}

    def command(self, action) -> np.ndarray:
        """The physical command of a normalised action (clipped to ``[-1, 1]``)."""
        a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        if self.action_kind == "actuators":
            return self.u_low + 0.5 * (a + 1.0) * (self.u_high - self.u_low)
        return a * self.wrench_max

    def step(self, action):
        command = self.command(action)
        cost, frames, status = 0.0, 0, RUNNING
        effort = EFFORT_WEIGHT * float(np.mean(np.square(np.clip(action, -1.0, 1.0))))
        for _ in range(self.frame_skip):
            self.m, status = self.sim.step(command)
            cost, frames = cost + self._error_cost(), frames + 1
            if status != RUNNING:
                break
        self.track.append(self.sim.X[POSITION].copy())
        reward = -cost / frames - effort
        error = self.m.eta_hat[0:3] - self.m.eta_d[0:3]
        left = np.linalg.norm(error) > self.max_distance
        terminated = status in ENDS or bool(left)
        truncated = status not in (RUNNING, *ENDS) and not terminated
        info = {"t": float(self.m.t), "status": "left the region" if left and status == RUNNING else status}
        if self.render_mode == "human":
            self.render()
        return self._observation(), float(reward), terminated, truncated, info

    def _error_cost(self) -> float:
        """The position and attitude terms of the reward at the current measurement (module docstring)."""
        m = self.m
        e = float(np.linalg.norm(m.eta_hat[0:3] - m.eta_d[0:3]))
        cosine = min(abs(float(np.dot(m.eta_hat[3:7], m.eta_d[3:7]))), 1.0)
        return e / (e + POSITION_SCALE) + ATTITUDE_WEIGHT * (2.0 * math.acos(cosine) / math.pi) ** 2

    def render(self):
        """The frame of ``render_mode = "rgb_array"`` ((H, W, 3) uint8), or the window's update in
        ``"human"``; None without a render mode."""
        if self.render_mode is None or self.sim is None:
            return None
        from airshipsim.envs.render import draw_frame, show_frame

        frame = draw_frame(self.sim, self.m, np.array(self.track))
        if self.render_mode == "rgb_array":
            return frame
        self.screen = show_frame(frame, self.screen, self.metadata["render_fps"])
        return None

    def close(self):
        if self.screen is not None:
            from airshipsim.envs.render import close_window

            close_window(self.screen)
            self.screen = None

    def _observation(self) -> np.ndarray:
        """The observation (module table), within the space's bounds (only a diverged state passes them)."""
        m = self.m
        values = np.concatenate([m.eta_hat[0:3] - m.eta_d[0:3], m.eta_hat[3:7], m.eta_d[3:7], m.x_hat, m.wind_hat,
                                 m.eta_d_dot[0:3]]).astype(np.float32)
        return np.clip(values, self.observation_space.low, self.observation_space.high)

    def result(self):
        """The labelled result of the episode so far (``airshipsim.simulate``'s dataset)."""
        return self.sim.result()


def has_display() -> bool:
    """Whether a window can open for ``render_mode = "human"``: on Linux, an X11 or Wayland display;
    elsewhere, assumed.  Without one this environment declares ``"rgb_array"`` alone."""
    return not sys.platform.startswith("linux") or bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _file_value(path, key: str) -> float:
    """The value at the dotted ``key`` of an airship file (an entry ``{value, unit, source}``)."""
    from airshipsim.io.errors import InputError, read_toml

    node = read_toml(path)
    try:
        for part in key.split("."):
            node = node[int(part)] if isinstance(node, list) else node[part]
        return float(node["value"] if isinstance(node, dict) else node)
    except (KeyError, IndexError, ValueError, TypeError):
        raise InputError(f"{path}: key '{key}' (the randomised payload): no such number in the airship file") from None
