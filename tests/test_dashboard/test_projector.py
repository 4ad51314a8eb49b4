"""Teaching on a projector, without a browser: presets, readouts, sliders, legends, presentation mode."""

import inspect

import numpy as np
import panel as pn
import param
import pytest
from panel.io.location import Location

from vbi import Case, simulate
from vbi.dashboard import live
from vbi.dashboard.explorer import CHOOSE, Explorer
from vbi.dashboard.presets import CASES, STUDIES
from vbi.dashboard.widgets import PromptSlider, boundary_css


@pytest.fixture
def app():
    return Explorer()


def sliders(app) -> dict:
    app._inputs()
    return app.case_sliders


def release(slider, value: float) -> None:
    """What the browser reports when a dragged slider is let go (a constant parameter for Python)."""
    with param.edit_constant(slider._slider):
        slider._slider.value_throttled = value


def test_a_preset_applies_again_after_a_change_by_hand(app):
    app.case_preset = "Fig. 5: α = 0.2, smooth"
    assert app.alpha == 0.2 and app.case_preset == "Fig. 5: α = 0.2, smooth"
    app.alpha = 0.15  # by hand: the picker says "—" again
    assert app.case_preset == CHOOSE
    app.case_preset = "Fig. 5: α = 0.2, smooth"  # so choosing it again applies it again
    assert app.alpha == 0.2 and app.result.case == Case(alpha=0.2)


def test_the_resonance_preset_sets_up_its_study(app):
    name = next(name for name in CASES if name.startswith("Resonance"))
    app.case_preset = name
    family = app._family_study
    assert (app.alpha, app.gamma) == (0.2, 1.0)
    assert {key: getattr(family, key) for key in STUDIES[name]} == STUDIES[name]
    family.param.update(x_values="0.5:1.5:5")  # a shorter sweep than the preset's 36 points, for the test
    family.run(blocking=True)
    curve = family.outcome["std_error"][family.outcome["alpha"] == 0.2]
    assert np.argmax(curve) == 2  # the resonance: the peak of σ_ε at γ = 1 for α = 0.2


def test_a_drag_follows_the_handle_when_solves_are_quick_and_waits_for_the_release_otherwise(app):
    slider = sliders(app)["alpha"]
    slider._slider.value = 0.12  # a drag
    assert app.alpha == 0.12  # quick solves: applied as it moves
    app._solve_seconds = 1.0  # slow solves
    slider._slider.value = 0.14
    assert app.alpha == 0.12
    release(slider, 0.14)
    assert app.alpha == 0.14


def test_a_release_that_comes_with_the_next_key_press_leaves_the_handle_where_the_browser_has_it(app):
    """Panel hands a burst of the browser's changes over as one batch, where a key press's release can come with the
    next press's position (seen in Chromium on a loaded server: four presses ended one or two steps short). The
    stale release may move the case for a moment, but never the handle: sent back, it would undo a press."""
    slider = sliders(app)["alpha"]
    with param.edit_constant(slider._slider):
        slider._slider.param.update(value=0.115, value_throttled=0.11)  # the third press at, the second let go
    assert slider._slider.value == 0.115  # the handle stays where the browser has it
    release(slider, 0.115)  # the third press's own release
    assert app.alpha == 0.115 and app.result.case == Case(alpha=0.115)


def test_slider_values_travel_rounded_to_their_step(app):
    slider = sliders(app)["alpha"]
    release(slider, 0.1 + 0.005)  # 0.10500000000000001
    assert app.alpha == 0.105 and "alpha=0.105&" in "&".join(f"{k}={v}" for k, v in app.query().items()) + "&"


def test_the_entry_shows_the_digits_of_the_step_and_refuses_what_is_off_the_slider(app):
    entry = sliders(app)["alpha"]._entry
    assert entry.format == "0.000" and sliders(app)["gamma"]._entry.format == "0.00"
    entry.value = 0.095
    assert app.alpha == 0.095
    good = app.result
    entry.value = 0.7
    assert "is outside the slider's range 0.01–0.5" in app.status and app.result is good and app.alpha == 0.095
    assert entry.value == 0.095  # the entry shows the case again


