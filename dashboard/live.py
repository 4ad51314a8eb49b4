"""The single case's four plots, as Bokeh figures whose data sources are refilled in place.

These plots change on every slider move of every session, so they skip HoloViews' per-update
machinery (15–20 ms per plot on the server, against about 0.1 ms to refill a Bokeh source;
``benchmarks/bench_server.py``). The studies' plots, drawn once per run, stay in
:mod:`vbi.dashboard.plots`. Ranges follow the data (Bokeh's DataRange1d) until the user zooms;
the reset tool returns to them. The same figures, filled once, go into reports.
"""

from __future__ import annotations

import numpy as np
from bokeh.core.properties import value
from bokeh.models import BoxAnnotation, ColumnDataSource, DataRange1d, HoverTool, Label, Legend, LegendItem, Span
from bokeh.models.renderers import GlyphRenderer
from bokeh.palettes import Category10
from bokeh.plotting import figure

from vbi import THRESHOLD

COLORS = {"constant": "#555555", "initial": "#1f5fbf", "coupled": "#c8102e", "residual": "#6a3d9a",
          "band": "#1e7d32"}  # fmt: skip
X_AXES = {"time": ("t", "time t (s)"), "position": ("x_over_l", "position of the leading wheel x/L")}
CONSTANT_LABEL, INITIAL_LABEL = "constant moving force", "initial wheel loads (uncoupled)"
SAME_LABEL = "constant force = initial loads (smooth road)"
SAME_LABEL_SHORT = "constant force = rigid road"
SHORT_LABELS = ("constant force", "rigid road", "coupled")  # the projector's legend, on one line
# Type sizes (px): the normal page, and presentation mode for a projector.
FONTS = {False: {"title": "14px", "axis": "14px", "ticks": "12px", "legend": "13px"},
         True: {"title": "20px", "axis": "20px", "ticks": "18px", "legend": "18px"}}
TOOLS = "pan,wheel_zoom,box_zoom,reset,save"
AXLE_COLORS = list(Category10[10])
GHOST = "#9a9a9a"  # the pinned case, beneath the live curves
# Each time plot's y label: (physical units?, projector?) → label.
Y_LABELS = {
    "deflection": {(False, False): "deflection y / y_st (downward)", (False, True): "y / y_st (down)",
                   (True, False): "deflection (mm, downward)", (True, True): "y (mm, down)"},
    "error": {(False, False): "error ε (% of y_st)", (False, True): "ε (% of y_st)",
              (True, False): "error ε (% of y_st)", (True, True): "ε (% of y_st)"},
    "loads": {(False, False): "wheel load P / static load", (False, True): "P / P_static",
              (True, False): "wheel load P (kN)", (True, True): "P (kN)"},
}  # fmt: skip


