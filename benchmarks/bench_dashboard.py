"""Time the served dashboard in headless Chromium.

Run:  python benchmarks/bench_dashboard.py

Prints the cold start (server launch to liveness, and page load to the first
plot) and the median time from a slider key press to the repainted plot over
20 changes. Needs /usr/bin/chromium (apt-get install chromium).
"""

from __future__ import annotations

import socket
import statistics
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parents[1]
STATE_JS = (ROOT / "tests" / "test_ui" / "bokeh_state.js").read_text()
CHROMIUM_ARGS = (
    "--headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
    "--disable-background-networking --disable-component-update --disable-sync"
).split()
CHANGES = 20


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


WATCH_JS = f"""() => {{
    // From inside the page, note the time of every frame at which the plotted data change.
    window.__changes = [];
    let last = ({STATE_JS})().fingerprint;
    const started = performance.now();
    const loop = () => {{
        const now = ({STATE_JS})().fingerprint;
        if (now !== last) {{ window.__changes.push(performance.timeOrigin + performance.now()); last = now; }}
        if (performance.now() - started < 1500) requestAnimationFrame(loop);
    }};
    requestAnimationFrame(loop);
}}"""


def repaint_time(page, handle) -> float:
    """Seconds from a key press to the frame at which the plotted data last changed."""
    page.evaluate(WATCH_JS)
    pressed = time.time()  # the page's clock and this one are the same machine's
    handle.press("ArrowRight")
    page.wait_for_timeout(1600)
    changes = page.evaluate("() => window.__changes")
    if not changes:
        raise RuntimeError("the plots did not change after a slider step")
    return changes[-1] / 1000 - pressed


def main() -> None:
    port = free_port()
    launched = time.perf_counter()
    server = subprocess.Popen(
        [sys.executable, "-m", "panel", "serve", str(ROOT / "dashboard" / "app.py"), "--port", str(port),
         "--address", "127.0.0.1", "--liveness", "--allow-websocket-origin", f"127.0.0.1:{port}"],
        cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    try:
        while True:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/liveness", timeout=2):
                    break
            except OSError:
                time.sleep(0.05)
        server_ready = time.perf_counter() - launched
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": 1280, "height": 900})
            start = time.perf_counter()
            page.goto(f"http://127.0.0.1:{port}/app")
            page.wait_for_function(f"() => ({STATE_JS})().gauge !== null", timeout=60_000)
            first_plot = time.perf_counter() - start
            page.wait_for_timeout(1000)

            handle = page.locator(".noUi-handle").first  # speed parameter α, stepping 0.1 → 0.2
            handle.focus()
            updates = [repaint_time(page, handle) for _ in range(CHANGES)]
            browser.close()
    finally:
        server.terminate()
        server.wait(10)

    print(f"cold start: server launch to liveness {server_ready:.2f} s; page load to first plot {first_plot:.2f} s "
          f"(total {server_ready + first_plot:.2f} s; target 5 s)")  # fmt: skip
    print(f"slider change to repainted plot, {CHANGES} changes: median {1000 * statistics.median(updates):.0f} ms, "
          f"min {1000 * min(updates):.0f} ms, max {1000 * max(updates):.0f} ms (target 150 ms median)")  # fmt: skip


if __name__ == "__main__":
    main()
