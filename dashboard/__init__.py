"""VBI Explorer's faces on :mod:`core`: the browser dashboard (``panel serve dashboard/app.py``), the
reports, and the command line (:mod:`dashboard.cli`, ``vbi``), which may use both layers because
core never imports this package.

No physics lives here. :mod:`dashboard.explorer` holds a session's inputs, keeps them in step and
solves them through :mod:`dashboard.jobs` (worker processes, :mod:`dashboard.tasks`);
:mod:`dashboard.inputs` names the inputs and their ranges, :mod:`dashboard.uploads` reads uploaded
files, :mod:`dashboard.links` reads and writes links, :mod:`dashboard.layout` arranges the page,
:mod:`dashboard.live` draws a single case and :mod:`dashboard.plots` and :mod:`dashboard.study` the studies.
"""

from pathlib import Path

VEHICLE_ASSETS = Path(__file__).resolve().parent / "vehicles"  # published vehicle sets, package data