def frame(result, x_axis: str = "time", axle: int = 1, units: str = "paper") -> dict:
    """The arrays the plots draw, from a core Result; the loads are those of ``axle`` (1 is the leading one;
    0 for every axle). With ``units`` "physical", deflections in mm, loads in kN and positions in m."""
    static = result.crossing.vehicle.static_loads[:, None]
    physical = units == "physical"
    deflection_scale = 1000 * result.static_deflection if physical else 1.0  # y/y_st → mm
    load_scale = static / 1000 if physical else np.ones_like(static)  # P/P_static → kN, wheel by wheel
    span = result.crossing.bridge.span
    axles = len(static)
    every = axle == 0 and axles > 1
    index = min(max(axle, 1), axles) - 1
    owners = wheel_owners(result)
    vehicles = owners[-1][0]
    title = "Wheel load" if axles == 1 else f"Load on axle {index + 1} of {axles} (1 leads)"
    if vehicles > 1:
        title = f"Load on wheel {index + 1} of {axles}: vehicle {owners[index][0]}, axle {owners[index][1]}"
    if every:
        title = f"Loads on all {axles} axles: coupled solid, rigid road dashed"
        if vehicles > 1:
            title = f"Loads on all {axles} axles of {vehicles} vehicles, a colour each: coupled solid, rigid dashed"
    colors = ([AXLE_COLORS[(number - 1) % len(AXLE_COLORS)] for number, _ in owners] if vehicles > 1
              else [AXLE_COLORS[i % len(AXLE_COLORS)] for i in range(axles)])  # fmt: skip
    key = X_AXES[x_axis][0]
    along = result.x / (1.0 if physical else span)
    shown = [flight for flight in result.flights if every or flight[0] == index]
    ends = [(start, end if np.isfinite(end) else float(result.t[-1])) for _, start, end in shown]
    if key == "x_over_l":  # where the leading wheel is then
        ends = [(float(np.interp(start, result.t, along)), float(np.interp(end, result.t, along)))
                for start, end in ends]
    top = float(np.max(result.load_coupled / static * load_scale)) if ends else 0.0
    return {
        "flights": {"left": [start for start, _ in ends], "right": [end for _, end in ends], "top": [top] * len(ends)},
        "axle_labels": [f"vehicle {number}, axle {own}" for number, own in owners],
        "axle_colors": colors,
        "x_axis": x_axis,
        "t": result.t,
        "x_over_l": along,
        "y_constant_force": result.y_constant_force * deflection_scale,
        "y_initial": result.y_initial * deflection_scale,
        "y_coupled": result.y_coupled * deflection_scale,
        "error_percent": 100 * result.error,
        "load_initial": (result.load_initial / static * load_scale)[index],
        "load_coupled": (result.load_coupled / static * load_scale)[index],
        "load_title": title,
        "every_axle": every,
        "loads_initial": result.load_initial / static * load_scale,
        "loads_coupled": result.load_coupled / static * load_scale,
        "units": units,
        "residuals": np.asarray(result.residuals, dtype=float),
        "windows": result.windows,
        "window_passes": result.window_passes,
        "tol": result.tol,
        "method": result.method,
    }


def wheel_owners(result) -> list[tuple[int, int]]:
    """Each wheel's (vehicle, axle), both from 1: through the traffic, vehicle by vehicle, front axle first."""
    traffic = result.crossing.traffic
    if traffic is None:
        return [(1, axle) for axle in range(1, result.crossing.vehicle.wheels + 1)]
    return [(number, axle) for number, vehicle in enumerate(traffic.vehicles, start=1)
            for axle in range(1, vehicle.wheels + 1)]  # fmt: skip


def _figure(title: str, y_label: str, height: int, large: bool = False, **options):
    """A time plot; on a projector its toolbar sits at the side, shown on hover, so the height is the plot's."""
    plot = figure(title=title, height=height, sizing_mode="stretch_width", tools=TOOLS,
                  toolbar_location="right" if large else "above", x_range=DataRange1d(range_padding=0.02),
                  y_axis_label=y_label, **options)  # fmt: skip
    plot.toolbar.logo = None
    plot.toolbar.autohide = large
    if large:  # the mouse wheel scrolls the page (zooming is a tool to pick); few ticks, each legible
        plot.toolbar.active_scroll = None
        plot.yaxis.ticker.desired_num_ticks = 3  # in 150 px of plot: 0, 0.5, 1 rather than six crowded ticks
        plot.yaxis.ticker.mantissas = [1, 2.5, 5]
        plot.xaxis.ticker.desired_num_ticks = 5
    return plot


def lean(plot) -> None:
    """Leave out the copies of each glyph Bokeh makes for when something else is selected and for when it is muted:
    these plots select nothing and their legends hide a curve, never mute it, so the copies are never drawn, and
    each is a model more that every page builds and sends (the browser makes its own if ever needed)."""
    for renderer in plot.renderers:
        if isinstance(renderer, GlyphRenderer):
            renderer.nonselection_glyph = renderer.muted_glyph = "auto"


def _legend(plot, items: list[tuple[str, object]]) -> Legend:
    """A legend below the plot, on one line, where it covers no curve."""
    legend = Legend(items=[LegendItem(label=label, renderers=[renderer]) for label, renderer in items],
                    orientation="horizontal", location="center", click_policy="hide")  # fmt: skip
    plot.add_layout(legend, "below")
    return legend


