"""The environments' tasks: each one's bundled scenario and its mission's length in steps."""

import math

# name -> (bundled scenario, its duration s, its dt s)
TASKS = {"Positioning-v0": ("positioning-actual", 120.0, 0.01), "PathTracking-v0": ("mission-3d", 495.0, 0.01),
         "VelocityTracking-v0": ("velocity-tracking", 60.0, 0.01)}
DEFAULT_FRAME_SKIP = 10  # control periods per environment step (AirshipEnv's default)


def episode_steps(name: str, frame_skip: int = DEFAULT_FRAME_SKIP) -> int:
    """Environment steps of task ``name`` from 0 s to its mission's end at ``frame_skip``: the
    periods ``0 .. duration / dt``, ``frame_skip`` at a time."""
    _, duration, dt = TASKS[name]
    return math.ceil((round(duration / dt) + 1) / frame_skip)
