"""Crossings sampled in time: the :class:`Grid` that every solver route shares.

A grid holds a batch of crossings of the same shapes on uniform time samples, with everything the routes
read: the wheels' positions (from each crossing's :mod:`vbi.trajectory`), the mode shapes under them, the
road under them, the initial wheel loads, the modes' recursion weights and the road's steps as impulses.
Every array has the case axis first: a single crossing is a batch of one.

The mode shapes under a wheel are zero while it is off the deck, and in a long run (a stream's event: many
wheels over many samples) each wheel is on the deck for a few of them. So each wheel's shapes are kept over its
*band*, the samples from its first on the deck to its last (:attr:`Grid.band_start`), and the compiled kernels
read the bands and skip the zeros around them: the same sums, in the same order, in memory that grows with the
wheels and not with the wheels times the run's samples.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from .batch import stack
from .bridge import modal_free, modal_recursion, mode_poles
from .kernels import filters
from .profile import exit_step
from .trajectory import motion, static_sweep
from .vehicle import RoadLoads


def _point_shape(crossing) -> np.ndarray:
    """φ_n at the crossing's response point; kept with a vehicle's static sweep for alike bridges (traffic's
    y_st is not swept: its sweep would only be kept)."""
    if getattr(crossing.bridge.shape, "key", None) is None or crossing.traffic is not None:
        return crossing.bridge.shape(np.array([crossing.response_point]))[:, 0]
    return static_sweep(crossing.bridge, crossing.vehicle.axle_offsets, crossing.response_point)[1]


def _per_case(functions, x: np.ndarray) -> np.ndarray:
    """``functions[b](x[b])`` stacked over the cases b, with the mode axis second. Cases whose functions are
    alike (the same ``key``: one bridge through a sweep) are evaluated in one call, at their distinct
    positions only (the realisations of a Monte Carlo study share theirs)."""
    if len(functions) == 1:  # a single solve
        return np.moveaxis(functions[0](x), 0, 1)
    alike: dict = {}
    for case, function in enumerate(functions):
        alike.setdefault(getattr(function, "key", id(function)), []).append(case)
    values = None
    for members in alike.values():
        rows = x[members].reshape(len(members), -1)
        first, inverse = _distinct_rows(rows)
        if len(members) == len(functions) and len(first) == len(members):  # one bridge, every case its own positions
            return np.ascontiguousarray(np.moveaxis(functions[0](x), 0, 1))
        part = np.moveaxis(functions[members[0]](rows[first].reshape(-1, *x.shape[1:])), 0, 1)
        if values is None:
            values = np.empty((len(functions), *part.shape[1:]))
        values[members] = part[inverse]
    return values


def _under_wheels(shapes, shape_rates, start, q, q_rate) -> tuple[np.ndarray, np.ndarray]:
    """Σ_m φ_m q_m under each wheel and its rate (W, n), from one case's banded shapes (M, W, width) and their
    rates, the bands starting at ``start`` (W,), and modal coordinates and rates (M, n)."""
    wheels, width, n = shapes.shape[1], shapes.shape[2], q.shape[1]
    under, under_rate = np.zeros((wheels, n)), np.zeros((wheels, n))
    for w, first in enumerate(start):
        band = slice(first, min(first + width, n))
        phi, rate = shapes[:, w, : band.stop - first], shape_rates[:, w, : band.stop - first]
        under[w, band] = np.einsum("mk,mk->k", phi, q[:, band])
        under_rate[w, band] = np.einsum("mk,mk->k", rate, q[:, band]) + np.einsum("mk,mk->k", phi, q_rate[:, band])
    return under, under_rate


BANDED = 1 << 14  # wheel-samples beyond which each wheel's shapes are kept over its own band only: a day's events
# of two lorries or more, and its slow five-axle lorries. Below it the whole grid's sample-by-sample loop is faster: at
# 1 << 12 a day of FLM4 takes half as long again; at 1 << 16 it takes 3 % less time and peaks 8 MB higher.


def _banded_shapes(crossings, positions: np.ndarray, rates: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The mode shapes under the wheels and their rates of change, each wheel's over its *band*: the samples
    from the first at which any of its shapes or rates is not zero to the last (B, M, W, width), and where each
    band starts (B, W). Off its band a wheel is off the bridge and its shapes are zero. A small grid is its own
    band (every band starts at 0 and is n wide); a long one (a stream's event: many wheels over many samples,
    each on the deck for a few of them) is worked out a few wheels at a time and holds only the bands."""
    shapes, slopes = [c.wheel_shapes[0] for c in crossings], [c.wheel_shapes[1] for c in crossings]
    cases, wheels, n = positions.shape
    if wheels * n <= BANDED:
        rate = _per_case(slopes, positions)
        rate *= rates[:, None]
        return _per_case(shapes, positions), rate, np.zeros((cases, wheels), dtype=np.int64)
    per, parts = max(1, BANDED // 4 // (cases * n)), []  # a few wheels at a time: their temporaries stay small
    start = np.zeros((cases, wheels), dtype=np.int64)
    for low in range(0, wheels, per):
        part = slice(low, low + per)
        value, rate = _per_case(shapes, positions[:, part]), _per_case(slopes, positions[:, part])
        rate *= rates[:, None, part] if rates.shape[1] > 1 else rates[:, None]  # (B, 1, 1) at constant speeds
        moving = np.any(value != 0, axis=1) | np.any(rate != 0, axis=1)  # (B, w, n)
        on_deck = moving.any(axis=2)
        first = np.where(on_deck, np.argmax(moving, axis=2), 0)
        last = np.where(on_deck, n - np.argmax(moving[..., ::-1], axis=2), 0)  # one past the last
        width = int(np.max(last - first))
        take = first[..., None] + np.arange(width)
        beyond = (take >= last[..., None])[:, None]  # (B, 1, w, width): past a band narrower than the widest
        take = np.minimum(take, n - 1)[:, None]
        value, rate = np.take_along_axis(value, take, axis=3), np.take_along_axis(rate, take, axis=3)
        value[np.broadcast_to(beyond, value.shape)], rate[np.broadcast_to(beyond, rate.shape)] = 0.0, 0.0
        parts.append((part, value, rate))
        start[:, part] = first
    width = max(part[1].shape[3] for part in parts)
    modes = parts[0][1].shape[1]
    under, under_rate = np.zeros((cases, modes, wheels, width)), np.zeros((cases, modes, wheels, width))
    for part, value, rate in parts:
        under[:, :, part, : value.shape[3]], under_rate[:, :, part, : rate.shape[3]] = value, rate
    return under, under_rate, start


def _distinct_rows(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the first of each distinct row of ``rows``, and where each row's is among them: by a random
    projection of each row, confirmed exactly (by the rows' bytes, should two distinct rows project alike)."""
    if len(rows) == 1:
        return np.zeros(1, dtype=np.intp), np.zeros(1, dtype=np.intp)
    projection = rows @ np.random.default_rng(0).standard_normal(rows.shape[1])
    _, first, inverse = np.unique(projection, return_index=True, return_inverse=True)
    if len(first) == len(rows) or np.array_equal(rows[first][inverse], rows):  # equal rows project alike
        return first, inverse
    seen: dict[bytes, int] = {}
    inverse = np.array([seen.setdefault(row.tobytes(), len(seen)) for row in rows])
    return np.unique(inverse, return_index=True)[1], inverse


def _per_profile(profiles, x: np.ndarray, name: str) -> np.ndarray:
    """Each case's profile's ``name`` ("height" or "slope") at its positions ``x[b]``; equal profiles (every
    case of a study on a level road or one step) in one call."""
    alike: dict = {}
    for case, profile in enumerate(profiles):
        try:
            alike.setdefault(profile, []).append(case)
        except TypeError:  # unhashable: alike only to itself
            alike.setdefault(id(profile), []).append(case)
    if len(alike) == 1:
        return np.asarray(getattr(profiles[0], name)(x), dtype=float)
    values = np.empty(x.shape)
    for members in alike.values():
        values[members] = getattr(profiles[members[0]], name)(x[members])
    return values


def _vibrating(frequencies: np.ndarray, q: np.ndarray, q_rate: np.ndarray) -> np.ndarray:
    """The modes whose free vibration from (q, q̇) can change a double of any response: each mode's amplitude
    |q| + |q̇|/ω, weighted by (ω/ω₁)² (an acceleration's weight; a slope's grows slower), against the largest
    such; a mode 1e-20 below it adds nothing a double can hold (a stream's fast modes, died away in the gap)."""
    weight = np.maximum(1.0, (frequencies / frequencies.min()) ** 2)
    size = (np.abs(q) + np.abs(q_rate) / frequencies) * weight
    return size > 1e-20 * size.max() if size.max() > 0 else np.zeros(len(q), dtype=bool)


class Grid:
    """Crossings sampled on grids of the same length, with everything both solvers share.

    Every array has the case axis first: a single crossing is a batch of one.
    """

    def __init__(self, crossings, t: np.ndarray, entry: int = 0):
        self.crossings = tuple(crossings)
        self.t = t  # (B, n)
        self.entry = entry  # index of t = 0: the samples before it are the approach
        self.dt = t[:, 1] - t[:, 0]
        bridges = [c.bridge for c in self.crossings]
        self.positions, rates = motion([c.trajectory for c in self.crossings], t)  # (B, W, n)
        # each wheel's mode shapes and their rates over its band of samples (B, M, W, width), from band_start
        self.shapes, self.shape_rates, self.band_start = _banded_shapes(self.crossings, self.positions, rates)
        points = {(id(c.bridge), c.response_point): c for c in self.crossings}
        at = {key: _point_shape(c) for key, c in points.items()}
        self.point_shape = stack([at[id(c.bridge), c.response_point] for c in self.crossings])
        self.modal_masses = stack([b.modal_masses for b in bridges])
        frequencies, damping = stack([b.frequencies for b in bridges]), stack([b.damping for b in bridges])
        # the modes' recursion (vbi.kernels.filters): the bridge's part of every pass
        self.bridge_recursion = modal_recursion(frequencies, damping, self.dt, self.modal_masses)
        profiles = [c.profile for c in self.crossings]
        self.elevation = _per_profile(profiles, self.positions, "height")
        self.elevation_rate = rates * _per_profile(profiles, self.positions, "slope")
        self.free_states = None
        if any(c.initial_state is not None for c in self.crossings):
            self._start_vibrating()
        self.road_loads = RoadLoads([c.vehicle for c in self.crossings], self.dt)
        self.initial_loads = self._initial_loads()
        self.impulse_states = self._impulse_states()

    def _start_vibrating(self) -> None:
        """A run that starts on a vibrating bridge: the bridge is linear, so its motion is the response to the
        loads from rest plus the free vibration of its initial state (closed form, no stepping). The vehicles
        meet the free vibration as a known lowering of the road under each tyre; the solvers then work from rest
        and the free part is added to every response (:attr:`free_states`, (q, q̇) each (B, modes, n))."""
        shape = (len(self.crossings), self.shapes.shape[1], self.t.shape[1])
        q, q_rate = np.zeros(shape), np.zeros(shape)
        under, under_rate = np.zeros(self.positions.shape), np.zeros(self.positions.shape)
        for b, crossing in enumerate(self.crossings):
            if crossing.initial_state is None:
                continue
            bridge, (start, start_rate) = crossing.bridge, crossing.initial_state
            on = _vibrating(bridge.frequencies, start, start_rate)
            q[b, on], q_rate[b, on] = modal_free(bridge.frequencies[on], bridge.damping[on], start[on],
                                                 start_rate[on], self.t[b])  # fmt: skip
            band = (self.shapes[b, on], self.shape_rates[b, on], self.band_start[b])
            under[b], under_rate[b] = _under_wheels(*band, q[b, on], q_rate[b, on])
        self.elevation = self.elevation - under
        self.elevation_rate = self.elevation_rate - under_rate
        self.free_states = (q, q_rate)
        self.free_under = under

    @classmethod
    def of(cls, crossings, time_step: float | None = None) -> Grid:
        """The grid of crossings that share :meth:`Crossing.batch_key`."""
        keys = {c.batch_key(time_step) for c in crossings}
        if len(keys) != 1:
            raise ValueError(f"a batch needs crossings of the same shapes; got {len(keys)} kinds")
        entry = crossings[0].approach_samples(time_step)
        if entry:  # each approach is checked against the samples allowed as its times are made
            t = stack([c.times(time_step) for c in crossings])
        else:  # Crossing.times of each, at once
            durations = np.array([c.duration for c in crossings])
            t = durations[:, None] * np.linspace(0.0, 1.0, crossings[0].sample_count(time_step))
        return cls(crossings, t, entry=entry)

    @property
    def crossing(self):
        """The crossing of a batch of one."""
        if len(self.crossings) != 1:
            raise ValueError(f"the grid holds {len(self.crossings)} crossings, not one")
        return self.crossings[0]

    def __len__(self) -> int:
        return len(self.crossings)

    def take(self, members: np.ndarray) -> Grid:
        """The same grid restricted to the cases ``members`` (indices); itself when that is all of them."""
        if len(members) == len(self) and np.array_equal(members, np.arange(len(self))):
            return self
        taken = object.__new__(Grid)
        taken.__dict__.update(self.__dict__)
        taken.crossings = tuple(self.crossings[i] for i in members)
        for name in ("t", "dt", "positions", "shapes", "shape_rates", "band_start", "point_shape", "modal_masses",
                     "elevation", "elevation_rate", "initial_loads"):  # fmt: skip
            setattr(taken, name, getattr(self, name)[members])
        if self.impulse_states is not None:
            taken.impulse_states = tuple(part[members] for part in self.impulse_states)
        if self.free_states is not None:
            taken.free_states = tuple(part[members] for part in self.free_states)
            taken.free_under = self.free_under[members]
        taken.road_loads = self.road_loads.take(members)
        taken.bridge_recursion = tuple(part[members] for part in self.bridge_recursion)
        return taken

    def _initial_loads(self) -> np.ndarray:
        """P⁽⁰⁾: the loads on the undeflected road, with any braking's load transfer (vbi.traffic).

        A step at entry reaches each wheel at its own time, generally between samples;
        it is taken out of the sampled elevation and its response added exactly.
        """
        loads = self._road_initial_loads()
        for b, crossing in enumerate(self.crossings):
            if crossing.traffic is not None and crossing.traffic.transfers_load:
                loads[b] += crossing.traffic.transfer_loads(self.t[b])
        return loads

    def steps(self, case: int) -> tuple[np.ndarray, list[tuple[float, int, float]]]:
        """Case ``case``'s road as a continuous elevation (W, n) and its sudden steps (time, wheel, rise): the
        entry step and the exit joint, met by each wheel at its own time, generally between samples."""
        positions = self.positions[case]
        continuous = self.elevation[case].copy()
        for rise, where in self._step_places(case):
            continuous -= rise * (positions >= where)
        return continuous, [event[:3] for event in self.step_events(case)]

    def _step_places(self, case: int) -> list[tuple[float, float]]:
        """Case ``case``'s sudden steps as (rise m, where m): the entry step and the exit joint, if any."""
        crossing = self.crossings[case]
        joint, at = exit_step(crossing.profile)
        return [(rise, where) for rise, where in ((crossing.profile.entry_step, 0.0), (joint, at)) if rise]

    def step_events(self, case: int) -> list[tuple[float, int, float, float]]:
        """Each wheel's meeting with case ``case``'s steps, in time order: (time, wheel, rise, where)."""
        crossing = self.crossings[case]
        events = []
        for rise, where in self._step_places(case):
            times = crossing.entry_times() if where == 0.0 else crossing.exit_times()
            events += [(float(time), wheel, float(rise), where) for wheel, time in enumerate(times)
                       if np.isfinite(time)]  # fmt: skip
        return sorted(events)

    def step_impulses(self, case: int, applied=None) -> list[tuple[float, np.ndarray]]:
        """The modal velocity jumps (time, Δq̇ (modes,)) that case ``case``'s steps give the bridge: each
        tyre damper's impulse c_t·rise, at the step, in every mode that moves there. Zero over rigid
        supports (the modes vanish there); over an elastic bearing the bridge feels it. ``applied`` (one
        flag per step of :meth:`steps`) keeps those the vehicle received (a tyre in the air receives none)."""
        crossing = self.crossings[case]
        bridge, damping = crossing.bridge, crossing.vehicle.tyre_damping
        jumps = []
        for i, (time, wheel, rise, where) in enumerate(self.step_events(case)):
            jump = damping[wheel] * rise * crossing.wheel_shapes[0](np.array([where]))[:, 0] / bridge.modal_masses
            if np.any(jump != 0) and time <= self.t[case, -1] and (applied is None or applied[i]):
                jumps.append((time, jump))
        return jumps

    def _impulse_states(self, applied=None):
        """The bridge's modal response (q, q̇), each (B, modes, n), to its steps' impulses (:meth:`step_impulses`;
        ``applied``: None, or a flag sequence or None per case), exactly at the samples; None when no step is
        over a support that moves."""
        applied = applied if applied is not None else [None] * len(self)
        every = [self.step_impulses(b, applied[b]) for b in range(len(self))]
        if not any(every):
            return None
        q = np.zeros(self.shapes.shape[:2] + self.t.shape[1:])
        q_rate = np.zeros_like(q)
        for b, (crossing, jumps) in enumerate(zip(self.crossings, every, strict=True)):
            first, second = mode_poles(crossing.bridge.frequencies, crossing.bridge.damping)
            gap = (first - second)[:, None]
            for time, jump in jumps:
                since = self.t[b] - time
                after = since >= 0
                grow = [np.where(after, np.exp(pole[:, None] * np.maximum(since, 0)), 0) for pole in (first, second)]
                q[b] += jump[:, None] * np.real((grow[0] - grow[1]) / gap)
                q_rate[b] += jump[:, None] * np.real((first[:, None] * grow[0] - second[:, None] * grow[1]) / gap)
        return q, q_rate

    def with_impulses_applied(self, applied) -> Grid:
        """The same grid with only the step impulses ``applied`` (None, or one flag per step, for each case)."""
        if self.impulse_states is None or all(flags is None or np.all(flags) for flags in applied):
            return self  # every impulse: the grid as it is
        changed = object.__new__(Grid)
        changed.__dict__.update(self.__dict__)
        changed.impulse_states = self._impulse_states(applied)
        return changed

    def _road_initial_loads(self) -> np.ndarray:
        rise = np.array([c.profile.entry_step for c in self.crossings], dtype=float)
        joints = np.array([exit_step(c.profile) for c in self.crossings], dtype=float)  # (B, 2): height, where
        if not rise.any() and not joints[:, 0].any():
            return self.road_loads(self.elevation, self.elevation_rate)
        entered = self.positions >= 0  # the profile's own convention: the step holds from x = 0
        times = stack([c.entry_times() for c in self.crossings])  # (B, W)
        continuous = self.elevation - rise[:, None, None] * entered
        loads = 0.0
        if rise.any():
            loads = self.road_loads.steps(self.t, np.broadcast_to(rise[:, None], times.shape), times)
        if joints[:, 0].any():  # the exit joint, the same way, where each wheel reaches it
            at = np.where(joints[:, 0] != 0, joints[:, 1], 0.0)
            continuous = continuous - joints[:, 0, None, None] * (self.positions >= at[:, None, None])
            exits = stack([c.exit_times() for c in self.crossings])
            loads = loads + self.road_loads.steps(self.t, np.broadcast_to(joints[:, :1], times.shape), exits)
        return self.road_loads(continuous, self.elevation_rate) + loads

    def modal_states(self, loads: np.ndarray, impulses: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Modal forces g_n (N/kg), coordinates q_n and their rates (each (B, modes, n)) under ``loads``;
        with ``impulses``, the vehicle's loads: the steps' impulses too, which the sampled loads leave out."""
        g, q, q_rate = filters.modal_states(np.ascontiguousarray(loads, dtype=float), self.shapes, self.band_start,
                                             *self.bridge_recursion)  # fmt: skip
        if impulses and self.impulse_states is not None:
            q, q_rate = q + self.impulse_states[0], q_rate + self.impulse_states[1]
        return g, q, q_rate

    def at_point(self, q: np.ndarray) -> np.ndarray:
        """Deflection (B, n) at the response point from modal coordinates ``q`` (B, modes, n)."""
        return np.einsum("bm,bmk->bk", self.point_shape, q)

    def bridge_response(self, loads: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Deflection under the wheels, its rate, and at the response point, for the vehicles' ``loads``
        (B, W, n) in N, the steps' impulses included (:meth:`modal_states`).

        Returns arrays of shape (B, W, n), (B, W, n) and (B, n), in m and m/s.
        """
        under, rate, point = filters.bridge_responses(np.ascontiguousarray(loads, dtype=float), self.shapes,
                                                       self.shape_rates, self.band_start, self.point_shape,
                                                       *self.bridge_recursion)  # fmt: skip
        if self.impulse_states is None:
            return under, rate, point
        more = self.wheel_response(*self.impulse_states)
        return under + more[0], rate + more[1], point + more[2]

    def wheel_response(self, q: np.ndarray, q_rate: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`bridge_response` from the modal coordinates and their rates (B, modes, n)."""
        if self.shapes.shape[3] == self.t.shape[1] and not self.band_start.any():  # every band the whole grid
            under = np.einsum("bmwk,bmk->bwk", self.shapes, q)
            under_rate = (np.einsum("bmwk,bmk->bwk", self.shape_rates, q)
                          + np.einsum("bmwk,bmk->bwk", self.shapes, q_rate))  # fmt: skip
        else:
            under, under_rate = np.zeros(self.positions.shape), np.zeros(self.positions.shape)
            for b in range(len(self)):
                under[b], under_rate[b] = _under_wheels(self.shapes[b], self.shape_rates[b], self.band_start[b], q[b],
                                                        q_rate[b])  # fmt: skip
        return under, under_rate, self.at_point(q)

    def dense_shapes(self, case: int) -> np.ndarray:
        """Case ``case``'s mode shapes under the wheels at every sample (M, W, n), its bands laid out."""
        modes, wheels, width = self.shapes.shape[1:]
        dense = np.zeros((modes, wheels, self.t.shape[1]))
        for w, first in enumerate(self.band_start[case]):
            part = dense[:, w, first : first + width]
            part[:] = self.shapes[case, :, w, : part.shape[1]]
        return dense

    def loads_on(self, deflection: np.ndarray, deflection_rate: np.ndarray) -> np.ndarray:
        """Wheel loads (N) when the surface under each tyre is lowered by ``deflection`` (m).

        The vehicle is linear: these are the initial loads P⁽⁰⁾ (on the undeflected
        road) less the response to the deflection alone.
        """
        return self.initial_loads - self.road_loads.dynamic(deflection, deflection_rate)


class VehicleResponse(Protocol):
    """The vehicle pass of the coupling (the seam a new vehicle model fills): the wheel loads on the undeflected
    road, the loads when the road under each tyre is lowered by a deflection, and the bridge's response to
    loads (with the road's step impulses as this vehicle meets them)."""

    linear: bool
    initial_loads: np.ndarray  # (B, W, n)

    def loads_on(self, deflection: np.ndarray, rate: np.ndarray) -> np.ndarray: ...  # (B, W, n)
    def response(self, loads: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...
    def take(self, members: np.ndarray) -> VehicleResponse: ...  # the cases ``members`` only


class LinearVehicles:
    """Every case's linear vehicle on its grid: loads by superposition (:meth:`Grid.loads_on`)."""

    linear = True

    def __init__(self, grid: Grid):
        self.grid = grid
        self.initial_loads = grid.initial_loads

    def loads_on(self, deflection: np.ndarray, rate: np.ndarray) -> np.ndarray:
        return self.grid.loads_on(deflection, rate)

    def response(self, loads: np.ndarray):
        return self.grid.bridge_response(loads)

    def take(self, members: np.ndarray) -> LinearVehicles:
        return LinearVehicles(self.grid.take(members))
