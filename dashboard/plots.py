"""Pure functions from results to HoloViews elements. Nothing here solves anything."""

from __future__ import annotations

import holoviews as hv
import numpy as np

from core import THRESHOLD

COLORS = {"constant": "#7f7f7f", "initial": "#1f77b4", "coupled": "#d62728"}
hv.extension("bokeh", logo=False)  # the options below are Bokeh options

X_AXES = {"time": ("t", "time t (s)"), "position": ("x_over_l", "leading wheel position x/L")}


def frame(result, x_axis: str = "time") -> dict:
    """The arrays the plots draw, from a core Result."""
    static = result.crossing.vehicle.static_loads[:, None]
    return {
        "x_axis": x_axis,
        "t": result.t,
        "x_over_l": result.x / result.crossing.bridge.span,
        "y_constant_force": result.y_constant_force,
        "y_initial": result.y_initial,
        "y_coupled": result.y_coupled,
        "error_percent": 100 * result.error,
        "load_initial": (result.load_initial / static)[0],
        "load_coupled": (result.load_coupled / static)[0],
        "residuals": np.asarray(result.residuals, dtype=float),
        "tol": result.tol,
        "method": result.method,
    }


def _x(data: dict) -> tuple[np.ndarray, hv.Dimension]:
    key, label = X_AXES[data["x_axis"]]
    return data[key], hv.Dimension("x", label=label)


def deflection(data: dict) -> hv.Overlay:
    """Midspan deflection y/y_st, drawn downward as in the paper's Figs 4, 5 and 11."""
    x, x_dim = _x(data)
    y_dim = hv.Dimension("y", label="midspan deflection y / y_st (down)")
    curves = [
        hv.Curve((x, data["y_constant_force"]), x_dim, y_dim, label="constant moving force").opts(
            color=COLORS["constant"], line_dash="dashed"
        ),
        hv.Curve((x, data["y_initial"]), x_dim, y_dim, label="initial wheel loads (uncoupled)").opts(
            color=COLORS["initial"]
        ),
        hv.Curve((x, data["y_coupled"]), x_dim, y_dim, label="coupled vehicle").opts(color=COLORS["coupled"]),
    ]
    return hv.Overlay(curves).opts(
        hv.opts.Curve(line_width=2, tools=["hover"]),
        hv.opts.Overlay(invert_yaxis=True, legend_position="bottom_left", responsive=True, height=320,
                        title="Midspan deflection", framewise=True),
    )  # fmt: skip


def error(data: dict) -> hv.Overlay:
    """ε(t) in percent, with the ±5 % band."""
    x, x_dim = _x(data)
    limit = 100 * THRESHOLD
    band = hv.HSpan(-limit, limit).opts(color="#2ca02c", alpha=0.15, line_color="#2ca02c", line_dash="dotted")
    curve = hv.Curve((x, data["error_percent"]), x_dim, hv.Dimension("eps", label="error ε (% of y_st)")).opts(
        color=COLORS["coupled"], line_width=2, tools=["hover"]
    )
    return (band * curve).opts(
        hv.opts.Overlay(responsive=True, height=240, title="Error ε(t) = (y − y_in) / y_st", framewise=True,
                        xlabel=x_dim.label, ylabel="ε (% of y_st)")
    )  # fmt: skip


def loads(data: dict) -> hv.Overlay:
    """Wheel load over its static value, initial and coupled; below zero the tyre would lift off."""
    x, x_dim = _x(data)
    y_dim = hv.Dimension("p", label="wheel load P / (m_v g)")
    return (
        hv.HLine(0).opts(color="black", line_width=1)
        * hv.Curve((x, data["load_initial"]), x_dim, y_dim, label="initial (rigid road)").opts(color=COLORS["initial"])
        * hv.Curve((x, data["load_coupled"]), x_dim, y_dim, label="coupled").opts(color=COLORS["coupled"])
    ).opts(
        hv.opts.Curve(line_width=2, tools=["hover"]),
        hv.opts.Overlay(
            responsive=True,
            height=240,
            title="Wheel load",
            legend_position="top_right",
            framewise=True,
            xlabel=x_dim.label,
            ylabel=y_dim.label,
        ),
    )


def convergence(data: dict) -> hv.Overlay:
    """Residual history of the iteration against its tolerance."""
    residuals = data["residuals"]
    iterations = np.arange(1, len(residuals) + 1)
    dims = (hv.Dimension("iteration"), hv.Dimension("residual", label="relative residual"))
    if data["method"] != "iterative" or len(residuals) == 0:
        title = "Convergence: direct monolithic solve, no iterations"
        points = hv.Curve(([], []), *dims)
        return (points * hv.HLine(1e-4).opts(alpha=0)).opts(
            hv.opts.Overlay(responsive=True, height=220, title=title, logy=True, framewise=True)
        )
    title = f"Convergence: {len(residuals)} iterations"
    return (
        hv.Curve((iterations, residuals), *dims).opts(color="#9467bd", line_width=2, tools=["hover"])
        * hv.HLine(data["tol"]).opts(color="black", line_dash="dashed")
    ).opts(hv.opts.Overlay(responsive=True, height=220, title=title, logy=True, framewise=True))
