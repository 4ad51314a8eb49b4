"""Fatigue of a section under one crossing: the ranges of an effect's history, counted by rainflow, and the
damage-equivalent range for an S–N slope.

A detail's stress follows its internal force linearly (σ = E_effect / section modulus for a moment), so the
ranges are given in the effect's own unit (N·m for a moment, N for a shear or reaction); dividing by the
detail's modulus gives stresses, and leaves every ratio here unchanged.

A history is counted as one period of a repeating loading (a crossing, a day of traffic): by the ``rainflow``
package (ASTM E1049-85) from the history's peak round to the peak again (E1049 5.4.4), so every cycle is whole
and the residue's half cycles close among themselves. Then N repetitions of a history count exactly N times its
cycles, which is what extrapolating a crossing's or a day's damage to a life assumes. A stream too long to keep
is counted by :class:`RainflowCounter`, in bounded memory, to the same cycles.

By Palmgren–Miner's rule with an S–N curve N·Δ^m = constant, the crossing's damage equals that of one cycle
of the equivalent range

    Δ_eq = (Σ_i n_i Δ_i^m)^(1/m),

for the slopes m = 3 and m = 5 of EN 1993-1-9 (its curves' constant-amplitude and the slope below it). The
fatigue amplification is Δ_eq of the coupled history over Δ_eq of the quasi-static one (the same loads
crawling over the bridge): 1 when the bridge's dynamics do nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import rainflow

from .kernels.rainflow import four_point

SLOPES = (3, 5)  # EN 1993-1-9's S–N slopes
FATIGUE_KINDS = ("moment", "shear", "reaction", "deflection")  # the static effects a detail's stress follows


RESOLUTION = 1e-3  # a counter's bins of ranges: this wide in the logarithm (0.1 %)


def turning_points(values) -> np.ndarray:
    """The history's first and last values and every reversal between them (a plateau once): all that rainflow
    counting reads (ASTM E1049), as :func:`rainflow.reversals` gives them, at numpy's speed."""
    values = np.asarray(values, dtype=float)
    if len(values) < 2:
        return values[:0]
    distinct = values[np.concatenate([[True], np.diff(values) != 0])]
    steps = np.diff(distinct)
    turns = distinct[np.flatnonzero(steps[:-1] * steps[1:] < 0) + 1]
    return np.concatenate([values[:1], turns, values[-1:]])


def cycles(history) -> np.ndarray:
    """The rainflow cycles of ``history`` as one period of a repeating loading (see the module): rows (range,
    count), largest first, every count whole."""
    points = turning_points(history)
    if len(points) < 2:
        return np.zeros((0, 2))
    peak = int(np.argmax(points))
    loop = np.concatenate([points[peak:], points[: peak + 1]])  # the peak round to the peak again
    table = np.array([row for row in rainflow.count_cycles(loop) if row[0] > 0], dtype=float).reshape(-1, 2)
    return table[np.argsort(-table[:, 0])]


class RainflowCounter:
    """The rainflow cycles of a history fed piece by piece, in memory that does not grow with it.

    Only the residue (the turning points no cycle has closed yet) is kept; each cycle that closes goes to a bin
    of ranges RESOLUTION wide in the logarithm, which keeps its count and the exact sums of its ranges cubed and
    to the fifth (EN 1993-1-9's slopes). The bins are two arrays, their keys in order and their sums (32 bytes a
    bin, where a dict of rows took ten times that: a day's free vibration fills thousands of bins of tiny ranges).
    Bins never straddle a range in ``splits`` (a detail's cut-off and constant-amplitude limit, in the history's
    unit), so Miner's sum over them is exact. At the end the residue is counted against itself, which closes the
    loop as :func:`cycles` does (tested against it). The four-point method runs compiled
    (:func:`vbi.kernels.rainflow.four_point`); closed ranges wait in a buffer of at most PENDING
    (in at most PENDING_ARRAYS arrays) before they are binned.
    """

    POWERS = (0, 3, 5)
    PENDING = 1 << 16
    PENDING_ARRAYS = 1024  # ... or in this many arrays (a quasi-static history closes a few cycles an event)

    def __init__(self, splits=()):
        self.splits = np.sort(np.asarray(splits, dtype=float))
        self._stack = np.zeros(0)
        self._bins = (np.zeros(0, dtype=np.int64), np.zeros((0, len(self.POWERS))))  # keys in order, their sums
        self._pending: list = []
        self._waiting = 0

    def add(self, values) -> None:
        closed, self._stack = four_point(np.asarray(values, dtype=float), self._stack)
        self._hold(closed)

    def extend(self, later: RainflowCounter) -> None:
        """Count ``later`` (a counter of the history that follows this one's) on after this one, as if its history
        had been fed here: its closed cycles join these, and its residue is fed on this one's (tested)."""
        if not np.array_equal(later.splits, self.splits):
            raise ValueError("the counters' bins are split differently")
        later._flush()
        self._bins = _merged(self._bins, later._bins)
        self.add(later._stack)

    def __getstate__(self):
        self._flush()
        return self.__dict__

    def _hold(self, ranges: np.ndarray) -> None:
        if len(ranges):
            self._pending.append(ranges)
            self._waiting += len(ranges)
            if self._waiting >= self.PENDING or len(self._pending) >= self.PENDING_ARRAYS:
                self._flush()

    def _flush(self) -> None:
        if self._pending:
            self._bins = _merged(self._bins, self._binned(np.concatenate(self._pending)))
            self._pending, self._waiting = [], 0

    def _binned(self, ranges) -> tuple[np.ndarray, np.ndarray]:
        """``ranges`` binned: the bins' keys in order and their sums."""
        ranges = np.asarray(ranges, dtype=float)
        region = np.searchsorted(self.splits, ranges, side="right")
        keys = np.floor(np.log(ranges) / RESOLUTION).astype(np.int64) * 8 + region
        unique, where = np.unique(keys, return_inverse=True)
        return unique, np.column_stack([np.bincount(where, ranges**power, len(unique)) for power in self.POWERS])

    def _closed(self) -> tuple[np.ndarray, np.ndarray]:
        self._flush()
        return _merged(self._bins, self._binned(four_point(np.concatenate([self._stack, self._stack]),
                                                           np.zeros(0))[0]))  # fmt: skip

    def region_sums(self) -> np.ndarray:
        """Per region between the splits (below the first, …, above the last): the count and the sums of the
        ranges cubed and to the fifth, of the loop's cycles; shape (len(splits) + 1, 3)."""
        out = np.zeros((len(self.splits) + 1, len(self.POWERS)))
        keys, sums = self._closed()
        for region in range(len(out)):
            out[region] = sums[keys % 8 == region].sum(axis=0)
        return out

    def table(self) -> np.ndarray:
        """The loop's cycles, a row a bin: (its damage-equivalent range (Σ n Δ³ / n)^(1/3), count), largest first."""
        sums = self._closed()[1]
        table = np.column_stack([(sums[:, 1] / sums[:, 0]) ** (1 / 3), sums[:, 0]])
        return table[np.argsort(-table[:, 0])]