class CasePlots:
    """The deflection, error, wheel-load and convergence figures of one session.

    The sources always exist; a figure (25–35 ms of the server's time each) is built when first
    asked for, so a page that never shows the convergence plot never pays for it.
    """

    NAMES = ("deflection", "error", "loads", "convergence")

    def __init__(self, large: bool = False, compared: bool = False):
        self.large, self.compared = large, compared  # compared: A | B's, two plots under a gauge on one screen
        self.sources = {
            "deflection": ColumnDataSource({"x": [], "y_constant_force": [], "y_initial": [], "y_coupled": []}),
            "error": ColumnDataSource({"x": [], "error": []}),
            "loads": ColumnDataSource({"x": [], "initial": [], "coupled": []}),
            "axles": ColumnDataSource({"xs": [], "initial": [], "coupled": [], "color": [], "axle": []}),
            "flights": ColumnDataSource({"left": [], "right": [], "top": []}),
            "convergence": ColumnDataSource({"iteration": [], "residual": []}),
            **{f"pinned_{name}": ColumnDataSource({"x": [], "y": []}) for name in ("deflection", "error", "loads")},
        }
        self._pinned_labels: dict = {}
        self._pinned_label = ("", False)  # the last pinned case's label and whether it is shown
        self._built: dict = {}
        self._data = None
        # The crossing's animation (vbi.dashboard.animation) moves these across the time plots, in the browser.
        self.cursors = {name: Span(location=None, dimension="height", line_color="#222222", line_width=2,
                                   line_dash="dashed", level="overlay")
                        for name in ("deflection", "error", "loads")}  # fmt: skip

    def figure(self, name: str):
        """The figure ``name`` (one of NAMES), built on first use."""
        if name not in self._built:
            self._built[name] = plot = getattr(self, f"_{name}")()
            plot.css_classes = [f"vbi-{name}"]  # for tests and screenshots to find it
            if name in self.cursors:
                plot.add_layout(self.cursors[name])
                self._add_ghost(name, plot)
            _style(plot, FONTS[self.large])
            lean(plot)
            if self._data is not None:
                self._label(name, self._data)
        return self._built[name]

    def _add_ghost(self, name: str, plot) -> None:
        """The pinned case's curve, grey beneath the live ones, named in the plot's legend (over a plot that has
        none, in a corner)."""
        ghost = plot.line("x", "y", source=self.sources[f"pinned_{name}"], color=GHOST, line_width=5, alpha=0.75,
                          level="underlay")  # fmt: skip
        ghost.tags = ["vbi-pinned"]
        text, shown = self._pinned_label
        if plot.legend:
            item = LegendItem(label=value(self._ghost_name(text)), renderers=[ghost], visible=shown)
            plot.legend[0].items = [*plot.legend[0].items, item]
            self._pinned_labels[name] = item
            return
        label = Label(x=6, y=6, x_units="screen", y_units="screen", text=text, text_color="#555555",
                      text_font_size=FONTS[self.large]["legend"], background_fill_color="white",
                      background_fill_alpha=0.8, visible=shown)  # fmt: skip
        plot.add_layout(label)
        self._pinned_labels[name] = label

    def _ghost_name(self, text: str) -> str:
        """The pinned case in a legend: on the projector, whose legends are one short line, just "A (pinned)"."""
        return "A (pinned)" if self.large else text

    def _height(self, large: int, normal: int) -> int:
        """A time plot's height: on the projector ``large`` (A | B's: 200, two under a gauge), else ``normal``."""
        return (200 if self.compared else large) if self.large else normal

    def show_pinned(self, data: dict | None, label: str) -> None:
        """Draw the pinned case (a :func:`frame`) grey behind the live curves, or none (``data`` None)."""
        columns = {"deflection": "y_coupled", "error": "error_percent", "loads": "load_coupled"}
        self._pinned_label = (label, data is not None)
        for name, column in columns.items():
            source = self.sources[f"pinned_{name}"]
            if data is None:
                if len(source.data["x"]):
                    source.data = {"x": [], "y": []}
            else:
                source.data = {"x": data[X_AXES[data["x_axis"]][0]], "y": data[column]}
            shown = self._pinned_labels.get(name)
            if isinstance(shown, LegendItem):
                shown.update(label=value(self._ghost_name(label)), visible=data is not None)  # text, not a column
            elif shown is not None:
                shown.update(text=label, visible=data is not None)

    deflection = property(lambda self: self.figure("deflection"))
    error = property(lambda self: self.figure("error"))
    loads = property(lambda self: self.figure("loads"))
    convergence = property(lambda self: self.figure("convergence"))

    @property
    def figures(self) -> dict:
        return {name: self.figure(name) for name in self.NAMES}

    def _deflection(self):
        source = self.sources["deflection"]
        plot = _figure("Midspan deflection", Y_LABELS["deflection"][False, self.large], self._height(236, 330),
                       self.large,
                       y_range=DataRange1d(flipped=True, range_padding=0.05))  # fmt: skip
        initial = plot.line("x", "y_initial", source=source, color=COLORS["initial"], line_width=3)
        # Long dashes, thick: read as dashed from the back row, drawn over the initial loads, which it may equal.
        constant = plot.line("x", "y_constant_force", source=source, color=COLORS["constant"],
                             line_width=4 if self.large else 2.5, line_dash=[14, 8] if self.large else "dashed")
        coupled = plot.line("x", "y_coupled", source=source, color=COLORS["coupled"], line_width=3)
        labels = SHORT_LABELS if self.large else (CONSTANT_LABEL, INITIAL_LABEL, "coupled vehicle")
        self._deflection_legend = _legend(plot, list(zip(labels, (constant, initial, coupled), strict=True)))
        plot.add_tools(HoverTool(renderers=[coupled], tooltips=[("x", "@x{0.000}"), ("coupled", "@y_coupled{0.000}"),
                                                                ("uncoupled", "@y_initial{0.000}")]))  # fmt: skip
        return plot

    def _error(self):
        source = self.sources["error"]
        title = "Interaction error ε(t)" if self.large else \
            "Error of ignoring interaction ε(t) = (y − y_in) / y_st"  # fmt: skip
        plot = _figure(title, Y_LABELS["error"][False, self.large], self._height(236, 260), self.large,
                       y_range=DataRange1d(range_padding=0.1))  # fmt: skip
        limit = 100 * THRESHOLD
        plot.add_layout(BoxAnnotation(bottom=-limit, top=limit, fill_color=COLORS["band"], fill_alpha=0.2,
                                      line_color=COLORS["band"], line_width=2, line_dash="dashed"))  # fmt: skip
        line = plot.line("x", "error", source=source, color=COLORS["coupled"], line_width=2.5)
        plot.add_tools(HoverTool(renderers=[line], tooltips=[("x", "@x{0.000}"), ("ε (%)", "@error{0.00}")]))
        return plot

    def _loads(self):
        source = self.sources["loads"]
        plot = _figure("Wheel load", Y_LABELS["loads"][False, self.large], 204 if self.large else 260, self.large,
                       y_range=DataRange1d(range_padding=0.1))  # fmt: skip
        if self.large:  # its plot is short on the projector: two ticks, each legible
            plot.yaxis.ticker.desired_num_ticks = 2
        plot.add_layout(Span(location=0, dimension="width", line_color="black", line_width=1))
        flights = plot.quad(left="left", right="right", bottom=0, top="top", source=self.sources["flights"],
                            fill_color="#ff7f0e", fill_alpha=0.18, line_alpha=0)  # fmt: skip
        initial = plot.line("x", "initial", source=source, color=COLORS["initial"], line_width=2.5)
        coupled = plot.line("x", "coupled", source=source, color=COLORS["coupled"], line_width=2.5)
        axles = self.sources["axles"]
        plot.multi_line("xs", "initial", source=axles, color="color", line_width=1.5, line_dash="dashed")
        every = plot.multi_line("xs", "coupled", source=axles, color="color", line_width=2.5)
        plot.add_tools(HoverTool(renderers=[every], tooltips=[("", "@axle")]))  # which vehicle's axle a line is
        legend = _legend(plot, [("initial (rigid road)", initial), ("coupled", coupled), ("in the air", flights)])
        self._flight_item = legend.items[2]  # listed only while a wheel is in the air (two-way contact: never)
        self._show_flights()
        plot.add_tools(HoverTool(renderers=[coupled], tooltips=[("x", "@x{0.000}"), ("coupled", "@coupled{0.000}"),
                                                                ("initial", "@initial{0.000}")]))  # fmt: skip
        return plot

    def _convergence(self):
        source = self.sources["convergence"]
        plot = _figure("Convergence of the iteration", "change between iterations (relative)", 220, self.large,
                       y_axis_type="log")  # fmt: skip
        plot.xaxis.axis_label = "iteration"
        plot.line("iteration", "residual", source=source, color=COLORS["residual"], line_width=2.5)
        plot.scatter("iteration", "residual", source=source, color=COLORS["residual"], size=6)
        self._tolerance = Span(location=1e-4, dimension="width", line_color="black", line_dash="dashed")
        plot.add_layout(self._tolerance)
        return plot

    def update(self, data: dict) -> None:
        """Refill every source from a :func:`frame`, and the labels of the figures built so far."""
        self._data = data
        key, _ = X_AXES[data["x_axis"]]
        x = data[key]
        self.sources["deflection"].data = {"x": x, "y_constant_force": data["y_constant_force"],
                                           "y_initial": data["y_initial"], "y_coupled": data["y_coupled"]}  # fmt: skip
        self.sources["error"].data = {"x": x, "error": data["error_percent"]}
        if data["every_axle"]:
            self.sources["loads"].data = {"x": [], "initial": [], "coupled": []}
            count = len(data["loads_coupled"])
            self.sources["axles"].data = {"xs": [x] * count, "initial": list(data["loads_initial"]),
                                          "coupled": list(data["loads_coupled"]), "color": data["axle_colors"],
                                          "axle": data["axle_labels"]}  # fmt: skip
        else:
            self.sources["loads"].data = {"x": x, "initial": data["load_initial"], "coupled": data["load_coupled"]}
            self.sources["axles"].data = {"xs": [], "initial": [], "coupled": [], "color": [], "axle": []}
        self.sources["flights"].data = data["flights"]
        self._show_flights()
        residuals = data["residuals"]
        self.sources["convergence"].data = {"iteration": np.arange(1, len(residuals) + 1), "residual": residuals}
        for name in self._built:
            self._label(name, data)

    def _show_flights(self) -> None:
        item = getattr(self, "_flight_item", None)
        flying = len(self.sources["flights"].data.get("left", ())) > 0
        if item is not None and item.visible != flying:
            item.visible = flying

    def _label(self, name: str, data: dict) -> None:
        """Titles and axis labels that follow the data (set only when they change: each is a message)."""
        plot = self._built[name]
        if name in ("deflection", "error", "loads"):
            physical = data.get("units") == "physical"
            label = X_AXES[data["x_axis"]][1]
            if physical and data["x_axis"] == "position":
                label = "position of the leading wheel x (m)"
            if plot.xaxis[0].axis_label != label:
                plot.xaxis.axis_label = label
            y_label = Y_LABELS[name][(physical, self.large)]
            if plot.yaxis[0].axis_label != y_label:
                plot.yaxis.axis_label = y_label
        if name == "loads" and plot.title.text != data["load_title"]:
            plot.title.text = data["load_title"]
        if name == "deflection":  # when the two curves coincide the legend says so, and both stay visible
            same = np.allclose(data["y_constant_force"], data["y_initial"], rtol=0, atol=1e-9)
            items = self._deflection_legend.items
            labels = (SAME_LABEL_SHORT if self.large else SAME_LABEL, "") if same else \
                (SHORT_LABELS[:2] if self.large else (CONSTANT_LABEL, INITIAL_LABEL))  # fmt: skip
            for item, label in zip(items[:2], labels, strict=True):
                if getattr(item.label, "value", item.label) != label:
                    item.label = value(label)  # a plain string would be read as a column's name
            if items[1].visible == same:
                items[1].visible = not same
        if name == "convergence":
            residuals = data["residuals"]
            iterative = data["method"] == "iterative" and len(residuals)
            title = f"Convergence: {len(residuals)} iterations" if iterative else "Convergence: direct solve"
            if iterative and data["windows"]:
                count = len(residuals)
                title = f"Convergence: marched in {data['windows']} windows, then {count} iteration{'s' * (count > 1)}"
            if plot.title.text != title:
                plot.title.text = title
            if iterative and self._tolerance.location != data["tol"]:
                self._tolerance.location = data["tol"]


def _style(plot, sizes: dict) -> None:
    plot.title.text_font_size = sizes["title"]
    for axis in (*plot.xaxis, *plot.yaxis):
        axis.axis_label_text_font_size = sizes["axis"]
        axis.major_label_text_font_size = sizes["ticks"]
    for legend in plot.legend:
        legend.label_text_font_size = legend.title_text_font_size = sizes["legend"]
