"""Text that reaches the page: every piece of it escaped, so that no link, file or name runs as script.

The dashboard shows messages in HTML panes built here, never in Markdown or HTML assembled
from raw strings: a value from a link, an upload's name or a file's contents is escaped and
shortened before it is shown.
"""

from __future__ import annotations

import html

LIMIT = 60  # characters of one user-supplied value shown in a message


def shorten(text, limit: int = LIMIT) -> str:
    """``text`` as a string of at most ``limit`` characters (an ellipsis marks a cut)."""
    text = str(text)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def escape(text, limit: int | None = None) -> str:
    """``text`` as HTML text: markup characters escaped, optionally shortened first."""
    return html.escape(shorten(text, limit) if limit else str(text), quote=True)


def bold_to_html(text: str) -> str:
    """Text whose only markup is ``**bold**``, as escaped HTML; paragraphs at blank lines."""
    paragraphs = []
    for part in str(text).split("\n\n"):
        if not part.strip():
            continue
        pieces = escape(part).split("**")
        paragraphs.append("".join(f"<b>{piece}</b>" if index % 2 else piece for index, piece in enumerate(pieces)))
    return "".join(f"<p>{paragraph}</p>" for paragraph in paragraphs)


KINDS = ("success", "warning", "danger", "info")


def notice(text: str, kind: str = "warning") -> str:
    """A boxed message, as HTML: ``text`` (plain, with ``**bold**``) escaped."""
    kind = kind if kind in KINDS else "info"
    return f'<div class="vbi-notice vbi-{kind}" role="status">{bold_to_html(text)}</div>'


NOTICE_CSS = """
.vbi-notice { border: 1px solid; border-radius: 6px; padding: 0.4em 0.9em; line-height: 1.4; }
.vbi-notice p { margin: 0.35em 0; }
.vbi-success { background: #e6f4ea; border-color: #1e7d32; color: #0d3d17; }
.vbi-warning { background: #fff4d6; border-color: #a86b00; color: #4a3000; }
.vbi-danger { background: #fde7e7; border-color: #b3261e; color: #5c0f0a; }
.vbi-info { background: #e8f0fb; border-color: #1f4e79; color: #10283f; }
"""
