"""Writing result files so that a failure leaves nothing behind."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import TextIO


def write_atomically(path: str | os.PathLike, write: Callable[[TextIO], None]) -> None:
    """Call ``write`` on a temporary file beside ``path``, then rename it into place.

    An existing file at ``path`` is replaced only if ``write`` succeeds; on any
    failure the temporary file is removed and the error propagates.
    """
    path = Path(path)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as stream:
            write(stream)
        os.chmod(temporary, 0o644)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
