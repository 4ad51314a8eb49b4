"""Design effects on the page: the bridge drawn side on (a click places the section), the envelope of
an effect along the deck, and the DAFs at the section. Draws :class:`vbi.effects.DeckEffects`; solves nothing.

Plain Bokeh figures refilled in place, as the single case's plots are (:mod:`vbi.dashboard.live`).
"""

from __future__ import annotations

import html

import numpy as np
from bokeh import events
from bokeh.models import ColumnDataSource, DataRange1d, HoverTool, Range1d, Span

from vbi.codes import allowances
from vbi.codes import eurocode_fatigue as _eurocode_fatigue
from vbi.effects import EXTREMES, Effect
from vbi.fatigue import SLOPES

from .live import COLORS, FONTS, _figure, _legend, _style, lean
from .summaries import wheel_name
from .text import daf_text

KINDS = {"bending moment": "moment", "shear force": "shear", "deflection": "deflection",
         "acceleration": "acceleration"}  # fmt: skip
# Shown in engineers' units: (factor from SI, unit)
UNITS = {"moment": (1e-3, "kN·m"), "shear": (1e-3, "kN"), "deflection": (1e3, "mm"), "acceleration": (1.0, "m/s²"),
         "reaction": (1e-3, "kN")}  # fmt: skip
TITLES = {"moment": "Bending moment (sagging +)", "shear": "Shear force V = dM/dx", "deflection":
          "Deflection (downward +)", "acceleration": "Deck acceleration (downward +)"}  # fmt: skip



def codes_fatigue(x: float, span: float) -> float:
    """EN 1991-2's Δφ_fat at section ``x`` of a deck of length ``span``, the joints at its ends."""
    return _eurocode_fatigue(min(x, span - x))


def brief(deck, x: float) -> str:
    """One line for beside the gauge: the DAFs at the section nearest ``x``."""
    index = deck.nearest(x)
    parts = [f"{kind} {daf_text(deck.daf(kind, index))}" for kind in deck.kinds if kind != "acceleration"]
    section = float(deck.sections[index])
    return (f'<div class="vbi-daf"><b>DAF at x = {section:.1f} m</b> (coupled ÷ quasi-static): '
            f"{html.escape(', '.join(parts))}</div>")  # fmt: skip


