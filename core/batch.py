"""Arrays of a batch of cases: the case axis first."""

from __future__ import annotations

import numpy as np


def stack(arrays) -> np.ndarray:
    """``arrays`` stacked on a new leading case axis, a fresh array as ``numpy.stack`` gives; a batch of
    one (a single solve) without its overhead, which a solve pays a score of times."""
    arrays = list(arrays)
    if len(arrays) == 1:
        return np.asarray(arrays[0])[None].copy()
    return np.stack(arrays)
