"""Gymnasium environments, registered by ``import airshipsim.envs`` (so Gymnasium's ``module:id``
form ``gymnasium.make("airshipsim.envs:airshipsim/Positioning-v0")`` needs no import of one's own),
and by ``import airshipsim`` when Gymnasium is already imported:

* ``airshipsim/Positioning-v0``: positioning-actual (reach and hold the virtual circle);
* ``airshipsim/PathTracking-v0``: mission-3d (the paper's 3-D mission, 495 s);
* ``airshipsim/VelocityTracking-v0``: velocity-tracking.

``gymnasium.make("airshipsim/Positioning-v0", action="actuators", frame_skip=1,
randomization=None, render_mode="rgb_array", ...)``: see ``airshipsim.envs.airship_env.AirshipEnv``.
Each is registered with ``max_episode_steps`` the mission's duration in steps of the default
``frame_skip`` (``DEFAULT_FRAME_SKIP``); with another ``frame_skip`` give
``max_episode_steps=episode_steps(name, frame_skip)`` to ``gymnasium.make`` (the environment
truncates at the mission's end itself in any case).  Registering imports nothing but Gymnasium's
registry: the environment's module loads at ``gymnasium.make``.
"""

from gymnasium.envs.registration import register, registry

from airshipsim.envs.tasks import DEFAULT_FRAME_SKIP, TASKS, episode_steps

for _name, (_scenario, _, _) in TASKS.items():
    if f"airshipsim/{_name}" not in registry:
        register(id=f"airshipsim/{_name}", entry_point="airshipsim.envs.airship_env:AirshipEnv",
                 kwargs={"scenario": _scenario}, max_episode_steps=episode_steps(_name))


def __getattr__(name):
    if name in ("AirshipEnv", "Randomization"):
        from airshipsim.envs import airship_env

        return getattr(airship_env, name)
    raise AttributeError(f"module 'airshipsim.envs' has no attribute {name!r}")


__all__ = ["AirshipEnv", "Randomization", "TASKS", "DEFAULT_FRAME_SKIP", "episode_steps"]
