"""A bridge described by its vibration modes.

Deflection (positive downward) is ``y(x, t) = Σ_n φ_n(x) q_n(t)``, and each
modal coordinate obeys

    q̈_n + 2 ζ_n ω_n q̇_n + ω_n² q_n = (1/M_n) Σ_l φ_n(x_l(t)) P_l(t),

where the wheel loads ``P_l`` act at positions ``x_l`` on the span
``0 ≤ x ≤ L``; a wheel off the span contributes nothing. The mode shapes may
come from a formula (the simply-supported beam) or from a table of samples
(finite elements, a modal test).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import linalg
from scipy.interpolate import CubicSpline

from .batch import Memo, read_only
from .beam import FEStatics, beam_modes, describe
from .convolution import FilterBank, exponential_kernels, hold_weights
from .statics import BeamStatics
from .validation import check_integer, check_number

ShapeFunction = Callable[[np.ndarray], np.ndarray]
_MEASURED = Memo(64)  # ModalBridge.shape_measures of tabulated shapes, by the shapes' key


@dataclass(frozen=True, eq=False)
class ModalBridge:
    """A modal model of a bridge span.

    Attributes
    ----------
    span : float
        Length L (m).
    frequencies : ndarray, shape (modes,)
        Undamped natural circular frequencies ω_n (rad/s), positive.
    damping : ndarray, shape (modes,)
        Modal damping ratios ζ_n, 0 to MAX_MODE_DAMPING (above 1 a mode is overdamped, as Rayleigh damping
        makes the fastest ones).
    modal_masses : ndarray, shape (modes,)
        M_n = ∫ m φ_n² dx (kg), positive.
    shape, slope : callable
        ``shape(x)`` returns φ_n(x) with shape (modes, len(x)) for x in metres;
        ``slope(x)`` returns dφ_n/dx (1/m). Both are zero off the span.
    name : str
        A label for reports.
    response_point : float or None
        Where responses are measured by default (m): midspan of the longest span.
    supports : tuple of float
        Positions of the supports (m), for drawing; empty when unknown.
    statics : BeamStatics or None
        The beam's exact static influence lines (:mod:`vbi.statics`), for moments, shears and
        reactions by mode acceleration (:mod:`vbi.effects`); None for modes from a table, which
        carry no stiffness model.
    """

    span: float
    frequencies: np.ndarray
    damping: np.ndarray
    modal_masses: np.ndarray
    shape: ShapeFunction
    slope: ShapeFunction
    name: str = "modal bridge"
    response_point: float | None = None
    supports: tuple[float, ...] = ()
    statics: BeamStatics | None = None

    def __post_init__(self):
        check_number("span", self.span, 0, low_open=True)
        for field in ("frequencies", "damping", "modal_masses"):
            values = np.atleast_1d(np.asarray(getattr(self, field), dtype=float))
            object.__setattr__(self, field, values)
        modes = len(self.frequencies)
        if modes < 1 or len(self.damping) != modes or len(self.modal_masses) != modes:
            raise ValueError(
                f"frequencies, damping and modal_masses must have one value per mode; got "
                f"{len(self.frequencies)}, {len(self.damping)} and {len(self.modal_masses)}"
            )
        for n in range(modes):
            check_number(f"frequencies[{n}]", self.frequencies[n], 0, low_open=True)
            check_number(f"damping[{n}]", self.damping[n], 0, MAX_MODE_DAMPING)
            check_number(f"modal_masses[{n}]", self.modal_masses[n], 0, low_open=True)
        if self.response_point is None:
            object.__setattr__(self, "response_point", self.span / 2)
        check_number("response_point", self.response_point, 0, self.span)

    @property
    def modes(self) -> int:
        return len(self.frequencies)

    @functools.cached_property
    def shape_measures(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For each mode: max|φ_n|, max|dφ_n/dx| / max|φ_n| (1/m; a load moving at V forces mode n at up
        to V times this) and max(|φ_n(0)|, |φ_n(L)|) / max|φ_n| (how abruptly a load arrives on it)."""
        exact = getattr(self.shape, "measures", None)
        if exact is not None:
            return exact()
        # the same shapes on another bridge object (a study's cases) are measured once
        return _MEASURED.get(getattr(self.shape, "key", None), self._measure_shapes)

    def _measure_shapes(self):
        x = np.linspace(0.0, self.span, 4097)
        shapes = np.abs(self.shape(x))
        peaks = shapes.max(axis=1)
        wavenumbers = np.max(np.abs(self.slope(x)), axis=1) / peaks
        return peaks, wavenumbers, np.maximum(shapes[:, 0], shapes[:, -1]) / peaks

    @functools.cached_property
    def static_key(self) -> tuple | None:
        """What the bridge's static response depends on, as primitives (None when its shapes have no ``key``):
        alike bridges of a study share the static deflection under alike vehicles."""
        shape_key = getattr(self.shape, "key", None)
        return None if shape_key is None else (shape_key, self.modal_masses.tobytes(), self.frequencies.tobytes())

    @functools.cached_property
    def quasi_static_terms(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
        """What :attr:`vbi.crossing.Crossing.resolved_modes` needs of the bridge alone: each mode's share of
        the static flexibility under a load at its peak, φ̂_n² / (M_n ω_n²) normalised; how abruptly a load
        arrives on it; its wavenumber over its frequency, k_n / ω_n (s/m); and which mode is the slowest."""
        peaks, wavenumbers, abrupt = self.shape_measures
        flexibility = peaks**2 / (self.modal_masses * self.frequencies**2)
        return flexibility / flexibility.sum(), abrupt, wavenumbers / self.frequencies, int(np.argmin(self.frequencies))

    @classmethod
    def simply_supported(
        cls, span: float, mass_per_length: float, omega_1: float, damping: float, modes: int = 3
    ) -> ModalBridge:
        """Euler–Bernoulli beam on simple supports.

        φ_n = sin(nπx/L), M_n = mL/2 and ω_n = n² ω_1.

        Parameters
        ----------
        span : float, L (m)
        mass_per_length : float, m (kg/m)
        omega_1 : float, first natural frequency (rad/s)
        damping : float, ζ for every mode, in [0, 1)
        modes : int, number of modes, 1 to 50
        """
        span = check_number("span", span, 0, low_open=True)
        mass_per_length = check_number("mass_per_length", mass_per_length, 0, low_open=True)
        omega_1 = check_number("omega_1", omega_1, 0, low_open=True)
        modes = check_integer("modes", modes, 1, 50)
        n = np.arange(1, modes + 1)
        shapes = _SineShapes(span, n * np.pi / span)

        return cls(
            span=span,
            frequencies=n**2 * omega_1,
            damping=np.full(modes, damping, dtype=float),
            modal_masses=np.full(modes, mass_per_length * span / 2),
            shape=shapes,
            slope=shapes.derivative(),
            name=f"simply supported, L = {span:g} m, {modes} modes",
            supports=(0.0, span),
            statics=BeamStatics((0.0, span), mass_per_length * omega_1**2 * span**4 / np.pi**4, mass_per_length),
        )

    @classmethod
    def continuous(cls, spans, mass_per_length: float, omega_1: float, damping: float, modes: int = 3) -> ModalBridge:
        """A uniform Euler–Bernoulli beam continuous over pinned supports.

        The modes come from a fine finite-element model (Hermite cubic elements,
        at least ELEMENTS_PER_SPAN per span), with EI set so that the first frequency is
        ``omega_1``; the shapes are normalised to a largest |φ_n| of 1, and
        M_n = ∫ m φ_n² dx. Responses are measured at midspan of the longest span.

        Parameters
        ----------
        spans : sequence of float, span lengths (m), 1 to 10 spans
        mass_per_length : float, m (kg/m)
        omega_1 : float, first natural frequency (rad/s)
        damping : float, ζ for every mode, in [0, 1)
        modes : int, 1 to 50
        """
        spans = np.atleast_1d(np.asarray(spans, dtype=float))
        if spans.ndim != 1 or not 1 <= len(spans) <= 10:
            raise ValueError(f"spans must list 1 to 10 span lengths; got {len(spans)}")
        for i, length in enumerate(spans):
            check_number(f"spans[{i}]", length, 0, low_open=True)
        mass_per_length = check_number("mass_per_length", mass_per_length, 0, low_open=True)
        omega_1 = check_number("omega_1", omega_1, 0, low_open=True)
        modes = check_integer("modes", modes, 1, 50)
        # Solved on unit length and mass for the spans' shares, rounded to 12 digits, then scaled:
        # the eigensolver resolves the lowest frequencies to about 1e-8 only, and identical inputs
        # make that error identical for every bridge, so that cases stay non-dimensional.
        total = spans.sum()
        shares = tuple(float(share) for share in np.round(spans / total, 12))
        nodes, frequencies, nodal, masses = (array.copy() for array in _unit_continuous_modes(shares, modes))
        nodes, masses = nodes * total, masses * mass_per_length * total
        nodal = nodal * np.array([1.0, 1.0 / total])
        # EI = 1 on the unit beam; ω scales as √(EI / (m L⁴))
        rigidity = mass_per_length * total**4 * (omega_1 / frequencies[0]) ** 2
        frequencies *= omega_1 / frequencies[0]
        shape = _HermiteShapes(nodes, nodal)
        slope = shape.derivative()
        supports = np.concatenate([[0.0], np.cumsum(spans)])
        longest = int(np.argmax(spans))
        count = len(spans)
        name = f"{count} continuous spans of {', '.join(f'{length:g}' for length in spans)} m, {modes} modes"
        return cls(
            span=float(supports[-1]),
            frequencies=frequencies,
            damping=np.full(modes, damping, dtype=float),
            modal_masses=masses,
            shape=shape,
            slope=slope,
            name=name if count > 1 else f"simply supported, L = {spans[0]:g} m, {modes} modes",
            response_point=float(supports[longest] + spans[longest] / 2),
            supports=tuple(float(s) for s in supports),
            statics=BeamStatics(tuple(float(s) for s in supports), rigidity, mass_per_length),
        )

    @classmethod
    def as_built(cls, spans, mass_per_length: float, omega_1: float, damping: float, modes: int, built) -> ModalBridge:
        """The beam as built (:class:`vbi.beam.BeamAsBuilt`: elastic bearings, segments of another section):
        EI is the uniform pinned reference beam's whose first frequency is ``omega_1``, and the modes are the
        finite-element model's (:func:`vbi.beam.beam_modes`), so their frequencies follow from it; its static
        influence lines come from the same model (:class:`vbi.beam.FEStatics`)."""
        reference = cls.continuous(spans, mass_per_length, omega_1, damping, modes)
        span_ends = np.asarray(reference.supports, dtype=float)
        built.check(span_ends)
        nodes, frequencies, nodal, masses = beam_modes(span_ends, reference.statics.flexural_rigidity,
                                                       mass_per_length, modes, built)  # fmt: skip
        shape = _HermiteShapes(nodes, nodal)
        return cls(
            span=reference.span,
            frequencies=frequencies,
            damping=np.full(modes, damping, dtype=float),
            modal_masses=masses,
            shape=shape,
            slope=shape.derivative(),
            name=f"{reference.name.rsplit(',', 1)[0]} as built ({describe(built)}), {modes} modes",
            response_point=reference.response_point,
            supports=reference.supports,
            statics=FEStatics(span_ends, reference.statics.flexural_rigidity, mass_per_length, built),
        )

    @classmethod
    def from_table(
        cls,
        span: float,
        x: np.ndarray,
        shapes: np.ndarray,
        frequencies: np.ndarray,
        damping: np.ndarray,
        modal_masses: np.ndarray,
        name: str = "tabulated modes",
        response_point: float | None = None,
    ) -> ModalBridge:
        """Mode shapes sampled at stations ``x``, interpolated by cubic splines.

        Parameters
        ----------
        span : float, L (m)
        x : ndarray, shape (k,), strictly increasing stations in [0, L] (m), k ≥ 2
        shapes : ndarray, shape (modes, k), φ_n at the stations
        frequencies, damping, modal_masses : ndarray, shape (modes,)
            As for :class:`ModalBridge`; frequencies in rad/s, masses in kg.
        """
        span = check_number("span", span, 0, low_open=True)
        x = np.asarray(x, dtype=float)
        shapes = np.atleast_2d(np.asarray(shapes, dtype=float))
        if x.ndim != 1 or len(x) < 2:
            raise ValueError(f"x must hold at least 2 stations; got {x.size}")
        if not np.all(np.isfinite(x)) or np.any(np.diff(x) <= 0):
            raise ValueError("x must be finite and strictly increasing")
        if x[0] < 0 or x[-1] > span:
            raise ValueError(f"x must lie within the span [0, {span:g}] m; got [{x[0]:g}, {x[-1]:g}]")
        if shapes.shape[1] != len(x):
            raise ValueError(f"shapes must have one column per station: {len(x)}; got {shapes.shape[1]}")
        if not np.all(np.isfinite(shapes)):
            raise ValueError("shapes must be finite")
        shape = _SplineShapes(CubicSpline(x, shapes, axis=1), float(x[0]), float(x[-1]))
        slope = shape.derivative()
        return cls(span, frequencies, damping, modal_masses, shape, slope, name, response_point)

    def static_response(self, point: float, positions: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """Static deflection (m) at ``point`` under ``loads`` (N) at ``positions`` (m).

        ``positions`` and ``loads`` have shape (wheels, k); the result has shape (k,).
        """
        at_point = self.shape(np.array([point]))[:, 0] / (self.modal_masses * self.frequencies**2)
        positions = np.asarray(positions, dtype=float)
        samples = positions.shape[-1]
        block = max(1, STATIC_BLOCK // (len(at_point) * len(positions)))  # shapes are (modes, wheels, k)
        if samples <= block:
            return np.einsum("n,nwk,wk->k", at_point, self.shape(positions), loads)
        # a block of samples at a time, each sample's sum as in one go: a long event's shapes would be large
        return np.concatenate([np.einsum("n,nwk,wk->k", at_point, self.shape(positions[:, k:k + block]),
                                         loads[:, k:k + block]) for k in range(0, samples, block)])  # fmt: skip

    def modal_filter(self, dt: float, n: int) -> FilterBank:
        """Filter from modal forces g_n (N/kg) to [q_n; q̇_n], i.e. to 2·modes outputs."""
        bank = modal_filter(self.frequencies[None], self.damping[None], np.array([dt]), n)
        return bank.take(0)


_PATCH_GAUSS = np.polynomial.legendre.leggauss(4)


def patch_average(function, x, patch: float, span: float) -> np.ndarray:
    """``function`` (values (..., *x.shape), zero off the deck) averaged over a tyre patch of length ``patch`` (m)
    centred on each of ``x``: the load a tyre spreads uniformly over its patch, the part of the patch off the
    deck carried by the road. By Gauss–Legendre over the part of the patch on the deck."""
    x = np.asarray(x, dtype=float)
    low, high = np.clip(x - patch / 2, 0.0, span), np.clip(x + patch / 2, 0.0, span)
    middle, half = (low + high) / 2, (high - low) / 2
    nodes, weights = _PATCH_GAUSS
    total = sum(weight * function(middle + node * half) for node, weight in zip(nodes, weights, strict=True))
    return total * (half / patch)


class PatchShapes:
    """Mode shapes under a tyre of patch length ``patch`` (m): φ_n averaged over the patch (the generalised
    force of a load spread over it, and by reciprocity the mean deflection it rides on), or with ``slope``,
    its exact derivative along the deck, (φ_n(x + a/2) − φ_n(x − a/2)) / a (φ_n is zero off the deck). Alike
    patches on alike shapes share a ``key`` (a study's cases are evaluated together)."""

    def __init__(self, shape: ShapeFunction, patch: float, span: float, slope: bool = False):
        self.shape, self.patch, self.span, self.slope = shape, float(patch), float(span), slope
        self.key = ("patch", getattr(shape, "key", id(shape)), self.patch, self.span, slope)

    def __call__(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if self.slope:
            half = self.patch / 2
            return (self.shape(x + half) - self.shape(x - half)) / self.patch
        return patch_average(self.shape, x, self.patch, self.span)


def wheel_shapes(bridge: ModalBridge, patch: float) -> tuple[ShapeFunction, ShapeFunction]:
    """The shape and slope functions a wheel meets: the bridge's own for a point tyre, else :class:`PatchShapes`."""
    if not patch:
        return bridge.shape, bridge.slope
    return PatchShapes(bridge.shape, patch, bridge.span), PatchShapes(bridge.shape, patch, bridge.span, slope=True)


MAX_MODE_DAMPING = 100.0  # a mode's ratio from Rayleigh's coefficients may exceed 1 (overdamped) far up
CRITICAL_BAND = 1e-6  # a ratio this close to 1 is taken at 1 ± CRITICAL_BAND: its two poles stay apart


def mode_poles(frequencies: np.ndarray, damping: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each mode's two poles λ₁, λ₂ (its impulse response is (e^{λ₁t} − e^{λ₂t})/(λ₁ − λ₂)): a conjugate
    pair −ζω ± iω_d below critical damping, two real ones −ζω ± ω√(ζ² − 1) above it. A ratio within
    CRITICAL_BAND of 1 is moved to the band's edge (the response changes by about that fraction)."""
    near = np.abs(damping - 1) < CRITICAL_BAND
    damping = np.where(near, np.where(damping < 1, 1 - CRITICAL_BAND, 1 + CRITICAL_BAND), damping)
    spread = frequencies * np.sqrt((damping**2 - 1).astype(complex))  # i ω_d below critical, real above
    spread = np.where(damping < 1, 1j * np.abs(spread.imag), spread.real)
    return -damping * frequencies + spread, -damping * frequencies - spread


FREE_DECAY = 0.01  # the free vibration after the last wheel leaves is followed until it decays to this share
FREE_PERIODS = 50  # ... or for at most this many periods of the slowest mode (a lightly damped bridge)


def free_vibration(bridge: ModalBridge, q: np.ndarray, q_rate: np.ndarray, step: float):
    """The bridge's free vibration from modal coordinates ``q`` and rates ``q_rate`` (modes,), in closed form
    (each mode's q = c₁e^{λ₁t} + c₂e^{λ₂t}, no time stepping), at t = step, 2·step, … until the slowest mode's
    envelope has decayed to FREE_DECAY, or for FREE_PERIODS periods of the slowest mode if that is sooner.

    Returns t (K,) and q, q̇ (modes, K)."""
    first, second = mode_poles(bridge.frequencies, bridge.damping)
    rate = -np.maximum(first.real, second.real).max()  # the slowest decay, 1/s
    longest = FREE_PERIODS * 2 * np.pi / bridge.frequencies.min()
    duration = min(np.log(1 / FREE_DECAY) / rate, longest) if rate > 0 else longest
    t = step * np.arange(1, max(1, int(np.ceil(duration / step))) + 1)
    return (t, *free_response(bridge, q, q_rate, t))


def free_response(bridge: ModalBridge, q: np.ndarray, q_rate: np.ndarray, t: np.ndarray):
    """The modes' free vibration q, q̇ (modes, len(t)) at times ``t`` (s) after they had ``q`` and ``q_rate``
    (modes,): each mode's q = c₁e^{λ₁t} + c₂e^{λ₂t}, in closed form."""
    return modal_free(bridge.frequencies, bridge.damping, q, q_rate, t)


def modal_free(frequencies: np.ndarray, damping: np.ndarray, q: np.ndarray, q_rate: np.ndarray, t: np.ndarray):
    """:func:`free_response` of modes given by their frequencies (rad/s) and damping ratios."""
    first, second = mode_poles(np.asarray(frequencies, dtype=float), np.asarray(damping, dtype=float))
    t = np.asarray(t, dtype=float)
    gap = (first - second)[:, None]
    q, q_rate = np.asarray(q, dtype=float)[:, None], np.asarray(q_rate, dtype=float)[:, None]
    one, two = (q_rate - second[:, None] * q) / gap, (first[:, None] * q - q_rate) / gap
    if np.all(first.imag > 0):  # every mode below critical: the poles and the terms are conjugates, q = 2 Re(·)
        growth = np.exp(first[:, None] * t)
        return 2 * np.real(one * growth), 2 * np.real(one * first[:, None] * growth)
    growth = np.exp(first[:, None] * t), np.exp(second[:, None] * t)
    free = np.real(one * growth[0] + two * growth[1])
    free_rate = np.real(one * first[:, None] * growth[0] + two * second[:, None] * growth[1])
    return free, free_rate


def modal_filter(frequencies: np.ndarray, damping: np.ndarray, dt: np.ndarray, n: int) -> FilterBank:
    """Filters from modal forces g_n (N/kg) to [q_n; q̇_n] for a batch: arrays (B, modes), dt (B,)."""
    first, second = mode_poles(frequencies, damping)
    kernels = [exponential_kernels(poles, dt[:, None], n) for poles in (first, second)]  # (B, modes, n) each
    # h = (e^{λ₁t} − e^{λ₂t})/(λ₁ − λ₂) is the displacement impulse response, ḣ the same with λ₁, λ₂ as weights
    gap = (first - second)[:, None, :, None]

    def combined(part):
        one, two = kernels[0][part][:, None], kernels[1][part][:, None]
        power = np.array([0, 1])[None, :, None, None]
        return np.real((first[:, None, :, None] ** power * one - second[:, None, :, None] ** power * two) / gap)

    return FilterBank(combined(0), combined(1), diagonal=True)


_RECURSIONS = Memo(16)  # a bridge solved again at the same step (a rerun, a study's repeated cases)


def modal_recursion(frequencies: np.ndarray, damping: np.ndarray, dt: np.ndarray, modal_masses: np.ndarray):
    """:func:`_modal_recursion`, kept for arrays seen before (read-only: grids share them)."""
    key = tuple(np.ascontiguousarray(part).tobytes() for part in (frequencies, damping, dt, modal_masses))
    return _RECURSIONS.get((key, frequencies.shape),
                           lambda: read_only(*_modal_recursion(frequencies, damping, dt, modal_masses)))


def _modal_recursion(frequencies: np.ndarray, damping: np.ndarray, dt: np.ndarray, modal_masses: np.ndarray):
    """What :mod:`vbi.kernels` needs to filter wheel loads to modal [q_n; q̇_n] by recursion, for a batch
    (arrays (B, modes), dt (B,)): the poles λ, e^{λΔt} and the hold's head and body weights
    (B, 4, modes), and 1/M_n and 1/ω_d (B, 2, modes). An overdamped mode's two real poles are packed
    into one complex number each (λ₁ + iλ₂, whose negative imaginary part marks it), its body weight is
    multiplied by e^{λΔt}, and 1/(λ₁ − λ₂) stands for 1/ω_d."""
    if damping.max() < 1 - CRITICAL_BAND:  # every mode below critical (the paper's bridge): one pole each
        damped = frequencies * np.sqrt(1 - damping**2)
        poles = -damping * frequencies + 1j * damped
        head, body = hold_weights(poles, dt[:, None])
        packed = np.stack([poles, np.exp(poles * dt[:, None]), head, body], axis=1)
        return packed, np.stack([1 / modal_masses, 1 / damped], axis=1)
    first, second = mode_poles(frequencies, damping)
    over = (first.imag == 0)[:, None, :]
    dt = dt[:, None]
    poles = np.stack([first, second])  # both poles of every mode at once
    heads, bodies = hold_weights(poles, dt)
    growths = np.exp(poles * dt)
    if over.any():  # a fast real pole's body weight overflows alone: an overdamped mode carries e^{λΔt}·body
        mu = poles.real * dt
        bodies = np.where(over[:, 0], (np.expm1(mu) / np.where(mu == 0, 1.0, mu)) ** 2 * dt, bodies)
    parts = [np.stack([poles[k], growths[k], heads[k], bodies[k]], axis=1) for k in range(2)]
    packed = np.where(over, parts[0].real + 1j * parts[1].real, parts[0])
    scale = 1 / np.where(first.imag == 0, (first - second).real, np.abs(first.imag))
    return packed, np.stack([1 / modal_masses, scale], axis=1)


ELEMENTS_PER_SPAN = 40


@functools.lru_cache(maxsize=64)
def _unit_continuous_modes(shares: tuple[float, ...], modes: int):
    """:func:`_continuous_modes` of a beam of unit length and mass, cached: sweeps and Monte Carlo
    studies solve the same beam many times."""
    return _continuous_modes(np.array(shares), 1.0, modes)


def _continuous_modes(spans: np.ndarray, mass_per_length: float, modes: int):
    """Nodes, frequencies for EI = 1, nodal [w, θ] shapes (modes, nodes, 2) and modal masses."""
    per_span = max(ELEMENTS_PER_SPAN, 8 * -(-modes // len(spans)))  # 8 elements per half-wave and span
    starts = np.cumsum(spans) - spans
    pieces = [start + np.linspace(0, length, per_span + 1)[1:] for start, length in zip(starts, spans, strict=True)]
    nodes = np.concatenate([[0.0], *pieces])
    size = 2 * len(nodes)
    stiffness, mass = np.zeros((size, size)), np.zeros((size, size))
    for e, h in enumerate(np.diff(nodes)):
        k = np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                      [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]]) / h**3  # fmt: skip
        m = mass_per_length * h / 420 * np.array([
            [156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
            [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h],
        ])  # fmt: skip
        dofs = slice(2 * e, 2 * e + 4)
        stiffness[dofs, dofs] += k
        mass[dofs, dofs] += m
    supported = 2 * np.searchsorted(nodes, np.concatenate([[0.0], np.cumsum(spans)]) - 1e-9 * spans.sum())
    free = np.setdiff1d(np.arange(size), supported)
    squared, vectors = linalg.eigh(stiffness[np.ix_(free, free)], mass[np.ix_(free, free)],
                                   subset_by_index=[0, modes - 1])  # fmt: skip
    full = np.zeros((size, modes))
    full[free] = vectors
    nodal = full.T.reshape(modes, len(nodes), 2)
    peak = np.abs(nodal[:, :, 0]).max(axis=1)
    scale = np.sign(nodal[:, 0, 1]) / peak  # rising from the first support, as sin(nπx/L) does
    nodal = nodal * scale[:, None, None]
    masses = np.einsum("im,ij,jm->m", full * scale, mass, full * scale)
    return nodes, np.sqrt(squared), nodal, masses


# Shape functions are small classes, not closures, so that a bridge (and a result holding it)
# pickles: the dashboard's worker processes and Dask ship them between processes.
STATIC_BLOCK = 1 << 18  # mode-shape values a static response holds at once (a complex rotation of them: 4 MB)
SHARED_ROTATION = 1 << 20  # the largest rotation (values) a sine shape keeps for its slope: 16 MB


class _SineShapes:
    """φ_n = sin(k_n x) on [0, L] (or its slope k_n cos(k_n x)), zero off the span."""

    def __init__(self, span: float, wavenumbers: np.ndarray, slope: bool = False, shared: list | None = None):
        self.span, self.wavenumbers, self.slope = span, wavenumbers, slope
        self.key = ("sine", span, tuple(wavenumbers), slope)  # alike shapes are evaluated together
        # The rotation e^{i n k₁ x} the shapes and their slopes share: the one that asks second at the same
        # positions (a grid asks for both) takes it rather than rotating again.
        self._shared = [None] if shared is None else shared

    def derivative(self) -> _SineShapes:
        return _SineShapes(self.span, self.wavenumbers, slope=True, shared=self._shared)

    def __getstate__(self):
        return {**self.__dict__, "_shared": [None]}  # a rotation kept is this process's, not the pickle's

    def _rotation(self, x: np.ndarray, on_span: np.ndarray) -> np.ndarray:
        kept, self._shared[0] = self._shared[0], None
        if kept is not None and kept[0].shape == x.shape and np.array_equal(kept[0], x):
            return kept[1]
        first = self.wavenumbers[0] * np.where(on_span, x, 0.0)
        turn, values = np.exp(1j * first), np.empty((len(self.wavenumbers), *x.shape), dtype=complex)
        values[0] = turn
        for n in range(1, len(values)):
            np.multiply(values[n - 1], turn, out=values[n])
        if values.size <= SHARED_ROTATION:
            self._shared[0] = (x.copy(), values)
        return values

    def measures(self):
        """:attr:`ModalBridge.shape_measures`, exactly: peaks 1, wavenumbers k_n, zero at the supports."""
        ones = np.ones_like(self.wavenumbers)
        return ones, self.wavenumbers.astype(float), 0 * ones

    def __call__(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        on_span = (x >= 0) & (x <= self.span)
        if self.harmonic:  # e^{i n k₁ x} by rotation: one sine and one cosine per point, not one per mode
            values = self._rotation(x, on_span)
            sines, cosines = values.imag, values.real
        else:
            phase = np.multiply.outer(self.wavenumbers, x)
            sines, cosines = (np.sin(phase), None) if not self.slope else (None, np.cos(phase))
        if not self.slope:
            return np.where(on_span, sines, 0.0)
        factor = self.wavenumbers.reshape(-1, *[1] * np.ndim(x))
        return np.where(on_span, factor * cosines, 0.0)

    @functools.cached_property
    def harmonic(self) -> bool:
        """k_n = n k₁ (to rounding), as on one simply supported span."""
        steps = self.wavenumbers[0] * np.arange(1, len(self.wavenumbers) + 1)
        return bool(np.allclose(self.wavenumbers, steps, rtol=1e-13, atol=0))


class _SplineShapes:
    """Tabulated shapes through a cubic spline (or its derivative), zero outside the stations."""

    def __init__(self, spline, first: float, last: float):
        self.spline, self.first, self.last = spline, first, last

    def derivative(self) -> _SplineShapes:
        return _SplineShapes(self.spline.derivative(), self.first, self.last)

    def __call__(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        inside = (x >= self.first) & (x <= self.last)
        return np.where(inside, self.spline(np.clip(x, self.first, self.last)), 0.0)


class _HermiteShapes:
    """φ_n(x) (or dφ_n/dx) from nodal displacements and rotations, cubic on each element."""

    def __init__(self, nodes: np.ndarray, nodal: np.ndarray, slope: bool = False):
        self.nodes, self.nodal, self.slope = nodes, nodal, slope
        # alike shapes (the same beam in each case of a study) are evaluated together
        self.key = ("hermite", nodes.tobytes(), nodal.tobytes(), slope)

    def derivative(self) -> _HermiteShapes:
        return _HermiteShapes(self.nodes, self.nodal, slope=True)

    def __call__(self, x) -> np.ndarray:
        nodes, nodal = self.nodes, self.nodal
        lengths = np.diff(nodes)
        x = np.asarray(x, dtype=float)
        flat = x.ravel()
        element = np.clip(np.searchsorted(nodes, flat, side="right") - 1, 0, len(lengths) - 1)
        h = lengths[element]
        s = np.clip((flat - nodes[element]) / h, 0.0, 1.0)
        if self.slope:
            basis = np.stack([(-6 * s + 6 * s**2) / h, 1 - 4 * s + 3 * s**2, (6 * s - 6 * s**2) / h, -2 * s + 3 * s**2])
        else:
            basis = np.stack(
                [1 - 3 * s**2 + 2 * s**3, h * (s - 2 * s**2 + s**3), 3 * s**2 - 2 * s**3, h * (s**3 - s**2)]
            )
        left, right = nodal[:, element, :], nodal[:, element + 1, :]  # (modes, k, 2)
        values = (basis[0] * left[..., 0] + basis[1] * left[..., 1] + basis[2] * right[..., 0]
                  + basis[3] * right[..., 1])  # fmt: skip
        on_span = (flat >= nodes[0]) & (flat <= nodes[-1])
        return np.where(on_span, values, 0.0).reshape(nodal.shape[0], *x.shape)
