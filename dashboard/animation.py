"""The crossing, animated in the browser: the vehicles move on the deflected deck, their wheel loads drawn as
arrows, a cursor at the same instant on every time plot. Play, pause and scrub run in BokehJS from frames
solved once (vbi.frames), so no frame asks the server for anything, and the same models work in a report."""

from __future__ import annotations

import numpy as np
from bokeh.layouts import column, row
from bokeh.models import (
    Arrow,
    ColumnDataSource,
    CustomJS,
    InlineStyleSheet,
    Range1d,
    Select,
    Slider,
    Span,
    Toggle,
    VeeHead,
)
from bokeh.plotting import figure

from vbi.frames import crossing_frames

from .live import AXLE_COLORS, COLORS, FONTS, CasePlots, frame, lean, wheel_owners

FPS = 30
BODY_GAP = 1.45  # a body's underside over the road at rest, in the drawing's vertical units (the deepest dip is 1)
BODY_DEPTH = 0.5  # a body's depth
WHEEL = 0.2  # a wheel's radius
MOTION = 0.35  # the largest rise or fall of a wheel or body over the road, drawn
ARROWS = (-1.3, 0.7)  # the load arrows start below the deck, and the largest change of load is this long
SPRING = (-0.35, 10)  # a spring's place beside the axle (m) and its points; the damper sits on the other side

# Frame k of the store into the drawing's sources, the cursors to its instant, and the count of frames drawn
# (window.vbiFramesDrawn, read by the frame-rate benchmark). A source of lines (springs, dampers, bodies) keeps
# each frame's points flat, the lines of ``lengths`` points each, NaN between pieces of one line.
DRAW_JS = """
const k = Math.max(0, Math.min(slider.value, store.data.t.length - 1));
const flat = packed.data;
if (!flat.deck || !flat.deck.length) { return; }
const row = (name, size) => flat[name][0].slice(k * size, (k + 1) * size);
const lines = (name, lengths) => {
  const total = lengths.reduce((a, b) => a + b, 0), xs = row(name + "_x", total), ys = row(name + "_y", total);
  const out = {xs: [], ys: []};
  let at = 0;
  for (const n of lengths) {
    out.xs.push(Array.from(xs.slice(at, at + n)));
    out.ys.push(Array.from(ys.slice(at, at + n)));
    at += n;
  }
  return out;
};
const stations = deck_source.data.x.length, W = flat.wheels[0];
deck_source.data = {x: deck_source.data.x, y: Array.from(row("deck", stations))};
const wx = Array.from(row("wheel_x", W)), wy = Array.from(row("wheel_y", W));
wheel_source.data = {x: wx, y: wy, color: wheel_source.data.color};
arrow_source.data = {x0: wx, y0: Array.from(row("arrow_start", W)), x1: wx, y1: Array.from(row("arrow_end", W))};
spring_source.data = {...lines("spring", flat.spring_lengths[0]), color: spring_source.data.color};
damper_source.data = {...lines("damper", flat.damper_lengths[0]), color: damper_source.data.color};
body_source.data = {...lines("body", flat.body_lengths[0]), color: body_source.data.color};
for (const cursor of cursors) { cursor.location = store.data.cursor[k]; }
slider.title = store.data.clock[k];
window.vbiFramesDrawn = (window.vbiFramesDrawn || 0) + 1;
"""

