"""The case sliders: a slider, a numeric entry that shows the digits the step implies, the paper's guideline
boundary marked on the track, and a line in plain words."""

from __future__ import annotations

from collections.abc import Callable

import panel as pn
import param

from vbi.parameters import GUIDELINE_BOUNDARIES, PARAMETERS, decimals

from .text import HINT_CSS

MARK_COLOR = "#b35900"  # dark orange: visible on a projector, unlike a pale yellow
COMPACT_LABELS = {"alpha": "speed", "gamma": "frequency ratio", "kappa": "mass ratio", "bump": "step at entry",
                  "zeta_v": "vehicle damping", "zeta_b": "bridge damping"}  # the projector strip's short words


class PromptSlider(pn.widgets.FloatSlider):
    """A FloatSlider whose release reaches the server at once.

    Panel holds each browser change back by 50 ms (``Syncable._debounce``) to gather bursts. A
    release (``value_throttled``) comes once, so there is no burst to gather; a drag (``value``)
    is a burst, and keeps the wait. ``tests/test_dashboard/test_projector.py`` checks that Panel still
    honours this.
    """

    _priority_changes = ["value_throttled"]


def boundary_css(name: str) -> list[str]:
    """A mark on the slider's track at the guideline's boundary for ``name``, if it has one."""
    if name not in GUIDELINE_BOUNDARIES:
        return []
    low, high, _ = PARAMETERS[name].slider
    share = 100 * (GUIDELINE_BOUNDARIES[name] - low) / (high - low)
    return [f""".noUi-base::after {{ content: ""; position: absolute; left: {share:.2f}%; top: -7px; width: 3px;
        height: calc(100% + 14px); background: {MARK_COLOR}; pointer-events: none; }}"""]


class CaseSlider(pn.viewable.Viewer):
    """The slider and entry for one of the case's parameters on ``owner``.

    A release or a typed value always applies; a drag applies while ``live()`` says the solves are
    fast enough, so the plots follow the handle, and otherwise waits for the release. Values are
    rounded to the step's decimals, so that 0.1 + 0.005 shows and travels as 0.105. A typed value
    outside the slider's range is refused with a message through ``refuse``.
    """

    def __init__(self, owner: param.Parameterized, name: str, live: Callable[[], bool],
                 refuse: Callable[[str], None], large: bool = False, compact: bool = False):  # fmt: skip
        super().__init__()
        self._owner, self._name, self._live, self._refuse = owner, name, live, refuse
        meta = PARAMETERS[name]
        self._low, self._high, step = meta.slider
        self._digits = decimals(step)
        value = getattr(owner, name)
        label = f"{meta.symbol}: {COMPACT_LABELS.get(name, '')}" if compact else owner.param[name].label
        self._slider = PromptSlider(label=label, start=self._low, end=self._high, step=step, value=value,
                                    show_value=False,
                                    tooltips=False, sizing_mode="stretch_width", stylesheets=boundary_css(name),
                                    margin=(0, 10))  # fmt: skip
        self._entry = pn.widgets.FloatInput(value=value, step=step, format="0." + "0" * self._digits if self._digits
                                            else "0", width=110 if large else 90, margin=(0, 10))  # fmt: skip
        hint = f"{meta.plain}; paper studied {meta.studied[0]:g}–{meta.studied[1]:g}"
        if name in GUIDELINE_BOUNDARIES:
            hint += f"; the orange mark is the guideline's {meta.symbol} = {GUIDELINE_BOUNDARIES[name]:g}"
        parts = [pn.Row(self._slider, self._entry, sizing_mode="stretch_width")]
        if not compact:  # the projector's strip has no room for the words
            parts.append(pn.pane.HTML(f'<span class="vbi-hint">{hint}</span>', margin=(0, 10, 6, 10),
                                      stylesheets=[HINT_CSS]))  # fmt: skip
        self._layout = pn.Column(*parts, sizing_mode="stretch_width", css_classes=["vbi-compact"] * compact)
        self._updating = self._from_handle = False
        self._slider.param.watch(self._dragged, "value")
        self._slider.param.watch(self._released, "value_throttled")
        self._entry.param.watch(self._typed, "value")
        owner.param.watch(self._shown, name)

    def _round(self, value: float) -> float:
        return round(float(value), self._digits)

    def _apply(self, value: float, from_handle: bool = False) -> None:
        if self._updating:
            return
        self._from_handle = from_handle
        try:
            setattr(self._owner, self._name, value)
        finally:
            self._from_handle = False

    def _dragged(self, event) -> None:
        if self._live():
            self._apply(self._round(event.new), from_handle=True)

    def _released(self, event) -> None:
        self._apply(self._round(event.new), from_handle=True)

    def _typed(self, event) -> None:
        if self._updating or event.new is None:
            return
        if not self._low <= event.new <= self._high:
            label = self._owner.param[self._name].label
            self._refuse(f"{label} = {event.new:g} is outside the slider's range {self._low:g}–{self._high:g}")
            self._shown()
            return
        self._apply(float(event.new))

    def _shown(self, *events) -> None:
        """Show the owner's value on the slider and in the entry."""
        value = getattr(self._owner, self._name)
        self._updating = True
        try:
            # A value from the handle itself is never sent back to it: Panel hands the browser's changes over in
            # batches, where a key press's release can come with the next press's position, so the case may take a
            # stale value for a moment, and the handle, sent it, would jump back a step under the user's keys (its
            # own release follows). Nor is a handle already there (0.1 + 0.005 in the browser is 0.105 to the step).
            if not self._from_handle and self._round(self._slider.value) != value:
                self._slider.value = min(max(value, self._low), self._high)
            self._entry.value = value
        finally:
            self._updating = False

    def __panel__(self):
        return self._layout


