"""One look for every figure: a colour per controller, IEEE column sizes, headless backend."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from airshipsim.control.registry import CONTROLLERS  # noqa: E402

OTHER_COLOUR = "#555555"  # a law that is not registered (a sweep's module:function)


def controller_colour(controller: str) -> str:
    """The registry's colour of ``controller`` (``CONTROLLERS``)."""
    entry = CONTROLLERS.get(controller)
    return entry.colour if entry else OTHER_COLOUR


def controller_label(controller: str) -> str:
    """The registry's label of ``controller``; a law that is not registered by its function's name."""
    entry = CONTROLLERS.get(controller)
    return entry.label if entry else controller.rpartition(":")[2]
COLUMN_WIDTH_IN = 3.5  # IEEE single column
LIMIT_STYLE = dict(color="0.4", lw=0.8, ls="--")

plt.rcParams.update({"font.size": 7, "axes.titlesize": 7, "axes.labelsize": 7, "legend.fontsize": 6,
                     "xtick.labelsize": 6, "ytick.labelsize": 6, "lines.linewidth": 1.0, "axes.grid": True,
                     "grid.alpha": 0.3, "savefig.dpi": 200})


def figure(rows=1, cols=1, height_in=2.4, **kw):
    return plt.subplots(rows, cols, figsize=(COLUMN_WIDTH_IN, height_in), constrained_layout=True, **kw)


def trace(ax, x, y, controller, **kw):
    """A controller's line, in its colour and with its label."""
    return ax.plot(x, y, color=controller_colour(controller), label=controller_label(controller), **kw)[0]
