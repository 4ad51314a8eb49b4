"""Issue 23 in Chromium: a platoon from a link (in presentation mode too), and the Platoon study."""

from browser import open_app, open_tab, wait_for_gauge
from playwright.sync_api import expect

from core import Case, simulate
from core.traffic import TrafficLayout


def _sigma(case, layout) -> float:
    return round(100 * simulate(case, traffic=layout.crossing(case)).std_error, 2)


def test_a_link_opens_a_braking_platoon_and_draws_every_vehicle(served_app, watched_page):
    page = watched_page
    link = "?vehicle_model=two-axle&platoon=3&gap_m=10&braking=2&present=1"
    open_app(page, served_app + link)
    wait_for_gauge(page, _sigma(Case(vehicle="two-axle"), TrafficLayout(3, 10.0, 2.0)), timeout=60_000)
    drawing = page.locator("svg[aria-label='traffic of 3 vehicles at t = 0']")
    expect(drawing.locator("circle")).to_have_count(6)
    expect(drawing).to_contain_text("-2 m/s²")
    assert page.console_errors == []


def test_the_platoon_study_runs_in_the_page(served_app, watched_page):
    page = watched_page
    open_app(page, served_app + "?vehicle_model=two-axle")
    open_tab(page, "Platoon")
    run = page.get_by_role("button", name="Run the platoon study")
    run.wait_for(timeout=20_000)
    before = page.locator("canvas").count()
    run.click()
    expect(page.get_by_text("the distance the traffic travels in one period")).to_be_visible(timeout=90_000)
    assert page.locator("canvas").count() > before  # the study's plot is drawn
    assert page.console_errors == []
