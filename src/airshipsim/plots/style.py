"""One look for every figure: a colour per controller, IEEE column sizes, headless backend."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"bs": "#1f77b4", "smc": "#d62728", "bsmc": "#2ca02c", "bsmc1": "#9467bd", "pid": "#7f7f7f",
          "lqr": "#ff7f0e"}
LABELS = {"bs": "BS", "smc": "SMC", "bsmc": "BSMC", "bsmc1": "BSMC-1", "pid": "PID", "lqr": "LQR"}
COLUMN_WIDTH_IN = 3.5  # IEEE single column
LIMIT_STYLE = dict(color="0.4", lw=0.8, ls="--")

plt.rcParams.update({"font.size": 7, "axes.titlesize": 7, "axes.labelsize": 7, "legend.fontsize": 6,
                     "xtick.labelsize": 6, "ytick.labelsize": 6, "lines.linewidth": 1.0, "axes.grid": True,
                     "grid.alpha": 0.3, "savefig.dpi": 200})


def figure(rows=1, cols=1, height_in=2.4, **kw):
    return plt.subplots(rows, cols, figsize=(COLUMN_WIDTH_IN, height_in), constrained_layout=True, **kw)


def trace(ax, x, y, controller, **kw):
    """A controller's line, in its colour and with its label."""
    return ax.plot(x, y, color=COLORS[controller], label=LABELS[controller], **kw)[0]