def table(deck, x: float, result) -> str:
    """HTML: peaks and DAFs of every effect at the section nearest ``x``, the support reactions, and what
    the codes allow (for comparison, not a code check)."""
    index = deck.nearest(x)
    section = float(deck.sections[index])
    rows = []
    for kind in deck.kinds:  # the signed extremes apart: sagging and hogging, positive and negative shear, …
        factor, unit = UNITS[kind]
        for which, name in zip(("max", "min"), EXTREMES[kind], strict=True):
            side = deck.highest if which == "max" else deck.lowest
            values = [float(side[kind][part][index]) * factor for part in ("coupled", "quasi_static")]
            rows.append((f"{kind}, {name} ({unit})", values, [deck.daf(kind, index, part, which)
                                                              for part in ("coupled", "initial", "constant_force")]))
    for history in deck.reactions:
        factor, unit = UNITS["reaction"]
        rows.append((f"reaction at {history.effect.x:g} m, upward ({unit})",
                     [history.extreme("coupled", "max") * factor, history.extreme("quasi_static", "max") * factor],
                     [history.daf(name, "max") for name in ("coupled", "initial", "constant_force")]))  # fmt: skip
    body = "".join(
        f"<tr><td>{html.escape(label)}</td><td>{peaks[0]:.4g}</td><td>{peaks[1]:.4g}</td>"
        + "".join(f"<td>{daf_text(value)}</td>" for value in dafs) + "</tr>"
        for label, peaks, dafs in rows
    )
    wheels = "".join(
        f"<tr><td>{wheel_name(row)}</td><td>{row['static_kN']:.1f}</td><td>{row['peak_coupled_kN']:.1f}</td>"
        f"<td>{row['ratio_coupled']:.3f}</td></tr>" for row in result.wheel_loads()
    )
    # EN 1991-2's fatigue factor depends on the section only; a bridge without moments has no such row
    effects = [Effect("moment", section, f"moment@{section:g}")] if "moment" in deck.kinds else []
    codes = allowances(result.crossing.vehicle.wheels, effects, result.crossing.bridge.span)
    allowed = "".join(f"<tr><td>{html.escape(row['code'])} {html.escape(row['clause'])}</td>"
                      f"<td>{html.escape(row['applies_to'])}</td><td>{row['factor']:.2f}</td></tr>"
                      for row in codes["allowances"])  # fmt: skip
    fatigue = ""
    if deck.fatigue:
        values = {slope: deck.fatigue[slope][index] for slope in deck.fatigue}
        shown = ", ".join(f"m = {slope}: {daf_text(None if not np.isfinite(value) else float(value))}"
                          for slope, value in values.items())  # fmt: skip
        fatigue = (f'<p class="vbi-fatigue">Fatigue amplification of the bending moment here (rainflow ranges, '
                   f"damage-equivalent, coupled ÷ quasi-static): {html.escape(shown)}; EN 1991-2 Δφ_fat "
                   f"{codes_fatigue(section, result.crossing.bridge.span):.2f} for comparison.</p>")  # fmt: skip
    methods = "; ".join(f"{kind}: {text}" for kind, text in deck.methods.items())
    if "moment" not in deck.kinds:
        methods = ("This bridge's modes come from a file, without a stiffness model: moment, shear and "
                   "reactions cannot be computed, only deflection and acceleration. " + methods)  # fmt: skip
    return f"""
<table class="vbi-effects"><caption>At x = {section:.2f} m (the nearest of {len(deck.sections)} sections)</caption>
<thead><tr><th>effect</th><th>coupled</th><th>quasi-static</th><th>DAF coupled</th>
<th>DAF initial loads</th><th>DAF constant force</th></tr></thead><tbody>{body}</tbody></table>
<table class="vbi-wheels"><caption>Peak wheel loads</caption><thead><tr><th>wheel</th><th>static (kN)</th>
<th>peak coupled (kN)</th><th>ratio</th></tr></thead><tbody>{wheels}</tbody></table>
<table class="vbi-codes"><caption>What design codes allow ({html.escape(codes["note"])})</caption>
<tbody>{allowed}</tbody></table>
{fatigue}
<p class="vbi-hint">{html.escape(methods)}. Each row is a signed extreme over the crossing and the free vibration
after it (sagging +, hogging −; deflection and acceleration downward +; reactions upward +); its DAF is that
extreme ÷ the quasi-static one of the same sign (the static loads where they stand), blank where the static loads
give none.</p>
"""


def requested_table(result) -> str:
    """HTML: the effects asked for by name (``simulate(..., effects=)``, ``--effect``), exactly at their sections,
    their signed extremes on two rows (sagging and hogging, positive and negative, …), each with its DAF."""
    if not result.effects:
        return ""
    rows = []
    for history in result.effects:
        factor, unit = UNITS[history.effect.kind]
        for which, name in zip(("max", "min"), EXTREMES[history.effect.kind], strict=True):
            cells = [f"{history.extreme(part, which) * factor:.4g}" for part in ("coupled", "initial", "constant_force",
                                                                                  "quasi_static")]  # fmt: skip
            cells += [daf_text(history.daf(part, which)) for part in ("coupled", "initial", "constant_force")]
            rows.append(f"<tr><td>{html.escape(history.effect.label)} ({unit}), {name} ({which})</td>"
                        + "".join(f"<td>{cell}</td>" for cell in cells)
                        + f"<td>{html.escape(history.method)}</td></tr>")  # fmt: skip
    return ('<table class="vbi-requested"><caption>The effects asked for: signed extremes over the crossing and the '
            "free vibration after it "
            "(sign conventions: deflection and acceleration downward positive, moment sagging positive, shear "
            "V = dM/dx, reactions upward positive)</caption><thead><tr><th>effect</th>"
            "<th>coupled</th><th>initial loads</th><th>constant force</th><th>quasi-static</th>"
            "<th>DAF coupled</th><th>DAF initial</th><th>DAF constant force</th><th>method</th></tr></thead>"
            f"<tbody>{''.join(rows)}</tbody></table>")


