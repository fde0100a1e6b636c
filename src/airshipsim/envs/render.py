"""Frames of the Gymnasium environments: the flight seen from above, as an RGB array.

A frame (400 x 400 pixels) draws, North up and East to the right, the mission's reference (the
virtual circle around the target, or the sampled path) in grey, the track flown so far in blue,
and the airship as an arrow along its heading at its position; its title gives the time, the
altitude and the distance to the reference point.  Matplotlib draws it off screen (the Agg canvas);
the ``"human"`` mode shows the frames in a window.
"""

import math

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from airshipsim.model.frames import euler_from_quaternion
from airshipsim.model.state import POSITION, QUATERNION
from airshipsim.sim.blocks.reference import CIRCLE

FRAME_INCHES, FRAME_DPI = 4.0, 100  # 400 x 400 pixels
MARGIN = 10.0  # m around what the frame shows


def reference_ne(reference) -> np.ndarray:
    """The reference's horizontal points (m, columns North and East): the virtual circle, or the path."""
    if reference.kind == CIRCLE:
        angle = np.linspace(0.0, 2.0 * math.pi, 73)
        return reference.target[0:2] + reference.radius * np.column_stack([np.cos(angle), np.sin(angle)])
    return reference.eta[::2, 0:2]


def draw_frame(sim, m, track: np.ndarray) -> np.ndarray:
    """The frame (H, W, 3) uint8 of the simulator ``sim`` at its measurement ``m`` after flying
    ``track`` (k, 3) NED, m."""
    reference = reference_ne(sim.loop.spec.reference.params)
    shown = np.vstack([reference, track[:, 0:2]])
    low, high = shown.min(axis=0) - MARGIN, shown.max(axis=0) + MARGIN
    centre, half = (low + high) / 2.0, (high - low).max() / 2.0
    figure = Figure(figsize=(FRAME_INCHES, FRAME_INCHES), dpi=FRAME_DPI)
    canvas = FigureCanvasAgg(figure)
    axes = figure.add_axes((0.18, 0.11, 0.78, 0.8))
    axes.plot(reference[:, 1], reference[:, 0], color="0.6", lw=1.5)
    axes.plot(track[:, 1], track[:, 0], color="tab:blue", lw=1.2)
    north, east, down = sim.X[POSITION]
    _, _, psi = euler_from_quaternion(sim.X[QUATERNION])
    arrow = 0.12 * half
    axes.annotate("", xy=(east + arrow * math.sin(psi), north + arrow * math.cos(psi)), xytext=(east, north),
                  arrowprops=dict(arrowstyle="-|>", color="tab:red", lw=2))
    axes.set_xlim(centre[1] - half, centre[1] + half)
    axes.set_ylim(centre[0] - half, centre[0] + half)
    axes.set_aspect("equal")
    axes.set_xlabel("East (m)")
    axes.set_ylabel("North (m)")
    distance = float(np.linalg.norm(sim.X[POSITION] - m.eta_d[0:3]))
    axes.set_title(f"t = {m.t:.1f} s   altitude {-down:.1f} m   {distance:.1f} m off", fontsize=9)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[:, :, 0:3].copy()


def show_frame(frame: np.ndarray, window, fps: float):
    """Show ``frame`` in ``window`` (a Matplotlib figure and image; None: open one) for 1 / ``fps`` s."""
    import matplotlib.pyplot as plt

    if window is None:
        figure = plt.figure(figsize=(FRAME_INCHES, FRAME_INCHES), dpi=FRAME_DPI)
        axes = figure.add_axes((0, 0, 1, 1))
        axes.axis("off")
        window = (figure, axes.imshow(frame))
        plt.show(block=False)
    else:
        window[1].set_data(frame)
    plt.pause(1.0 / fps)
    return window


def close_window(window) -> None:
    import matplotlib.pyplot as plt

    plt.close(window[0])
