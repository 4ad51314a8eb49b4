"""Design effects in the dashboard, without a browser: the section, the effect drawn and the DAFs follow
the inputs, and equal core's."""

import numpy as np
import pytest
from panel.io.location import Location

from vbi import Case, ModalBridge, simulate
from vbi.dashboard import tasks
from vbi.dashboard.effects_view import TITLES, UNITS
from vbi.dashboard.explorer import Explorer
from vbi.modes_file import table_from_bridge
from vbi.replay import deck_effects


@pytest.fixture
def app():
    return Explorer()


def test_effects_are_computed_only_when_asked_for(app):
    assert app.deck is None and app._daf_brief.object == ""
    app.show_effects = True
    expected = deck_effects(simulate(Case()))
    middle = expected.nearest(20.0)
    np.testing.assert_array_equal(app.deck.highest["moment"]["coupled"], expected.highest["moment"]["coupled"])
    assert "DAF at x = 20.0 m" in app._daf_brief.object
    assert f"moment {expected.daf('moment', middle):.3f}" in app._daf_brief.object
    app.show_effects = False
    assert app._daf_brief.object == ""


def test_the_effect_figures_are_built_when_first_switched_on_and_drawn_whole(app):
    app.__panel__()  # the page, as a session builds it
    assert app.effect_plots._built == {}  # a page that never shows them does not build or send them
    app.effect_kind = "shear"
    app.show_effects = True
    assert set(app.effect_plots._built) == {"schematic", "envelope"}
    assert app.effect_plots.envelope.title.text == f"{TITLES['shear']} along the deck (kN)"
    np.testing.assert_allclose(app.effect_plots.sources["envelope"].data["coupled_max"],
                               UNITS["shear"][0] * app.deck.highest["shear"]["coupled"])  # fmt: skip


def test_the_section_and_the_effect_follow_the_inputs_and_the_case(app):
    app.show_effects = True
    app.place_section(7.37)
    assert app.effect_x == 7.4
    deck = app.deck
    index = deck.nearest(7.4)
    assert f"x = {deck.sections[index]:.1f} m" in app._daf_brief.object
    assert f"moment {deck.daf('moment', index):.3f}" in app._daf_brief.object
    app.effect_kind = "shear"
    factor, _ = UNITS["shear"]
    drawn = app.effect_plots.sources["envelope"].data
    np.testing.assert_allclose(drawn["coupled_min"], factor * deck.lowest["shear"]["coupled"])
    np.testing.assert_allclose(drawn["static_max"], factor * deck.highest["shear"]["quasi_static"])
    app.place_section(500.0)  # off the deck: the far end
    assert app.effect_x == 40.0
    app.alpha = 0.2
    assert app.deck is not deck
    expected = deck_effects(simulate(Case(alpha=0.2)))
    np.testing.assert_array_equal(app.deck.highest["moment"]["coupled"], expected.highest["moment"]["coupled"])


def test_the_table_lists_every_effect_the_reactions_wheel_loads_and_codes(app):
    app.param.update(vehicle_model="two-axle", bridge_kind="continuous", span_lengths="18,24,18", show_effects=True)
    text = app._effects_text.object
    for support in (0, 12, 28, 40):
        assert f"reaction at {support:g} m, upward (kN)" in text
    assert "moment, sagging (kN·m)" in text and "moment, hogging (kN·m)" in text  # signed, apart (issue 22)
    assert "shear, negative (kN)" in text
    assert "axle 2" in text and "CSA S6 clause 3.8.4.5.3" in text and "two axles" in text
    assert "for comparison, not a code check" in text


def test_a_link_carries_the_effects_view():
    location = Location(search="?show_effects=1&effect_kind=shear&effect_x=10.5")
    app = Explorer(location=location)
    assert app.show_effects and app.effect_kind == "shear" and app.effect_x == 10.5
    assert "DAF at x = 10.0 m" in app._daf_brief.object


def test_a_modes_file_bridge_shows_deflection_and_says_why_not_moment(app):
    app._upload.filename = "two-span.csv"
    bridge = ModalBridge.continuous([25.0, 25.0], 9_000.0, 15.0, 0.02, 3)
    app._upload.value = table_from_bridge(bridge).to_csv().encode()
    app.show_effects = True
    assert app.deck.kinds == ("deflection", "acceleration")
    assert "without a stiffness model" in app._effects_text.object
    assert "deflection" in app._daf_brief.object


def test_a_failing_effects_task_is_a_message_not_a_crash(app, monkeypatch):
    monkeypatch.setattr(tasks, "deck_effects", lambda result, **options: 1 / 0)
    app.show_effects = True
    assert app.deck is None
    assert "could not be computed" in app._effects_text.object and "ZeroDivisionError" in app._effects_text.object


def test_the_card_gives_the_moments_fatigue_amplification_at_the_section(app):
    from vbi.fatigue import fatigue_ranges
    from vbi.replay import deck_effects, effects_of

    app.param.update(vehicle_model="two-axle", show_effects=True)
    text = app._effects_text.object
    assert "Fatigue amplification of the bending moment here" in text and "Δφ_fat" in text
    index = app.deck.nearest(app.effect_x)
    section = float(app.deck.sections[index])
    ranges = fatigue_ranges(effects_of(app.result, [f"moment@{section!r}"])[0])
    assert app.deck.fatigue[3][index] == pytest.approx(ranges.amplification(3), rel=1e-9)
    assert f"m = 3: {ranges.amplification(3):.3f}" in text
    assert deck_effects(app.result).fatigue == {}  # computed only when asked for
