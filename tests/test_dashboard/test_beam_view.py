"""The bridge as built in the dashboard, without a browser (issue 26): bearings, haunches, a damaged zone."""

import numpy as np
import pytest

from core import Case, simulate
from core.beam import BeamAsBuilt, Segment, Support, damage
from dashboard.explorer import Explorer


def test_bearings_and_damage_change_the_modes_as_core_says():
    explorer = Explorer()
    explorer.param.update(bearing_stiffness=200.0, damage_length=2.0, damage_at=20.0, damage_loss=0.5)
    assert explorer.status == ""
    built = BeamAsBuilt((Support(0.0, 2e8), Support(40.0, 2e8)), (damage(19.0, 21.0, 0.5),))
    expected = simulate(Case(as_built=built))
    assert explorer.result.std_error == pytest.approx(expected.std_error, rel=1e-12)
    np.testing.assert_allclose(explorer.result.crossing.bridge.frequencies, expected.crossing.bridge.frequencies)
    assert "its first frequencies 2.59, 7.05" in explorer._bridge_text.object
    query = explorer.query()
    again = Explorer()
    assert again.apply_query(query) == ""
    again._solve()
    assert again.result.std_error == pytest.approx(expected.std_error, rel=1e-12)


def test_haunches_sit_over_the_piers_of_continuous_spans():
    explorer = Explorer()
    explorer.haunch = 2.0
    assert "haunches sit over the piers of continuous spans" in explorer.status
    explorer.bridge_kind = "continuous"
    assert explorer.status == "", explorer.status
    haunches = (Segment(12 - 0.15 * 12, 12 + 0.15 * 16, 2.0, 1.0), Segment(28 - 0.15 * 16, 28 + 0.15 * 12, 2.0, 1.0))
    expected = Case(spans=(18, 24, 18), as_built=BeamAsBuilt(segments=haunches))
    np.testing.assert_allclose(explorer.result.crossing.bridge.frequencies, expected.bridge().frequencies)
    explorer.show_effects = True
    assert explorer.deck is not None and "moment" in explorer.deck.kinds  # exact effects on the beam as built


def test_the_report_draws_the_beam_as_built_and_lists_its_modes():
    explorer = Explorer()
    explorer.param.update(bearing_stiffness=200.0, damage_length=2.0, damage_at=20.0, damage_loss=0.5)
    html = explorer.report_html()
    assert 'aria-label="the beam as built"' in html and "EI ×0.5" in html and "2e+08 N/m" in html
    first = explorer.result.crossing.bridge.frequencies[0] / (2 * np.pi)
    assert f"<td>1</td><td>{first:.4g}</td>" in html
    assert "--bearings 200000000.0 --damage 19.0:21.0:0.5" in explorer.report_options()["command"]
