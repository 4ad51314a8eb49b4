"""Server settings the dashboard needs beyond Panel's defaults."""

from __future__ import annotations


def send_without_delay() -> None:
    """Turn off Nagle's algorithm on the server's websockets.

    Bokeh sends each update as several websocket frames (header, metadata, content, one per
    array buffer). With Nagle's algorithm on, which Tornado leaves to the application, every
    frame after the first waits for the browser's delayed ACK, up to 40 ms per update.
    ``tests/test_dashboard/test_serving.py`` fails if Panel's handler stops calling this.
    """
    from panel.io.server import WSHandler

    if getattr(WSHandler, "_sends_without_delay", False):
        return
    opened = WSHandler.open

    def open_without_delay(self, *args, **kwargs):
        self.set_nodelay(True)
        return opened(self, *args, **kwargs)

    WSHandler.open = open_without_delay
    WSHandler._sends_without_delay = True