def _merged(bins, more) -> tuple[np.ndarray, np.ndarray]:
    """Two sets of bins (keys in order, sums) as one: the sums of a key in both added."""
    if not len(more[0]):
        return bins
    keys = np.union1d(bins[0], more[0])
    sums = np.zeros((len(keys), bins[1].shape[1]))
    sums[np.searchsorted(keys, bins[0])] = bins[1]
    sums[np.searchsorted(keys, more[0])] += more[1]
    return keys, sums


def equivalent_range(table: np.ndarray, slope: float) -> float:
    """Δ_eq = (Σ n_i Δ_i^m)^(1/m): the one cycle that does the damage of all of them (Miner's rule)."""
    if len(table) == 0:
        return 0.0
    return float(np.sum(table[:, 1] * table[:, 0] ** slope) ** (1.0 / slope))


@dataclass(frozen=True, eq=False)
class FatigueRanges:
    """One section's fatigue under one crossing.

    Attributes
    ----------
    label, unit : the effect (``moment@41``) and its unit (the ranges' unit)
    coupled, quasi_static : ndarray (k, 2), the rainflow cycles (range, count) of each history
    equivalent : dict history → dict slope → Δ_eq
    """

    label: str
    unit: str
    coupled: np.ndarray
    quasi_static: np.ndarray
    equivalent: dict

    def amplification(self, slope: int) -> float | None:
        """Δ_eq coupled / Δ_eq quasi-static for S–N slope ``slope``; None when the quasi-static one is nil."""
        static = self.equivalent["quasi_static"][slope]
        return self.equivalent["coupled"][slope] / static if static > 0 else None

    def summary(self, cycles_shown: int = 20) -> dict:
        return {
            "label": self.label, "unit": self.unit, "slopes": list(SLOPES),
            **{f"equivalent_range_{name}_m{m}": self.equivalent[name][m] for name in ("coupled", "quasi_static")
               for m in SLOPES},
            **{f"amplification_m{m}": self.amplification(m) for m in SLOPES},
            "cycles_coupled": self.coupled[:cycles_shown].tolist(),
            "cycles_quasi_static": self.quasi_static[:cycles_shown].tolist(),
            "cycle_count_coupled": float(self.coupled[:, 1].sum()) if len(self.coupled) else 0.0,
        }  # fmt: skip


def fatigue_ranges(history: EffectHistory) -> FatigueRanges:  # noqa: F821 (names only)
    """The fatigue of an :class:`vbi.effects.EffectHistory`'s section: rainflow cycles and equivalent ranges."""
    kind = history.effect.kind
    if kind not in FATIGUE_KINDS:
        raise ValueError(f"fatigue {history.effect.label}: {kind} has no static part to range; expected one of "
                         f"{', '.join(FATIGUE_KINDS)}")  # fmt: skip
    tables = {"coupled": cycles(history.whole("coupled")), "quasi_static": cycles(history.whole("quasi_static"))}
    equivalent = {name: {m: equivalent_range(table, m) for m in SLOPES} for name, table in tables.items()}
    return FatigueRanges(history.effect.label, history.effect.unit, tables["coupled"], tables["quasi_static"],
                         equivalent)  # fmt: skip
