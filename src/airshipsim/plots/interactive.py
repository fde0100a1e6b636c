"""An interactive 3-D trajectory for the reports (plotly): the flown paths, the reference, and the
airship's attitude along each path (its nose, body x, as cones), with plotly's JavaScript
embedded so that the page works with no network."""

import numpy as np

from airshipsim.plots.style import controller_colour, controller_label

LINE_POINTS = 2000  # a path is drawn with about this many points
ATTITUDE_MARKS = 25  # nose cones along each path
CONE_SHARE = 0.03  # a cone's length, a share of the reference's largest extent


def _every(n: int, count: int) -> int:
    return max(1, n // count)


def nose(ds, index) -> np.ndarray:
    """The body x axis (the nose) in NED at the samples ``index``, from the ZYX Euler angles:
    ``(cos theta cos psi, cos theta sin psi, -sin theta)``."""
    theta, psi = ds.theta.values[index], ds.psi.values[index]
    return np.column_stack([np.cos(theta) * np.cos(psi), np.cos(theta) * np.sin(psi), -np.sin(theta)])


def trajectory_3d(runs: dict, title: str, div_id: str = "trajectory-3d") -> str:
    """An HTML ``<div>`` (with plotly.js inline) of the runs ``{label: dataset}`` in East, North,
    altitude; the first run's reference dashed; cones along each path point the nose."""
    import plotly.graph_objects as go

    fig = go.Figure()
    first = next(iter(runs.values()))
    step = _every(first.sizes["time"], LINE_POINTS)
    fig.add_trace(go.Scatter3d(x=first.E_ref.values[::step], y=first.N_ref.values[::step],
                               z=-first.D_ref.values[::step], mode="lines", name="reference",
                               line={"color": "black", "dash": "dash", "width": 2}))
    extent = max(float(np.ptp(first[a].values)) for a in ("N_ref", "E_ref", "D_ref")) or 10.0
    for label, ds in runs.items():
        controller = ds.attrs.get("controller", label)
        color = controller_colour(controller)
        n = ds.sizes["time"]
        line = slice(None, None, _every(n, LINE_POINTS))
        fig.add_trace(go.Scatter3d(x=ds.E.values[line], y=ds.N.values[line], z=-ds.D.values[line], mode="lines",
                                   name=controller_label(controller), line={"color": color, "width": 4}))
        marks = np.arange(0, n, _every(n, ATTITUDE_MARKS))
        x = CONE_SHARE * extent * nose(ds, marks)
        fig.add_trace(go.Cone(x=ds.E.values[marks], y=ds.N.values[marks], z=-ds.D.values[marks],
                              u=x[:, 1], v=x[:, 0], w=-x[:, 2], sizemode="scaled", sizeref=0.5,
                              anchor="tail", showscale=False, colorscale=[[0, color], [1, color]],
                              name=f"{controller_label(controller)} attitude", showlegend=False))
    fig.update_layout(title=title, height=560, margin={"l": 0, "r": 0, "t": 40, "b": 0},
                      scene={"xaxis_title": "East (m)", "yaxis_title": "North (m)", "zaxis_title": "altitude (m)",
                             "aspectmode": "manual", "aspectratio": {"x": 1, "y": 1, "z": 0.35},
                             "camera": {"eye": {"x": 1.2, "y": -1.2, "z": 0.7}}})
    return fig.to_html(full_html=False, include_plotlyjs=True, div_id=div_id)