FATIGUE_CYCLES_SHOWN = 12


def fatigue_tables(fatigue, span: float) -> str:
    """HTML: for each fatigue section (:class:`vbi.fatigue.FatigueRanges`), the damage-equivalent ranges of the
    coupled and quasi-static histories for S–N slopes 3 and 5, their ratio, EN 1991-2's Δφ_fat beside it, and the
    largest rainflow cycles of each ("" without any)."""
    parts = []
    for ranges in fatigue:
        effect = Effect.parse(ranges.label)
        factor, unit = UNITS[effect.kind]
        rows = "".join(
            f"<tr><td>m = {m}</td><td>{ranges.equivalent['coupled'][m] * factor:.4g}</td>"
            f"<td>{ranges.equivalent['quasi_static'][m] * factor:.4g}</td><td>{daf_text(ranges.amplification(m))}</td>"
            "</tr>" for m in SLOPES)  # fmt: skip
        shown = max(min(FATIGUE_CYCLES_SHOWN, max(len(ranges.coupled), len(ranges.quasi_static))), 1)
        cycle_rows = "".join(
            "<tr>" + "".join(f"<td>{table[i, 0] * factor:.4g}</td><td>{table[i, 1]:g}</td>" if i < len(table)
                             else "<td></td><td></td>" for table in (ranges.coupled, ranges.quasi_static))
            + "</tr>" for i in range(shown))  # fmt: skip
        counted = [f"{float(table[:, 1].sum()) if len(table) else 0.0:g}" for table in (ranges.coupled,
                                                                                     ranges.quasi_static)]  # fmt: skip
        label = html.escape(ranges.label)
        parts.append(
            f'<table class="vbi-fatigue"><caption>Fatigue at {label} ({unit}): damage-equivalent range '
            "Δ_eq = (Σ nᵢΔᵢᵐ)^(1/m) of one crossing, rainflow counted (ASTM E1049); EN 1991-2 Δφ_fat = "
            f"{codes_fatigue(effect.x, span):.2f} for comparison</caption><thead><tr><th>S–N slope</th>"
            "<th>Δ_eq coupled</th><th>Δ_eq quasi-static</th><th>fatigue amplification</th></tr></thead>"
            f"<tbody>{rows}</tbody></table>\n"
            f'<table class="vbi-cycles"><caption>The largest rainflow cycles at {label} ({unit}; the crossing counted '
            f"as one of a repeating loading, peak to peak; {counted[0]} cycles coupled, {counted[1]} quasi-static "
            "in all)</caption><thead><tr>"
            "<th>range coupled</th><th>count</th><th>range quasi-static</th><th>count</th></tr></thead>"
            f"<tbody>{cycle_rows}</tbody></table>")  # fmt: skip
    return "\n".join(parts)


def monte_carlo_table(study) -> str:
    """HTML: the DAFs' mean and 5/50/95 % points over a Monte Carlo study's realisations ("" without any)."""
    statistics = study.daf_statistics()
    if not statistics:
        return ""
    rows = "".join(f"<tr><td>{html.escape(label)}</td><td>{row['mean']:.3f}</td><td>{row['p5']:.3f}</td>"
                   f"<td>{row['p50']:.3f}</td><td>{row['p95']:.3f}</td></tr>" for label, row in statistics.items())
    return (f'<table class="vbi-mc-daf"><caption>Coupled DAF over {len(study)} roughness realisations</caption>'
            "<thead><tr><th>effect</th><th>mean</th><th>5 %</th><th>median</th><th>95 %</th></tr></thead>"
            f"<tbody>{rows}</tbody></table>")  # fmt: skip


def envelope_figures(deck) -> dict:
    """One filled envelope figure per effect of ``deck``, for a report."""
    figures = {}
    for kind in deck.kinds:
        plots = EffectPlots(on_tap=None)
        figure = plots.envelope
        plots.update(deck, kind, float(deck.sections[0]))
        plots._sections[1].visible = False  # a report marks no section
        figures[kind] = figure
    return figures


