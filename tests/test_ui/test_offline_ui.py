"""Every tab and every click path of the served page stays on this machine: a lecture hall may have no internet."""

from pathlib import Path

from browser import off_machine, open_app, open_tab
from playwright.sync_api import expect

ASSETS = Path(__file__).resolve().parents[2] / "assets"


def click_middle_of_last_plot(page) -> None:
    box = page.locator("canvas").filter(visible=True).last.bounding_box()
    page.mouse.click(box["x"] + 0.45 * box["width"], box["y"] + 0.45 * box["height"])
    page.wait_for_timeout(1500)


def test_no_tab_click_upload_or_download_fetches_anything_off_the_machine(served_app, watched_page, tmp_path):
    page = watched_page
    open_app(page, served_app)
    for tab in ("Physical", "Model", "Solver", "Report", "Case"):
        open_tab(page, tab)
        page.wait_for_timeout(300)
    open_tab(page, "Report")
    with page.expect_download(timeout=90_000) as download:
        page.get_by_role("button", name="Export report").click()
    download.value.save_as(tmp_path / "report.html")
    for tab, run in (("Parametric study", "Run"), ("Interaction map", "Run")):
        open_tab(page, tab)
        page.get_by_role("button", name=run).click()
        expect(page.get_by_role("button", name=run)).to_be_enabled(timeout=60_000)
        page.wait_for_timeout(1000)
        click_middle_of_last_plot(page)  # loads the clicked case into the main view
    open_tab(page, "Rough road: realisations")
    page.wait_for_timeout(500)
    open_tab(page, "Single case")
    page.wait_for_timeout(500)
    open_tab(page, "Model")
    page.locator("input[type=file][accept='.csv']").set_input_files(str(ASSETS / "measured-profile.csv"))
    expect(page.locator("body")).to_contain_text("the road is a measured profile", timeout=30_000)
    page.locator("input[type=file][accept='.csv,.json']").set_input_files(str(ASSETS / "three-span-modes.csv"))
    expect(page.locator("body")).to_contain_text("the measured profile ends", timeout=30_000)  # 60 m: refused
    assert off_machine(page.requests) == []
    assert page.console_errors == []
