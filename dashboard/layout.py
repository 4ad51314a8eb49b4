"""How the page is arranged: the sidebar's tabs, the single-case view, the studies' tabs and the template."""

from __future__ import annotations

import panel as pn

from vbi import __version__

from .inputs import BEAM, BRIDGE, MODEL, NONDIMENSIONAL, READOUTS, SOLVER, TRAFFIC, VEHICLE
from .text import HINT_CSS, PRESENT_CSS
from .theme import Fast
from .widgets import CaseSlider

STRIP = ("alpha", "gamma", "kappa", "bump")  # the projector's sliders, always on screen

ABOUT = f"""
A heavy vehicle (the paper's sprung mass on a spring and damper, or a
truck model chosen under *Vehicle, bridge and road*) crosses a bridge (its first few vibration
modes). The top plot shows the midspan deflection, drawn downward: under a **constant moving
force**, under the **initial wheel loads** the vehicle would exert on a rigid road, and with the
**coupled vehicle**, whose wheel loads respond to the bridge's motion. The gap between the last two
is the error ε(t) of ignoring interaction; the gauge shows its standard deviation σ_ε against the
5 % threshold. Method: M. F. Green & D. Cebon, *Dynamic interaction between heavy vehicles and
highway bridges*, Computers & Structures 62(2), 253–264 (1997). VBI Explorer {__version__}.
"""


PROJECTOR_TABS_CSS = ":host .bk-header .bk-tab { padding: 4px 9px !important; }"


