"""One vehicle crossing one bridge: the physical problem and its time grid."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Protocol

import numpy as np

from .bridge import ModalBridge
from .validation import check_number
from .vehicle import LumpedVehicle

# Samples per period of the fastest mode in the problem. With exactly
# integrated kernels and the sharpened hold, this keeps the discretization
# error below 1e-4 of max(y_st, peak |y|) (tests/test_refinement.py).
POINTS_PER_PERIOD = 8
# Samples per interval between profile stations: the road is piecewise linear, and its
# kinks fall between samples; the error falls as the square of the step (test_vehicles.py).
POINTS_PER_STATION = 2
MIN_SAMPLES = 200
MAX_SAMPLES = 2**21
MAX_APPROACH = 1000.0  # m


class Profile(Protocol):
    def height(self, x: np.ndarray) -> np.ndarray: ...
    def slope(self, x: np.ndarray) -> np.ndarray: ...
    @property
    def entry_step(self) -> float: ...
    @property
    def spacing(self) -> float: ...


@dataclass(frozen=True, eq=False)
class Crossing:
    """A vehicle crossing a bridge at constant speed.

    Time t = 0 is when the leading wheel reaches the bridge entry, x = 0.

    Attributes
    ----------
    bridge : ModalBridge
    vehicle : LumpedVehicle
    profile : Profile, the road surface height (m)
    speed : float, V (m/s), positive
    response_point : float, where deflection is measured (m); default the bridge's
        (midspan of the longest span)
    approach : float, m of road before the entry on which the vehicle starts, at rest;
        default the profile's own (a rough approach), else 0. Results start at t = 0.
    """

    bridge: ModalBridge
    vehicle: LumpedVehicle
    profile: Profile
    speed: float
    response_point: float | None = None
    approach: float | None = None

    def __post_init__(self):
        check_number("speed", self.speed, 0, low_open=True)
        if self.approach is None:
            object.__setattr__(self, "approach", float(getattr(self.profile, "approach", 0.0)))
        check_number("approach", self.approach, 0, MAX_APPROACH)
        if self.response_point is None:
            object.__setattr__(self, "response_point", self.bridge.response_point)
        check_number("response_point", self.response_point, 0, self.bridge.span)

    @property
    def crossing_time(self) -> float:
        """T_v = L / V (s): the time the leading wheel spends on the span."""
        return self.bridge.span / self.speed

    @property
    def duration(self) -> float:
        """Time from the leading wheel's entry to the last wheel's exit (s)."""
        return (self.bridge.span + self.vehicle.wheelbase) / self.speed

    def positions(self, t: np.ndarray) -> np.ndarray:
        """Wheel positions x_l(t) (m), shape (wheels, len(t))."""
        return self.speed * np.asarray(t)[None, :] - self.vehicle.axle_offsets[:, None]

    @cached_property
    def static_deflection(self) -> float:
        """y_st (m): the largest static deflection at the response point under the static loads.

        Uses the modal model itself, so the quasi-static response tends to exactly 1.
        """
        offsets = self.vehicle.axle_offsets
        span = self.bridge.span
        sweep = np.linspace(0, span + offsets.max(), 2001)
        lead = np.concatenate([sweep, self.response_point + offsets])
        positions = lead[None, :] - offsets[:, None]
        loads = np.broadcast_to(self.vehicle.static_loads[:, None], positions.shape)
        largest = float(np.max(np.abs(self.bridge.static_response(self.response_point, positions, loads))))
        if not largest > 0:
            raise ValueError(
                f"the static deflection at the response point x = {self.response_point:g} m is zero "
                "(is it over a support?); choose another response point"
            )
        return largest

    def fastest_frequency(self) -> float:
        """The highest natural frequency of bridge or vehicle (rad/s)."""
        return max(self.bridge.frequencies.max(), self.vehicle.natural_frequencies().max())

    def default_time_step(self) -> float:
        """A step that resolves the fastest mode with POINTS_PER_PERIOD samples, and every profile station."""
        modal = 2 * np.pi / (self.fastest_frequency() * POINTS_PER_PERIOD)
        return min(modal, getattr(self.profile, "spacing", np.inf) / (POINTS_PER_STATION * self.speed))

    def sample_count(self, time_step: float | None = None) -> int:
        """Samples on the grid no coarser than ``time_step`` (s; default from the fastest mode)."""
        if time_step is None:
            time_step = self.default_time_step()
        check_number("time_step", time_step, 0, low_open=True)
        # Allow for rounding, so that the same non-dimensional case gets the same grid on any bridge.
        intervals = max(int(np.ceil(self.duration / time_step * (1 - 1e-12))), MIN_SAMPLES)
        if intervals + 1 > MAX_SAMPLES:
            raise ValueError(
                f"the crossing needs {intervals + 1} time samples (duration {self.duration:.3g} s, "
                f"step {time_step:.3g} s); at most {MAX_SAMPLES} are allowed: raise the speed "
                "or use fewer modes"
            )
        return intervals + 1

    def approach_samples(self, time_step: float | None = None) -> int:
        """Samples on the approach, before the entry, at the grid's step."""
        step = self.duration / (self.sample_count(time_step) - 1)
        return int(np.ceil(self.approach / self.speed / step - 1e-9))

    def grid(self, time_step: float | None = None) -> Grid:
        """Sample the crossing on a uniform grid no coarser than ``time_step`` (s).

        The grid runs from the start of the approach; one sample falls on t = 0, the entry.
        """
        t = np.linspace(0.0, self.duration, self.sample_count(time_step))
        lead = self.approach_samples(time_step)
        if lead + len(t) > MAX_SAMPLES:
            raise ValueError(
                f"the approach of {self.approach:g} m adds {lead} samples; at most {MAX_SAMPLES} are allowed in all: "
                "shorten the approach"
            )
        if lead:
            t = np.concatenate([-(t[1] - t[0]) * np.arange(lead, 0, -1), t])
        return Grid(self, t, entry=lead)