def test_the_guideline_boundaries_are_marked_on_the_tracks():
    assert "left: 10.26%" in boundary_css("gamma")[0]  # γ = 0.5 on 0.1–4.0
    assert "left: 18.37%" in boundary_css("alpha")[0]  # α = 0.1 on 0.01–0.5
    assert boundary_css("zeta_v") == []


def test_the_physical_readouts_are_rounded(app):
    page = app._inputs()
    page.objects[-1].active = 1  # the Physical tab
    entries = {widget.name: widget for widget in page.select(pn.widgets.FloatInput)}
    assert entries["First frequency f₁ (Hz)"].format == "0.000"
    assert entries["Speed V (km/h)"].format == "0.0"


def test_when_the_constant_force_equals_the_initial_loads_the_legend_says_so(app):
    items = app.plots.deflection.legend[0].items
    assert items[0].label.value == live.SAME_LABEL and not items[1].visible  # a smooth road
    app.bump = 2.0  # a step: the initial loads differ from the constant force
    assert items[0].label.value == live.CONSTANT_LABEL and items[1].visible


def test_presentation_mode_from_the_link_sets_large_type_and_the_one_screen_layout():
    app = Explorer(location=Location(search="?present=1"))
    assert app.present and app.plots.large
    assert app.plots.deflection.yaxis[0].axis_label_text_font_size == "20px"
    assert app.plots.deflection.xaxis[0].major_label_text_font_size == "18px"
    layout = app._outputs()
    assert not any(isinstance(item, pn.Card) and item.title == "What am I looking at?" for item in layout)
    key = layout[1][1]  # beside the gauge: the verdict's row, then the two key plots, in boxes of fixed height
    assert key.height == 280 and key[0].height == 44 and key[1].height == 236
    assert "vbi-lesson-bar" in layout[-1].css_classes  # the lesson bar at the foot, within the 720 px
    assert [pane.object for pane in key[1]] == [app.plots.deflection, app.plots.error]
    strip = [item[0][0].name for item in layout[0]]  # α, γ, κ and h_s always on screen, their words short
    assert strip == ["α: speed", "γ: frequency ratio", "κ: mass ratio", "h_s: step at entry"]
    page = app.template()
    assert "18px !important" in page.config.raw_css[0] and page.collapsed_sidebar and not page.theme_toggle


def test_the_normal_page_keeps_the_intro_and_ordinary_type(app):
    assert app.plots.deflection.yaxis[0].axis_label_text_font_size == "14px"
    assert any(isinstance(item, pn.Card) and item.title == "What am I looking at?" for item in app._outputs())


def test_warnings_name_parameters_in_words():
    result = simulate(Case(gamma=0.3))
    assert "frequency ratio γ = 0.3 (the paper studied 0.5–2)" in " ".join(result.warnings)


def test_panel_still_honours_the_release_priority():
    """PromptSlider relies on Panel's private _priority_changes: fail loudly if Panel drops it."""
    from panel.reactive import Syncable

    assert "_priority_changes" in inspect.getsource(Syncable._server_change)
    assert PromptSlider._priority_changes == ["value_throttled"]


def test_the_gauge_can_show_large_errors_on_a_chosen_or_automatic_scale():
    """Issue 37: on 0–20 % a step of 5 static deflections and one of 10 look alike; on an automatic scale they read
    apart, and the 5 % mark stays green on every scale."""
    app = Explorer(location=Location(search="?bump=5&gauge_scale=automatic"))
    assert app._gauge.bounds == (0, 500.0) and app._gauge.value == round(100 * app.result.std_error, 2)
    assert app._gauge.colors[0] == (5.0 / 500.0, "#2ca02c")
    app.bump = 10.0
    assert app._gauge.bounds == (0, 1000.0)
    app.gauge_scale = 20.0
    assert app._gauge.bounds == (0, 20.0) and app._gauge.format == "{value} % ▶"
    app.param.update(bump=0.0, gauge_scale=100.0)
    assert app._gauge.bounds == (0, 100.0) and app._gauge.format == "{value} %"
    assert "gauge_scale=100.0" in app._location.search
