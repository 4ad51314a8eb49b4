"""Panel's Fast design without its web font, so that the page stays on this machine."""

from panel.theme.fast import Fast as _PanelFast


class Fast(_PanelFast):
    """The Fast design minus the Google Fonts stylesheet (system fonts are used instead).

    Keeps the class name: Panel derives the paths of the design's own files from it.
    """

    _resources = {kind: files for kind, files in _PanelFast._resources.items() if kind != "font"}