# Play: every 1/FPS s, advance by the frames that ``speed`` times real time covers (the frames are spread evenly
# over the crossing's duration); at the end start again if looping, else stop; pause clears the timer.
PLAY_JS = """
const key = "vbiPlay" + toggle.id;
if (window[key]) { clearInterval(window[key]); window[key] = null; }
if (toggle.active) {
  if (slider.value >= slider.end) { slider.value = 0; }
  toggle.label = "❚❚ Pause";
  let at = slider.value;
  window[key] = setInterval(() => {
    const t = store.data.t, duration = t.length > 1 ? t[t.length - 1] - t[0] : 1;
    const step = parseFloat(speed.value) * slider.end / duration / fps;  // frames a tick at this speed
    if (slider.value >= slider.end) {
      if (loop.active) { at = 0; slider.value = 0; return; }
      clearInterval(window[key]); window[key] = null; toggle.active = false; return;
    }
    at = Math.min(Math.max(at, slider.value) + step, slider.end);
    slider.value = Math.floor(at);
  }, 1000 / fps);
} else {
  toggle.label = "▶ Play";
}
"""
# The crossing over the whole window and back: its drawing grows to the window's height, its controls with it
# (Esc or the button again to return). Bokeh's view of the layout is found by its model.
LARGER_JS = """
const header = document.querySelector("#header")  // the page's title bar stays: below it, the whole window
const top = header == null ? 0 : Math.max(0, header.getBoundingClientRect().bottom)
const LARGE_STYLE = {position: "fixed", top: `${top}px`, left: "0", width: "100vw", height: `calc(100vh - ${top}px)`,
                     "z-index": "10000", background: "white", padding: "16px", "box-sizing": "border-box",
                     overflow: "hidden"}
const view = Bokeh.index.find_one(layout)
if (view == null)
  return
const el = view.el
if (toggle.active) {
  el.dataset.vbiHeight = String(plot.height)
  el.classList.add("vbi-crossing-large")
  for (const [name, value] of Object.entries(LARGE_STYLE))  // over the layout's own sizes
    el.style.setProperty(name, value, "important")
  plot.height = Math.max(200, window.innerHeight - top - 110)
  el._vbiEscape = (event) => { if (event.key === "Escape") toggle.active = false }
  window.addEventListener("keydown", el._vbiEscape)
} else if (el.dataset.vbiHeight) {
  el.classList.remove("vbi-crossing-large")
  for (const name of Object.keys(LARGE_STYLE))
    el.style.removeProperty(name)
  plot.height = Number(el.dataset.vbiHeight)
  delete el.dataset.vbiHeight
  window.removeEventListener("keydown", el._vbiEscape)
}
"""
SPEEDS = ("0.05", "0.1", "0.25", "0.5", "1")  # × real time; slow motion by default: the coupling shows
DEFAULT_SPEED = "0.1"


def frame_store(frames: dict, result, x_axis: str = "time", units: str = "paper") -> tuple[dict, dict]:
    """The columns for ``frames`` (vbi.frames.crossing_frames of ``result``): each frame's instant, cursor and
    clock; and everything drawn, in the drawing's units (x in m; vertically, the deepest dip of the deck is 1),
    frame by frame, flattened into one array each (a source of one row): the deck, the wheels on it risen by their
    tyres' stretch, each suspension's spring and damper up to its body, the bodies through the points over their
    axles (bounce and pitch), and the arrows of each wheel's change of load P − P_static."""
    largest = frames["largest"] or 1.0
    deck = -frames["deflection"] / largest  # drawn downward
    x, wheel_x = frames["x"], frames["wheel_x"]
    count, wheels = wheel_x.shape
    on = (wheel_x >= 0) & (wheel_x <= x[-1])
    spacing = x[1] - x[0]  # the stations are even: the deck under each wheel by one vectorised interpolation
    place = np.clip(wheel_x / spacing, 0, len(x) - 1)
    left = np.minimum(place.astype(int), len(x) - 2)
    share = place - left
    rows = np.arange(len(deck))[:, None]
    under = np.where(on, (1 - share) * deck[rows, left] + share * deck[rows, left + 1], 0.0)
    exaggerated = motion_scale(frames)
    wheel_y = under + WHEEL + exaggerated * frames["wheel_rise"]
    body_y = under + BODY_GAP + exaggerated * frames["body_rise"]  # the body's underside over each axle
    change = frames["wheel_load"] - frames["static_load"]
    largest_change = float(np.max(np.abs(change))) or 1.0
    arrow_start = np.full((count, wheels), ARROWS[0])
    arrow_end = ARROWS[0] - ARROWS[1] * change / largest_change  # down: the wheel presses harder
    owners = np.array([number for number, _ in wheel_owners(result)])
    single = np.array([np.sum(owners == number) == 1 for number in owners])  # one axle: drawn wider, to be seen
    beside = np.where(single, 2 * SPRING[0], SPRING[0])
    springs = _zigzags(wheel_x + beside, wheel_y + WHEEL, body_y)
    dampers = _dashpots(wheel_x - beside, wheel_y + WHEEL, body_y)
    bodies = [_outline(wheel_x[:, owners == v], body_y[:, owners == v]) for v in range(1, int(owners.max()) + 1)]
    t = frames["t"]
    along = result.x if units == "physical" else result.x / result.crossing.bridge.span  # as the time plots show it
    cursor = t if x_axis == "time" else np.interp(t, result.t, along)
    packed = {"deck": [deck.ravel()], "wheel_x": [wheel_x.ravel()], "wheel_y": [wheel_y.ravel()],
              "arrow_start": [arrow_start.ravel()], "arrow_end": [arrow_end.ravel()], "wheels": [wheels],
              "vehicles": [len(bodies)]}  # fmt: skip
    for name, parts in (("spring", springs), ("damper", dampers), ("body", bodies)):
        packed[f"{name}_x"] = [np.concatenate([xs for xs, _ in parts], axis=1).ravel()]
        packed[f"{name}_y"] = [np.concatenate([ys for _, ys in parts], axis=1).ravel()]
        packed[f"{name}_lengths"] = [[xs.shape[1] for xs, _ in parts]]
    return {"t": t, "cursor": cursor, "clock": [f"t = {value:.3f} s" for value in t]}, packed


