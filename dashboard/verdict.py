"""Plain-language verdicts from a core Result, as Markdown."""

from __future__ import annotations

from core import THRESHOLD


def verdict(result) -> tuple[str, str]:
    """(alert type, Markdown) saying whether interaction matters and what the paper's guideline says."""
    sigma, limit = 100 * result.std_error, 100 * THRESHOLD
    guide = result.guideline
    if result.interaction_important:
        kind = "danger"
        headline = f"**Interaction matters here**: σ_ε = {sigma:.2f} % is above the {limit:g} % threshold."
    else:
        kind = "success"
        headline = f"**Interaction can be ignored**: σ_ε = {sigma:.2f} % is below the {limit:g} % threshold."
    says = "can be ignored" if guide.negligible else "matters"
    lines = [headline, "", f"The paper's guideline says interaction {says} ({guide.reason})."]
    if not result.guideline_agrees:
        kind = "warning"
        lines.append("**The guideline and the computation disagree for this case.**")
    if not guide.applies:
        lines.append("The guideline was not stated for this case: " + "; ".join(guide.caveats) + ".")
    lines += [f"⚠ {text}" for text in result.warnings]
    return kind, "\n\n".join(lines)