class Grid:
    """A crossing sampled at times ``t``, with everything both solvers share."""

    def __init__(self, crossing: Crossing, t: np.ndarray, entry: int = 0):
        self.crossing = crossing
        self.t = t
        self.entry = entry  # index of t = 0: the samples before it are the approach
        self.dt = t[1] - t[0]
        bridge, vehicle, speed = crossing.bridge, crossing.vehicle, crossing.speed
        self.positions = crossing.positions(t)
        self.shapes = bridge.shape(self.positions)  # (modes, wheels, n)
        self.shape_rates = speed * bridge.slope(self.positions)  # d/dt φ_n(x_l(t))
        self.point_shape = bridge.shape(np.array([crossing.response_point]))[:, 0]
        self.elevation = crossing.profile.height(self.positions)
        self.elevation_rate = speed * crossing.profile.slope(self.positions)
        self.road_loads = vehicle.load_model(self.dt, len(t))
        self._modal_filter = bridge.modal_filter(self.dt, len(t))
        self.initial_loads = self._initial_loads()

    def _initial_loads(self) -> np.ndarray:
        """P⁽⁰⁾: the loads on the undeflected road.

        A step at entry reaches each wheel at its own time, generally between samples;
        it is taken out of the sampled elevation and its response added exactly.
        """
        rise = self.crossing.profile.entry_step
        if not rise:
            return self.road_loads(self.elevation, self.elevation_rate)
        entered = self.positions >= 0  # the profile's own convention: the step holds from x = 0
        times = self.crossing.vehicle.axle_offsets / self.crossing.speed
        continuous = self.elevation - rise * entered
        rises = np.full(self.crossing.vehicle.wheels, rise)
        return self.road_loads(continuous, self.elevation_rate) + self.road_loads.steps(self.t, rises, times)

    def bridge_response(self, loads: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Deflection under the wheels, its rate, and at the response point, for ``loads`` (N).

        Returns arrays of shape (wheels, n), (wheels, n) and (n,), in m and m/s.
        """
        modes = self.crossing.bridge.modes
        forces = np.einsum("nwk,wk->nk", self.shapes, loads) / self.crossing.bridge.modal_masses[:, None]
        states = self._modal_filter(forces)
        q, q_rate = states[:modes], states[modes:]
        under = np.einsum("nwk,nk->wk", self.shapes, q)
        under_rate = np.einsum("nwk,nk->wk", self.shape_rates, q) + np.einsum("nwk,nk->wk", self.shapes, q_rate)
        return under, under_rate, self.point_shape @ q

    def loads_on(self, deflection: np.ndarray, deflection_rate: np.ndarray) -> np.ndarray:
        """Wheel loads (N) when the surface under each tyre is lowered by ``deflection`` (m).

        The vehicle is linear: these are the initial loads P⁽⁰⁾ (on the undeflected
        road) less the response to the deflection alone.
        """
        return self.initial_loads - self.road_loads.dynamic(deflection, deflection_rate)