def motion_scale(frames: dict) -> float:
    """Drawing units per metre of the vehicle's motion over the road: its largest rise or fall drawn MOTION high
    (the deck's own scale, one unit per ``largest`` m, when the vehicle does not move on its tyres and springs)."""
    moved = max(float(np.max(np.abs(frames["wheel_rise"]))), float(np.max(np.abs(frames["body_rise"]))))
    deck = 1.0 / (frames["largest"] or 1.0)
    return MOTION / moved if moved > 0 else deck


def _zigzags(x: np.ndarray, low: np.ndarray, high: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """A spring from ``low`` up to ``high`` at ``x`` for each wheel, SPRING[1] points zigzagging 0.3 m wide:
    (xs, ys) each (frames, points)."""
    points = SPRING[1]
    level = np.linspace(0.0, 1.0, points)
    side = np.where((np.arange(points) % 2 == 1) & (np.arange(points) < points - 1), 0.3, 0.0)
    side[np.arange(points) % 4 == 3] = -0.3
    return [(x[:, w, None] + side, low[:, w, None] + (high - low)[:, w, None] * level) for w in range(x.shape[1])]


def _dashpots(x: np.ndarray, low: np.ndarray, high: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """A damper from ``low`` up to ``high`` at ``x`` for each wheel: a cup on the axle, a rod and piston from the
    body, NaN between the pieces: (xs, ys) each (frames, 10)."""
    out = []
    for w in range(x.shape[1]):
        at, bottom, top = x[:, w, None], low[:, w, None], high[:, w, None]
        middle = bottom + 0.55 * (top - bottom)
        cup = bottom + 0.7 * (top - bottom)
        gap = np.full_like(at, np.nan)
        xs = np.hstack([at - 0.2, at - 0.2, at + 0.2, at + 0.2, gap, at, at, gap, at - 0.15, at + 0.15])
        ys = np.hstack([cup, bottom, bottom, cup, gap, top, middle, gap, middle, middle])
        out.append((xs, ys))
    return out


def _outline(x: np.ndarray, bottom: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A vehicle's body: its underside through the points over its axles, front to rear, a metre past each end
    on the same slope (so it pitches; two for a one-axle vehicle), and its top BODY_DEPTH above: (xs, ys) each
    (frames, 2 axles + 4)."""
    order = np.argsort(-x[0])  # front (largest x at the start) first
    x, bottom = x[:, order], bottom[:, order]
    reach = 1.0 if x.shape[1] > 1 else 2.0  # past the end axles; a one-axle vehicle drawn 4 m long
    if x.shape[1] > 1:
        slope_front = (bottom[:, :1] - bottom[:, 1:2]) / np.where(x[:, :1] == x[:, 1:2], 1.0, x[:, :1] - x[:, 1:2])
        slope_rear = (bottom[:, -2:-1] - bottom[:, -1:]) / np.where(x[:, -2:-1] == x[:, -1:], 1.0,
                                                                    x[:, -2:-1] - x[:, -1:])  # fmt: skip
    else:
        slope_front = slope_rear = np.zeros_like(x[:, :1])
    xs_under = np.hstack([x[:, :1] + reach, x, x[:, -1:] - reach])
    ys_under = np.hstack([bottom[:, :1] + reach * slope_front, bottom, bottom[:, -1:] - reach * slope_rear])
    return np.hstack([xs_under, xs_under[:, ::-1]]), np.hstack([ys_under, (ys_under + BODY_DEPTH)[:, ::-1]])


class CrossingView:
    """The animated crossing: a drawing, a scrub slider and a play toggle, driving ``cursors`` (Spans on the
    time plots) in the browser."""

    def __init__(self, large: bool = False, cursors=(), height: int | None = None):
        self.large = large
        fonts = FONTS[large]
        self.store = ColumnDataSource({"t": [], "cursor": [], "clock": []})
        self.packed = ColumnDataSource({})
        self.deck = ColumnDataSource({"x": [], "y": []})
        self.wheels = ColumnDataSource({"x": [], "y": [], "color": []})
        self.arrows = ColumnDataSource({"x0": [], "y0": [], "x1": [], "y1": []})
        self.springs, self.dampers, self.bodies = (ColumnDataSource({"xs": [], "ys": [], "color": []})
                                                   for _ in range(3))  # fmt: skip
        plot = figure(height=height or (160 if large else 240), sizing_mode="stretch_width", tools="",
                      toolbar_location=None, x_range=Range1d(-5, 45), y_range=Range1d(-2.1, 2.6),
                      title="The crossing", y_axis_label="",
                      x_axis_label="" if large else "position along the bridge (m)")  # on a projector: room to move
        plot.yaxis.visible = False
        plot.ygrid.visible = False
        plot.css_classes = ["vbi-crossing"]
        self.dip = Span(location=-1, dimension="width", line_color="#888888", line_dash="dotted", line_width=2)
        plot.add_layout(self.dip)
        plot.add_layout(Span(location=0, dimension="width", line_color="#bbbbbb", line_width=1))
        # Every moving part on the overlay layer: a frame repaints it alone, not the axes and grid beneath.
        plot.line("x", "y", source=self.deck, color="#1f4e79", line_width=6 if large else 5, level="overlay")
        plot.patches("xs", "ys", source=self.bodies, fill_color="color", line_color="color", fill_alpha=0.35,
                     line_width=2, level="overlay")  # fmt: skip
        plot.multi_line("xs", "ys", source=self.springs, line_color="color", line_width=2, level="overlay")
        plot.multi_line("xs", "ys", source=self.dampers, line_color="#555555", line_width=2, level="overlay")
        plot.add_layout(Arrow(end=VeeHead(size=14 if large else 10, fill_color=COLORS["coupled"],
                                          line_color=COLORS["coupled"]),
                              x_start="x0", y_start="y0", x_end="x1", y_end="y1", source=self.arrows,
                              line_color=COLORS["coupled"], line_width=3, level="overlay"))  # fmt: skip
        plot.scatter("x", "y", source=self.wheels, size=14 if large else 11, color="color", line_color="black",
                     level="overlay")  # fmt: skip
        lean(plot)
        plot.title.text_font_size = fonts["title"]
        for axis in (*plot.xaxis, *plot.yaxis):  # the hidden y axis too: no text on the page below its size
            axis.axis_label_text_font_size, axis.major_label_text_font_size = fonts["axis"], fonts["ticks"]
        self.figure = plot
        self.slider = Slider(start=0, end=1, value=0, step=1, title="t = 0 s", sizing_mode="stretch_width",
                             show_value=False, css_classes=["vbi-scrub"])  # the title tells the instant
        self.toggle = Toggle(label="▶ Play", width=130, css_classes=["vbi-play"])
        self.speed = Select(title="", value=DEFAULT_SPEED, options=[(value, f"{value}×") for value in SPEEDS],
                            width=90, css_classes=["vbi-speed"],  # × real time
                            stylesheets=[InlineStyleSheet(css=f"select {{ font-size: {fonts['ticks']}; }}")])
        self.loop = Toggle(label="⟳ Loop", width=100, css_classes=["vbi-loop"])
        self.larger = Toggle(label="⤢" if large else "⤢ Larger", width=56 if large else 120,
                             css_classes=["vbi-larger"])  # on a projector the scrub slider needs the room
        self.cursors = list(cursors)
        sources = {"store": self.store, "packed": self.packed, "deck_source": self.deck, "wheel_source": self.wheels,
                   "arrow_source": self.arrows, "body_source": self.bodies, "spring_source": self.springs,
                   "damper_source": self.dampers}  # fmt: skip
        draw = CustomJS(args={"slider": self.slider, **sources, "cursors": self.cursors},
                        code=DRAW_JS)
        self.slider.js_on_change("value", draw)
        self.store.js_on_change("data", draw)  # a new result: redraw the frame on show
        self.toggle.js_on_change("active", CustomJS(args={"toggle": self.toggle, "slider": self.slider,
                                                          "store": self.store, "speed": self.speed, "loop": self.loop,
                                                          "fps": FPS}, code=PLAY_JS))  # fmt: skip
        self.layout = column(plot, row(self.toggle, self.speed, self.loop, self.larger, self.slider,
                                       sizing_mode="stretch_width"), sizing_mode="stretch_width")  # fmt: skip
        self.larger.js_on_change("active", CustomJS(args={"toggle": self.larger, "plot": plot, "layout": self.layout},
                                                    code=LARGER_JS))  # fmt: skip

    def update(self, frames: dict, result, x_axis: str = "time", units: str = "paper") -> None:
        """Show a new crossing (its frames from vbi.frames); the frame shown stays where it was, if it can."""
        store, packed = frame_store(frames, result, x_axis, units)
        count = len(store["t"])
        owners = wheel_owners(result)
        vehicles = packed["vehicles"][0]
        span = float(frames["x"][-1])
        reach = min(0.3 * span, 30.0)
        self.deck.data = {"x": frames["x"], "y": np.zeros_like(frames["x"])}
        self.wheels.data = {"x": np.zeros(len(owners)), "y": np.zeros(len(owners)),
                            "color": [AXLE_COLORS[(number - 1) % len(AXLE_COLORS)] for number, _ in owners]}
        colours = [AXLE_COLORS[v % len(AXLE_COLORS)] for v in range(vehicles)]
        self.bodies.data = {"xs": [[]] * vehicles, "ys": [[]] * vehicles, "color": colours}
        self.springs.data = {"xs": [[]] * len(owners), "ys": [[]] * len(owners),
                             "color": [colours[number - 1] for number, _ in owners]}  # fmt: skip
        self.dampers.data = {"xs": [[]] * len(owners), "ys": [[]] * len(owners), "color": ["#555555"] * len(owners)}
        self.figure.x_range.update(start=-reach, end=span + reach)
        deepest = f"{1000 * frames['largest']:.3g} mm"
        times = motion_scale(frames) * frames["largest"]  # the vehicle's motion over the deck's scale
        title = (f"The crossing: the deck's deepest dip ({deepest}) at the dotted line; vehicle motion ×{times:.2g}; "
                 "arrows P − P_static")
        if self.large:
            title = f"Dip {deepest} dotted; vehicle motion ×{times:.2g}"
        if self.figure.title.text != title:
            self.figure.title.text = title
        if self.slider.end != max(count - 1, 1):
            self.slider.update(end=max(count - 1, 1), value=min(self.slider.value, count - 1))
        self.packed.data = packed
        self.store.data = store  # drawn again by DRAW_JS when it arrives
        self._show(min(self.slider.value, count - 1), store, packed)

    def _show(self, k: int, store: dict, packed: dict) -> None:
        """Frame ``k`` into the drawing's sources, as DRAW_JS does: the page opens on it."""
        frames = len(store["t"])

        def row(name):
            return packed[name][0].reshape(frames, -1)[k]

        def lines(name):
            xs, ys, at, out = row(f"{name}_x"), row(f"{name}_y"), 0, {"xs": [], "ys": []}
            for length in packed[f"{name}_lengths"][0]:
                out["xs"].append(xs[at : at + length])
                out["ys"].append(ys[at : at + length])
                at += length
            return out

        self.deck.data = {"x": self.deck.data["x"], "y": row("deck")}
        self.wheels.data = {**self.wheels.data, "x": row("wheel_x"), "y": row("wheel_y")}
        self.arrows.data = {"x0": row("wheel_x"), "y0": row("arrow_start"), "x1": row("wheel_x"),
                            "y1": row("arrow_end")}  # fmt: skip
        for source, name in ((self.springs, "spring"), (self.dampers, "damper"), (self.bodies, "body")):
            source.data = {**lines(name), "color": source.data["color"]}
        for cursor in self.cursors:
            cursor.location = float(store["cursor"][k])
        self.slider.title = store["clock"][k]


def figures_for(result) -> dict:
    """The four figures filled with ``result``, for a report (the loads of every axle), and the crossing
    animated (vbi.dashboard.animation), its cursor on the three time plots."""
    plots = CasePlots()
    plots.update(frame(result, "time", axle=0))
    figures = plots.figures
    view = CrossingView(cursors=list(plots.cursors.values()))
    view.update(crossing_frames(result), result)
    return {**figures, "crossing": view.layout}
