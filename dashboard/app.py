"""Entry point: ``panel serve dashboard/app.py`` (or ``vbi serve``)."""

import panel as pn

from dashboard.explorer import Explorer
from dashboard.jobs import server_cache, server_pool
from dashboard.plugin import install as install_plugin
from dashboard.serving import send_without_delay

pn.extension("echarts", sizing_mode="stretch_width", notifications=False)
send_without_delay()
install_plugin()  # when served without `--plugins dashboard.plugin`: from the first session on


def create_app():
    """One Explorer per browser session, restored from the page URL; the server's workers solve for it."""
    return Explorer(location=pn.state.location, pool=server_pool(), cache=server_cache()).template()


# The page's models are built on the event loop that serves every session; recomputing the document's
# model graph once, not after each of its many roots, saves about a quarter of that time.
with pn.state.curdoc.models.freeze():
    create_app().servable()
