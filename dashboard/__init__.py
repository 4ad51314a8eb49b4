"""VBI Explorer's browser dashboard: ``panel serve dashboard/app.py``.

No physics lives here: :mod:`dashboard.explorer` holds the inputs and calls
:mod:`core`; :mod:`dashboard.plots` turns results into HoloViews elements.
"""