class Layout:
    """The page of :class:`vbi.dashboard.explorer.Explorer` (mixed in): it arranges the explorer's widgets
    and plots and holds no state of its own."""

    def _inputs(self):
        self.case_sliders = {name: CaseSlider(self, name, self.drags_live, self._refuse_input, large=self.present)
                             for name in NONDIMENSIONAL}  # fmt: skip
        nondimensional = pn.Column(*self.case_sliders.values(), self._case_refusal, sizing_mode="stretch_width")
        entries = {name: {"type": pn.widgets.FloatInput, "format": READOUTS[name]} for name in BRIDGE + VEHICLE}
        bridge = pn.Param(self.param, parameters=list(BRIDGE) + ["zeta_b"], show_name=False, widgets=entries)
        vehicle = pn.Param(self.param, parameters=list(VEHICLE) + ["zeta_v"], show_name=False, widgets=entries)
        physical = pn.Column(
            pn.pane.Markdown("**Bridge**"), bridge, pn.pane.Markdown("**Vehicle**"), vehicle, self._physical_problem,
            pn.pane.Markdown("Edits here recompute α, γ, κ and h_s (and the reverse).", styles={"font-size": "0.8em"}),
        )  # fmt: skip
        solver = pn.Column(
            pn.Param(self.param, parameters=list(SOLVER) + ["x_axis", "units", "axle", "gauge_scale"], show_name=False,
                     widgets={"axle": pn.widgets.IntInput}),
            # Built when the tab is first shown: the figure costs the server 25–35 ms to make.
            pn.param.ParamFunction(lambda: pn.pane.Bokeh(self.plots.convergence, sizing_mode="stretch_width"),
                                   lazy=True),
            sizing_mode="stretch_width",
        )  # fmt: skip
        model = pn.Column(
            pn.Param(self.param, parameters=list(MODEL), show_name=False,
                     widgets={"seed": pn.widgets.IntInput, "approach": pn.widgets.FloatInput,
                              "tyre_patch": pn.widgets.FloatInput}),
            pn.pane.Markdown("**The bridge as built** (the modes follow from it)", styles={"font-size": "0.85em"}),
            pn.Param(self.param, parameters=list(BEAM), show_name=False,
                     widgets={name: pn.widgets.FloatInput for name in BEAM}),
            pn.pane.Markdown("**Traffic** (the vehicle above, repeated; a rough road takes one vehicle from the "
                             "entry only)", styles={"font-size": "0.85em"}),
            pn.Param(self.param, parameters=list(TRAFFIC), show_name=False,
                     widgets={"platoon": pn.widgets.IntInput, "gap_m": pn.widgets.FloatInput,
                              "braking": pn.widgets.FloatInput}),
            self._model_refusal,
            self._bridge_text,
            self._beam_drawing,
            self._own_vehicle,
            pn.pane.Markdown("Your own vehicle (JSON or TOML; `vbi vehicle five-axle --out truck.json` writes one "
                             "to start from):", styles={"font-size": "0.8em"}),
            self._vehicle_upload,
            self.upload_notes["vehicle"],
            pn.pane.Markdown("Modes file (CSV or JSON, at most 2 MB; format in docs/beyond-the-paper.md):",
                             styles={"font-size": "0.8em"}),
            self._upload,
            self.upload_notes["modes"],
            pn.pane.Markdown("Measured road profile (CSV rows x, height in metres from the entry):",
                             styles={"font-size": "0.8em"}),
            self._profile_upload,
            self.upload_notes["profile"],
            sizing_mode="stretch_width",
        )  # fmt: skip
        presets = pn.Param(self.param, parameters=["case_preset", "bridge_preset", "present"], show_name=False)
        report = pn.Column(
            pn.Param(self.param, parameters=["report_title", "report_notes"], show_name=False,
                     widgets={"report_notes": pn.widgets.TextAreaInput}),
            self._download,
            self._gif_download,
            self._slide_download,
            sizing_mode="stretch_width",
        )  # fmt: skip
        # Dynamic: a tab's widgets are built when it is first shown, so a page opens with a sixth of them.
        tabs = pn.Tabs(("Case", nondimensional), ("Physical", physical), ("Model", model),
                       ("Solver", solver), ("Report", report), dynamic=True, sizing_mode="stretch_width")  # fmt: skip
        return pn.Column(presets, self.bridge_note, tabs, sizing_mode="stretch_width")

    def _studies(self):
        return self._family_study, self._map_study

    def _outputs(self):
        figures = {name: pn.pane.Bokeh(self.plots.figure(name), sizing_mode="stretch_width")
                   for name in ("deflection", "error", "loads")}  # fmt: skip
        vehicle = self._vehicle_card()
        crossing = pn.pane.Bokeh(self.crossing_view.layout, sizing_mode="stretch_width")
        pins = pn.Row(self._pin_button, self._unpin_button, self._compare_button)
        if self.present:  # a projector at 1280×720: everything key on one screen, in boxes of fixed size
            strip = pn.Row(*(CaseSlider(self, name, self.drags_live, self._refuse_input, large=True, compact=True)
                             for name in STRIP), height=62, sizing_mode="stretch_width", css_classes=["vbi-strip"])
            self._pin_button.label = "Pin A"
            verdict = pn.Row(self._verdict, self._busy, self._pin_button, self._compare_button, self._notes,
                             height=44, sizing_mode="stretch_width")  # fmt: skip
            plots = pn.Row(figures["deflection"], figures["error"], height=236, sizing_mode="stretch_width")
            return pn.Column(
                strip,
                pn.Row(pn.Column(self._gauge, self._max_error, width=250, height=280),
                       pn.Column(verdict, plots, height=280, sizing_mode="stretch_width"), sizing_mode="stretch_width"),
                pn.Row(figures["loads"], pn.Column(crossing, width=560, height=206), height=206,
                       sizing_mode="stretch_width"),
                self.lesson, sizing_mode="stretch_width",
            )  # fmt: skip
        indicators = pn.Row(self._gauge, pn.Column(pn.Spacer(height=40), self._max_error, self._daf_brief, width=230),
                            self._verdict, sizing_mode="stretch_width")  # fmt: skip
        return pn.Column(
            pn.Card(pn.pane.Markdown(ABOUT, sizing_mode="stretch_width"), title="What am I looking at?",
                    collapsed=False, sizing_mode="stretch_width"),
            self._status, self._busy, indicators, pins, figures["deflection"], crossing,
            pn.Row(figures["error"], figures["loads"], sizing_mode="stretch_width"),
            vehicle, self._effects_card(), sizing_mode="stretch_width",
        )  # fmt: skip

    def _vehicle_card(self):
        """The vehicle's side view, axle loads and modes (on the projector: a tab of its own)."""
        return pn.Card(self._vehicle_drawing, self._vehicle_text, title="The vehicle", collapsed=False,
                       sizing_mode="stretch_width")  # fmt: skip

    def _effects_card(self):
        """Moments, shears, reactions and acceleration along the deck, with DAFs: computed when switched on."""
        controls = pn.Param(self.param, parameters=["show_effects", "effect_kind", "effect_x"], show_name=False,
                            widgets={"effect_kind": {"type": pn.widgets.RadioButtonGroup,
                                                     "sizing_mode": "stretch_width"},
                                     "effect_x": {"type": pn.widgets.FloatInput, "width": 260}},
                            sizing_mode="stretch_width")  # fmt: skip
        shown = pn.Column(self._effects_text, sizing_mode="stretch_width", visible=self.param.show_effects)

        def drawn(*_):  # the figures are built when first switched on: most pages never show them
            if self.show_effects and len(shown) == 1:
                shown[:0] = [pn.pane.Bokeh(self.effect_plots.schematic, sizing_mode="stretch_width"),
                             pn.pane.Bokeh(self.effect_plots.envelope, sizing_mode="stretch_width")]  # fmt: skip
                self._redraw_effects()  # their titles and deck: the effects may have been drawn before they were

        drawn()
        self.param.watch(drawn, "show_effects")
        return pn.Card(controls, shown, title="Design effects: moment, shear, reactions, acceleration and DAFs",
                       collapsed=False, sizing_mode="stretch_width", css_classes=["vbi-effects-card"])  # fmt: skip

    def _compare_view(self):
        """A | B: the pinned case and the one on screen side by side, each with its verdict."""
        sides = []
        for name in ("deflection", "error"):  # one pair of axes for both: A and B differ by what the eye sees
            first, second = (self.compare_plots[side].figure(name) for side in "AB")
            second.x_range, second.y_range = first.x_range, first.y_range
        for side in "AB":
            plots = self.compare_plots[side]
            figures = [pn.pane.Bokeh(plots.figure(name), sizing_mode="stretch_width")
                       for name in ("deflection", "error")]  # fmt: skip
            gauge, words = self._compare_gauges[side], self._compare_verdicts[side]
            if self.present:  # the verdict's one line whole across the side, the gauge beside the plots
                sides.append(pn.Column(words, pn.Row(gauge, pn.Column(*figures, sizing_mode="stretch_width"),
                                                     sizing_mode="stretch_width"), sizing_mode="stretch_width"))
            else:
                sides.append(pn.Column(pn.Row(gauge, words, sizing_mode="stretch_width"), *figures,
                                       sizing_mode="stretch_width"))  # fmt: skip
        hint = pn.pane.HTML('<p class="vbi-hint">Pin a case on the single-case tab, move the sliders, and come back: '
                            "A is the pinned case, B the one on screen.</p>", stylesheets=[HINT_CSS])
        return pn.Column(pn.Row(*sides, sizing_mode="stretch_width"), *([] if self.present else [hint]),
                         sizing_mode="stretch_width")  # on the projector the screen has no room for it

    def _main(self):
        family, interaction = self._studies()
        # on the projector, second screens: the design effects, and the vehicle (traffic) drawn whole
        effects = [("Design effects", self._effects_card()), ("Vehicle", self._vehicle_card())] if self.present \
            else []  # fmt: skip
        # Built when first shown: a page opens with its single case only, and pays for no tab nobody opens.
        later = {"A | B": self._compare_view, "Parametric study": lambda: family,
                 "Interaction map": lambda: interaction, "Rough road: realisations": lambda: self._roughness_study,
                 "Platoon": lambda: self._platoon_study, "Drive-by": lambda: self._drive_by_study,
                 "Traffic day": lambda: self._traffic_day_study}  # fmt: skip
        shells = {name: pn.Column(sizing_mode="stretch_width") for name in later}
        self._tabs = pn.Tabs(
            ("Single case", self._outputs()),
            *effects,
            *shells.items(),
            dynamic=True,
            sizing_mode="stretch_width",
            stylesheets=[PROJECTOR_TABS_CSS] if self.present else [],  # every tab's title on the 1280 px
        )
        names = self._tabs._names

        def shown(name: str) -> None:
            self.tab = name
            if name in later:  # its first showing
                shells[name].objects = [pn.panel(later.pop(name)())]

        if self.tab in names:  # a link or a reload opens the tab it was on
            shown(self.tab)
            self._tabs.active = names.index(self.tab)
        self._tabs.param.watch(lambda event: shown(names[event.new]), "active")
        return self._tabs

    def template(self) -> pn.template.FastListTemplate:
        """The whole page. System fonts only: the page makes no request off the machine."""
        page = pn.template.FastListTemplate(
            title="VBI Explorer: heavy vehicles on highway bridges",
            sidebar=[self._inputs()],
            main=[self._main()],
            font="system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif",
            font_url="",
            design=Fast,
            accent="#1f4e79",
            sidebar_width=440 if self.present else 380,
            collapsed_sidebar=self.present,  # the projector's strip holds α, γ, κ and h_s; the rest folds away
            theme="default",  # the plots and notices are drawn for a light page (dashboard/app.py)
            theme_toggle=False,
            main_layout=None,
            # Panel sets every session's busy spinner on each callback of any session (one list per
            # process), so each update would cost more the more students are connected. The page says
            # "Computing…" itself.
            busy_indicator=None,
        )
        page.config.raw_css.append(HINT_CSS + (PRESENT_CSS if self.present else ""))
        return page

    def __panel__(self):
        return pn.Row(pn.Column(self._inputs(), width=380), self._main(), sizing_mode="stretch_width")