class EffectPlots:
    """The bridge schematic and the envelope figure of one session, built on first use."""

    def __init__(self, on_tap, large: bool = False):
        self.large = large
        self._on_tap = on_tap
        self.sources = {
            "supports": ColumnDataSource({"x": [], "y": []}),
            "envelope": ColumnDataSource({"x": [], "coupled_max": [], "coupled_min": [], "static_max": [],
                                          "static_min": []}),  # fmt: skip
        }
        self._built: dict = {}
        self._span = 1.0
        self._sections = [Span(location=0, dimension="height", line_color=COLORS["coupled"], line_width=3)
                          for _ in range(2)]  # fmt: skip

    def figure(self, name: str):
        if name not in self._built:
            self._built[name] = plot = getattr(self, f"_{name}")()
            plot.css_classes = [f"vbi-{name}"]
            _style(plot, FONTS[self.large])
            lean(plot)
        return self._built[name]

    schematic = property(lambda self: self.figure("schematic"))
    envelope = property(lambda self: self.figure("envelope"))

    def _schematic(self):
        plot = _figure("The bridge: click the deck to place the section", "", 130, y_range=Range1d(-1.2, 1.0))
        plot.yaxis.visible = False
        plot.ygrid.visible = False
        plot.xaxis.axis_label = "x (m from the entry)"
        plot.toolbar_location = None
        self._deck = plot.line([0.0, self._span], [0.0, 0.0], line_width=6, color="#1f4e79")
        plot.scatter("x", "y", source=self.sources["supports"], marker="triangle", size=18, color="#333333")
        plot.add_layout(self._sections[0])
        if self._on_tap is not None:
            plot.on_event(events.Tap, lambda event: self._on_tap(event.x))
        return plot

    def _envelope(self):
        source = self.sources["envelope"]
        plot = _figure("Envelope along the deck", "", 300, y_range=DataRange1d(range_padding=0.08))
        plot.xaxis.axis_label = "section x (m from the entry)"
        coupled = [plot.line("x", name, source=source, color=COLORS["coupled"], line_width=3)
                   for name in ("coupled_max", "coupled_min")]  # fmt: skip
        static = [plot.line("x", name, source=source, color=COLORS["constant"], line_width=2.5, line_dash="dashed")
                  for name in ("static_max", "static_min")]  # fmt: skip
        _legend(plot, [("coupled: largest and smallest over the crossing and after it", coupled[0]),
                       ("quasi-static (α → 0)", static[0])])  # fmt: skip
        plot.add_layout(self._sections[1])
        plot.add_tools(HoverTool(renderers=[coupled[0]], tooltips=[("x (m)", "@x{0.0}"), ("max", "@coupled_max{0.000}"),
                                                                   ("min", "@coupled_min{0.000}")]))  # fmt: skip
        return plot

    def update(self, deck, kind: str, x: float) -> None:
        """Refill the figures from ``deck`` for effect ``kind``, with the section nearest ``x`` marked."""
        factor, unit = UNITS[kind]
        self.sources["envelope"].data = {
            "x": deck.sections,
            "coupled_max": factor * deck.highest[kind]["coupled"], "coupled_min": factor * deck.lowest[kind]["coupled"],
            "static_max": factor * deck.highest[kind]["quasi_static"],
            "static_min": factor * deck.lowest[kind]["quasi_static"],
        }  # fmt: skip
        supports = [history.effect.x for history in deck.reactions]  # none known for a modes file's bridge
        self._span = span = float(deck.sections[-1])
        self.sources["supports"].data = {"x": supports, "y": np.full(len(supports), -0.35)}
        section = float(deck.sections[deck.nearest(x)])
        for marker in self._sections:
            if marker.location != section:
                marker.location = section
        if "schematic" in self._built:
            self._deck.data_source.data = {"x": [0.0, span], "y": [0.0, 0.0]}
        if "envelope" in self._built:
            plot = self._built["envelope"]
            title = f"{TITLES[kind]} along the deck ({unit})"
            if plot.title.text != title:
                plot.title.text = title
