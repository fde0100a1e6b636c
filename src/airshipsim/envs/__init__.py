"""Gymnasium environments (``import airshipsim.envs`` registers them):

* ``airshipsim/Positioning-v0``: positioning-actual (reach and hold the virtual circle);
* ``airshipsim/PathTracking-v0``: mission-3d (the paper's 3-D mission, 495 s);
* ``airshipsim/VelocityTracking-v0``: velocity-tracking.

``gymnasium.make("airshipsim/Positioning-v0", action="actuators", frame_skip=1,
randomization=None, ...)``: see :class:`airshipsim.envs.airship_env.AirshipEnv`.
"""

from gymnasium.envs.registration import register

from airshipsim.envs.airship_env import AirshipEnv, Randomization

TASKS = {"Positioning-v0": "positioning-actual", "PathTracking-v0": "mission-3d",
         "VelocityTracking-v0": "velocity-tracking"}

for _name, _scenario in TASKS.items():
    register(id=f"airshipsim/{_name}", entry_point="airshipsim.envs.airship_env:AirshipEnv",
             kwargs={"scenario": _scenario}, disable_env_checker=False)

__all__ = ["AirshipEnv", "Randomization", "TASKS"]
