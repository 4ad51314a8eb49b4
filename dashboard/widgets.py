"""Widget tweaks for a responsive page."""

import panel as pn


class PromptSlider(pn.widgets.FloatSlider):
    """A FloatSlider whose changes reach the server at once.

    Panel holds each browser change back by 50 ms (``Syncable._debounce``) to gather
    bursts. A throttled slider reports once per release or key press, so there is no
    burst to gather: the wait would only add to every update.
    """

    _priority_changes = ["value", "value_throttled"]