GAUGE_TOP = 20.0  # % σ_ε: one scale for every case, so that needles can be compared from case to case
# The scales a lecturer may pick (0 = automatic: the least of AUTOMATIC_TOPS that holds the value)
GAUGE_SCALES = {"0–20 %": 20.0, "0–100 %": 100.0, "0–1 000 %": 1000.0, "automatic": 0.0}
AUTOMATIC_TOPS = (20.0, 50.0, 100.0, 200.0, 500.0, 1000.0)


def gauge_top(value: float, scale: float) -> float:
    """The gauge's top (%) on ``scale`` (0: automatic, the least of AUTOMATIC_TOPS that holds ``value``)."""
    return scale or next((top for top in AUTOMATIC_TOPS if value <= top), AUTOMATIC_TOPS[-1])


class ScaleGauge(pn.indicators.Gauge):
    """A Gauge on a scale whose value may pass its top: the needle stops there (ECharts clamps it) while the
    number says the value, marked as off the scale. The scale is fixed (so needles compare from case to case) or
    automatic (the least of AUTOMATIC_TOPS that holds the value: a step of 5 static deflections and one of 10
    read apart); the 5 % mark stays green either way."""

    @param.depends("bounds", watch=True)
    def _update_value_bounds(self):
        self.param.value.bounds = None

    def show(self, value: float, scale: float = GAUGE_TOP) -> None:
        """Show ``value`` on ``scale`` (its top in %; 0 for automatic); beyond the top the needle rests there and
        the number carries the overflow mark ▶."""
        top = gauge_top(value, scale)
        over = value > top
        if self.bounds[1] != top:
            self.param.update(bounds=(0, top), colors=[(5.0 / top, "#2ca02c"), (1, "#d62728")])
        self.param.update(value=value, format="{value} % ▶" if over else "{value} %")


def gauge_options(large: bool) -> dict:
    """The gauge's ECharts options: its tick labels, value and label placed apart, sized for the page."""
    return {"animation": False, "axisLabel": {"fontSize": 18 if large else 14, "distance": 18},
            "detail": {"fontSize": 26 if large else 22, "offsetCenter": [0, "78%"]},
            "title": {"fontSize": 20 if large else 16, "offsetCenter": [0, "30%"]}}  # fmt: skip
