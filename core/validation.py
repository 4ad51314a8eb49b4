"""Input checks shared by every validated object.

Each check raises ``ValueError`` naming the field, the value and the accepted
range, so that a message can be shown to a user as it is.
"""

from __future__ import annotations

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
        raise ValueError(f"{name} = {value!r} is not a number; expected {_describe(low, high, low_open, high_open)}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} = {value} is not finite; expected {_describe(low, high, low_open, high_open)}")
    too_low = low is not None and (value <= low if low_open else value < low)
    too_high = high is not None and (value >= high if high_open else value > high)
    if too_low or too_high:
        raise ValueError(f"{name} = {value:g} is out of range; expected {_describe(low, high, low_open, high_open)}")
    return value


def check_integer(name: str, value, low: int, high: int) -> int:
    """Return ``value`` as an int, or raise if it is not an integer in [low, high]."""
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise ValueError(f"{name} = {value!r} is not an integer; expected an integer from {low} to {high}")
    if not low <= value <= high:
        raise ValueError(f"{name} = {value} is out of range; expected an integer from {low} to {high}")
    return int(value)


def check_choice(name: str, value, choices: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``choices``, or raise listing them."""
    if value not in choices:
        listed = ", ".join(repr(c) for c in choices)
        raise ValueError(f"{name} = {value!r} is not recognised; expected one of {listed}")
    return value
