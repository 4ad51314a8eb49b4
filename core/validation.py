"""Input checks shared by every validated object.

Each check raises ``ValueError`` naming the field, the value and the accepted
range, so that a message can be shown to a user as it is.
"""

from __future__ import annotations

import difflib
import math
from numbers import Integral, Real


def _describe(low: float | None, high: float | None, low_open: bool, high_open: bool) -> str:
    parts = []
    if low is not None:
        parts.append(f"{'>' if low_open else '>='} {low:g}")
    if high is not None:
        parts.append(f"{'<' if high_open else '<='} {high:g}")
    return "a finite number " + " and ".join(parts) if parts else "a finite number"


def check_number(
    name: str,
    value,
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """Return ``value`` as a float, or raise if it is not a finite number in range."""
    if type(value) is not float and (isinstance(value, bool) or not isinstance(value, Real)):  # floats skip the ABC
        expected = _describe(low, high, low_open, high_open)
        raise ValueError(f"{name} = {_shown(value)} is not a number; expected {expected}")
    try:
        value = float(value)
    except OverflowError:  # an integer beyond any float
        raise ValueError(f"{name} = {_shown(value)} is out of range; expected "
                         f"{_describe(low, high, low_open, high_open)}") from None
    if not math.isfinite(value):
        raise ValueError(f"{name} = {value} is not finite; expected {_describe(low, high, low_open, high_open)}")
    too_low = low is not None and (value <= low if low_open else value < low)
    too_high = high is not None and (value >= high if high_open else value > high)
    if too_low or too_high:
        raise ValueError(f"{name} = {value:g} is out of range; expected {_describe(low, high, low_open, high_open)}")
    return value


def _shown(value) -> str:
    """A value as a message shows it: at most 40 characters, so that a hostile value cannot flood a page."""
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 10**30:
        return f"an integer of {len(str(abs(value))) if abs(value) < 10**4000 else 'over 4000'} digits"
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def check_integer(name: str, value, low: int, high: int) -> int:
    """Return ``value`` as an int, or raise if it is not an integer in [low, high] (2.0 passes; 3.9 and True do not)."""
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise ValueError(f"{name} = {_shown(value)} is not an integer; expected an integer from {low} to {high}")
    if not low <= value <= high:
        raise ValueError(f"{name} = {_shown(value)} is out of range; expected an integer from {low} to {high}")
    return int(value)


def check_choice(name: str, value, choices: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``choices``, or raise listing them."""
    if value not in choices:
        listed = ", ".join(repr(c) for c in choices)
        raise ValueError(f"{name} = {value!r} is not recognised; expected one of {listed}")
    return value


def unit_slip(value, low: float | None, high: float | None, unit: str, slips) -> str:
    """`` (did you mean 14 t/m = 14000 kg/m?)`` when one of ``slips`` ((unit, factor to SI), …) brings an
    out-of-range ``value`` into [low, high], else ''."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or abs(value) > 1e300:
        return ""
    if not math.isfinite(value):
        return ""
    for slip, factor in slips:
        converted = value * factor
        if (low is None or converted >= low) and (high is None or converted <= high):
            return f" (did you mean {value:g} {slip} = {converted:g} {unit}?)"
    return ""


def suggestion(key: str, known) -> str:
    """``: did you mean NAME?`` for the known name nearest to a misspelt ``key``, or ''."""
    close = difflib.get_close_matches(str(key), [str(name) for name in known], n=1, cutoff=0.6)
    return f": did you mean {close[0]}?" if close else ""


def known_keys(label: str, prefix: str, mapping: dict, allowed) -> None:
    """Refuse the first key of ``mapping`` not in ``allowed``, naming it and the nearest known key."""
    for key in mapping:
        if key not in allowed:
            shown = str(key)[:60]
            raise ValueError(f"{label}: unknown key {prefix}{shown}{suggestion(key, allowed)} (expected one of "
                             f"{', '.join(sorted(allowed))})")  # fmt: skip
