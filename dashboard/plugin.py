"""What ``panel serve`` loads before it starts the dashboard's server (``--plugins dashboard.plugin``, as
``vbi serve`` runs it): the Host check against DNS rebinding (:mod:`dashboard.hostguard`), and a stop
that stops the worker processes too.

Without it, SIGTERM or Ctrl-C stopped the event loop, but Python's exit then waited for every worker's
running solve (concurrent.futures joins its workers at exit): a server with a busy worker kept running
for minutes. Bokeh calls ``Server.stop`` as its loop ends, before that join; the workers are killed there.
:func:`install` is also called by the app itself, for a server started without the plugin.
"""

from __future__ import annotations

from bokeh.server.server import Server

from . import hostguard, jobs

ROUTES: list = []  # Panel's plugin interface: this plugin adds no page


def install() -> None:
    """The Host check on every server of this process, and the workers stopped with the server (once)."""
    hostguard.install()
    hostguard.guard_running_servers()
    if getattr(Server, "_vbi_stops_workers", False):
        return
    stop = Server.stop

    def stop_with_workers(self, *args, **kwargs):
        jobs.stop_server_pool()
        return stop(self, *args, **kwargs)

    Server.stop = stop_with_workers
    Server._vbi_stops_workers = True


install()
