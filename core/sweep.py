"""Parametric studies: many cases at once.

A sweep is the cartesian product of values of the six non-dimensional
parameters (α, γ, κ, ζ_v, ζ_b, h_s). Cases that need the same number of time
samples are solved together, every array carrying a leading case axis: one
FFT, one kernel and one averaging step serve the whole batch. The arithmetic
is that of :func:`core.simulate` with the paper's iteration, case for case,
so a batched result equals the single-case result (tests hold them to 1e-6).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from dataclasses import dataclass

import numpy as np
from scipy import fft as sp_fft

from .case import Case
from .convolution import _sharpen, exponential_kernels
from .guideline import THRESHOLD, guideline
from .parameters import NONDIMENSIONAL, PARAMETERS
from .results import error_measures
from .simulate import DEFAULT_MAX_ITERATIONS, DEFAULT_TOL, simulate
from .validation import check_integer, check_number

COLUMNS = (*NONDIMENSIONAL, "std_error", "max_error", "converged", "iterations")
BATCH = 96  # cases per batch: large enough to amortise numpy's call overhead, small enough for the cache
MAX_CASES = 100_000  # a study's size, checked before anything is allocated
_DIVERGED = 1e8


def parse_values(name: str, text: str) -> np.ndarray:
    """Values of one parameter from ``0.1``, ``0.05,0.1,0.2`` or ``START:STOP:COUNT`` (inclusive)."""
    text = str(text).strip()
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ValueError(f"{name} = {text!r} is not a range; expected START:STOP:COUNT, e.g. 0.25:2.0:71")
        start, stop = (_float(name, part, text) for part in parts[:2])
        try:
            count = int(parts[2])
        except ValueError:
            raise ValueError(f"{name} = {text!r}: COUNT {parts[2]!r} is not an integer") from None
        if not 1 <= count <= MAX_CASES:
            raise ValueError(f"{name} = {text!r}: COUNT must be from 1 to {MAX_CASES:,}; got {count:,}")
        if stop < start:
            raise ValueError(f"{name} = {text!r}: STOP ({stop:g}) is less than START ({start:g})")
        if count == 1 and stop != start:
            raise ValueError(f"{name} = {text!r}: a range of one value needs START = STOP")
        return np.linspace(start, stop, count)
    if text.count(",") >= MAX_CASES:
        raise ValueError(f"{name} lists more than {MAX_CASES:,} values")
    values = [_float(name, part, text) for part in text.split(",")]
    if not values:
        raise ValueError(f"{name} is empty; give a value, a comma list or START:STOP:COUNT")
    return np.array(values)


def _float(name: str, part: str, text: str) -> float:
    try:
        value = float(part)
    except ValueError:
        raise ValueError(f"{name} = {text!r}: {part.strip()!r} is not a number") from None
    if not math.isfinite(value):
        raise ValueError(f"{name} = {text!r}: {part.strip()!r} is not finite")
    return value


@dataclass(frozen=True, eq=False)
class SweepTable:
    """One row per case, in the order of the grid.

    Attributes
    ----------
    columns : dict of ndarray
        ``alpha``, ``gamma``, ``kappa``, ``zeta_v``, ``zeta_b``, ``bump``, ``std_error``
        and ``max_error`` (fractions), ``converged`` (bool) and ``iterations``.
    complete : bool
        False when the sweep was cancelled: the table then holds the cases done so far.
    total : int
        Cases in the requested grid.
    """

    columns: dict[str, np.ndarray]
    complete: bool
    total: int

    def __len__(self) -> int:
        return len(self.columns["alpha"])

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def to_csv(self, stream) -> None:
        """Write the table as CSV, with the contract column names as header."""
        seeded = "seed" in self.columns  # a Monte Carlo study: the realisation's seed last
        names = (*COLUMNS, "seed") if seeded else COLUMNS
        stream.write(",".join(names) + "\n")
        for row in zip(*(self.columns[name] for name in names), strict=True):
            values = [f"{value:.10g}" for value in row[:8]] + [str(bool(row[8])).lower(), str(int(row[9]))]
            stream.write(",".join(values + ([str(int(row[10]))] if seeded else [])) + "\n")


SWEEPABLE = (*NONDIMENSIONAL, "seed")
TASK_WORK = 400_000  # samples × (modes + wheels²) per task: about 0.2–1 s of solving


@dataclass(frozen=True, eq=False)
class StudyGrid:
    """The cartesian product of some parameters' values over a base case, in row order (the last
    parameter varying fastest). Cases are built on demand, a chunk at a time, never all at once.

    Attributes
    ----------
    base : Case, the fixed values
    names : tuple of str, the swept parameters, in :data:`SWEEPABLE` order
    axes : tuple of ndarray, each parameter's values
    """

    base: Case
    names: tuple[str, ...]
    axes: tuple[np.ndarray, ...]

    @classmethod
    def of(cls, base: Case, values: dict[str, Iterable[float]]) -> StudyGrid:
        """Check the names, the size (at most MAX_CASES) and every value's range, before building any case."""
        unknown = set(values) - set(SWEEPABLE)
        if unknown:
            listed = ", ".join(sorted(unknown))
            raise ValueError(f"unknown sweep parameter(s) {listed}; expected {', '.join(SWEEPABLE)}")
        names = tuple(name for name in SWEEPABLE if name in values)
        axes = []
        for name in names:
            raw = values[name]
            axis = np.atleast_1d(np.asarray(raw if hasattr(raw, "__len__") else list(raw)))
            if axis.ndim != 1 or len(axis) == 0:
                raise ValueError(f"{name} needs at least one value")
            if name == "seed":
                if not np.issubdtype(axis.dtype, np.integer):
                    raise ValueError(f"seed values must be integers; got {axis[:3]!r}")
                axis = axis.astype(np.int64)
            else:
                axis = axis.astype(float)
                if not np.all(np.isfinite(axis)):
                    raise ValueError(f"{name} has a value that is not finite: {axis[~np.isfinite(axis)][0]}")
            for extreme in (axis.min(), axis.max()):
                PARAMETERS[name].check(extreme.item())
            axes.append(axis)
        check_size(dict(zip(names, axes, strict=True)))
        return cls(base, names, tuple(axes))

    def __len__(self) -> int:
        return math.prod(len(axis) for axis in self.axes)

    def values(self, name: str, rows: np.ndarray) -> np.ndarray:
        """The value of parameter ``name`` in each of ``rows``."""
        if name not in self.names:
            return np.full(len(rows), getattr(self.base, name))
        index = self.names.index(name)
        shape = tuple(len(axis) for axis in self.axes)
        return self.axes[index][np.unravel_index(rows, shape)[index]]

    def cases(self, rows: np.ndarray) -> list[Case]:
        """The cases of ``rows``."""
        columns = [self.values(name, rows).tolist() for name in self.names]
        return [self.base.replace(**dict(zip(self.names, point, strict=True))) for point in zip(*columns, strict=True)]

    def task_size(self) -> int:
        """Cases per task when the study is split across processes: about TASK_WORK of solving each."""
        crossing = self.base.crossing()
        work = crossing.sample_count() * (crossing.bridge.modes + crossing.vehicle.wheels**2)
        return int(np.clip(TASK_WORK // max(work, 1), 1, 1024))


def grid_cases(base: Case, values: dict[str, Iterable[float]]) -> list[Case]:
    """The cartesian product of ``values`` (parameter → values) over ``base``, in row order.

    Besides the six parameters, ``seed`` may be swept: that is a Monte Carlo study.
    """
    grid = StudyGrid.of(base, values)
    return grid.cases(np.arange(len(grid)))


def check_size(values: dict[str, np.ndarray]) -> int:
    """The number of cases in the grid of ``values``, or ValueError when it exceeds MAX_CASES."""
    total = math.prod(len(axis) for axis in values.values())
    if total > MAX_CASES:
        sizes = " × ".join(f"{len(axis):,} {name}" for name, axis in values.items() if len(axis) > 1)
        raise ValueError(f"the study has {total:,} cases ({sizes}); at most {MAX_CASES:,} are allowed")
    return total


OUTPUTS = ("std_error", "max_error", "converged", "iterations")


def sweep(
    values: dict[str, Iterable[float]],
    base: Case | None = None,
    *,
    tol: float = DEFAULT_TOL,
    max_iterations: int = DEFAULT_MAX_ITERATIONS,
    progress: Callable[[int, int], None] | None = None,
    cancelled: Callable[[], bool] | None = None,
    executor: Executor | None = None,
    pending: int | None = None,
) -> SweepTable:
    """Solve every case of a grid with the paper's iteration, in batches.

    Parameters
    ----------
    values : dict
        Parameter name → values to sweep; parameters not named keep ``base``'s value.
    base : Case, optional; the fixed values (default: the paper's Fig. 4 case)
    tol, max_iterations : as for :func:`core.simulate`
    progress : callable(done, total), optional; called after each batch (or task)
    cancelled : callable() → bool, optional; checked before each batch (or task). When it
        returns true the sweep stops and the table holds the cases done, with
        ``complete`` false.
    executor : concurrent.futures.Executor, optional; runs the study as tasks of
        :meth:`StudyGrid.task_size` cases each (:func:`solve_rows`) in its workers, e.g. a
        process pool. The table is the same, row for row, as in-process.
    pending : int, optional; with an executor, at most this many tasks submitted and not yet
        done (default: all), so that a shared pool serves others between them.
    """
    base = Case() if base is None else base
    tol = check_number("tol", tol, 0, 1, low_open=True, high_open=True)
    max_iterations = check_integer("max_iterations", max_iterations, 1, 10_000)
    grid = StudyGrid.of(base, values)
    if executor is None:
        outputs, done = _solve_cases(grid.cases(np.arange(len(grid))), tol, max_iterations, progress, cancelled)
    else:
        outputs, done = _distribute(grid, executor, tol, max_iterations, progress, cancelled, pending)
    rows = np.flatnonzero(done)
    columns = {name: grid.values(name, rows).astype(float) for name in NONDIMENSIONAL}
    columns.update({name: outputs[name][rows] for name in ("std_error", "max_error")})
    columns["converged"] = outputs["converged"][rows]
    columns["iterations"] = outputs["iterations"][rows].astype(int)
    if "seed" in values:
        columns["seed"] = grid.values("seed", rows).astype(int)
    return SweepTable(columns, bool(done.all()), len(grid))


def solve_rows(grid: StudyGrid, rows: np.ndarray, tol: float, max_iterations: int) -> dict[str, np.ndarray]:
    """One task of a distributed study: the outputs of ``rows`` of ``grid``, in that order."""
    outputs, _ = _solve_cases(grid.cases(rows), tol, max_iterations, None, None)
    return outputs


def _distribute(grid, executor, tol, max_iterations, progress, cancelled, pending):
    """Submit the grid's rows as tasks, at most ``pending`` at a time, and gather their outputs in row order."""
    total = len(grid)
    outputs = _empty_outputs(total)
    done = np.zeros(total, dtype=bool)
    size = grid.task_size()
    tasks = [np.arange(start, min(start + size, total)) for start in range(0, total, size)]
    waiting: dict[Future, np.ndarray] = {}
    queue = iter(tasks)
    try:
        while True:
            while (pending is None or len(waiting) < pending) and not (cancelled is not None and cancelled()):
                rows = next(queue, None)
                if rows is None:
                    break
                waiting[executor.submit(solve_rows, grid, rows, tol, max_iterations)] = rows
            if not waiting:
                break
            finished, _ = wait(waiting, timeout=0.5, return_when=FIRST_COMPLETED)
            for future in finished:
                rows = waiting.pop(future)
                for name, column in future.result().items():
                    outputs[name][rows] = column
                done[rows] = True
            if finished and progress is not None:
                progress(int(done.sum()), total)
            if cancelled is not None and cancelled():
                break
    finally:
        for future in waiting:
            future.cancel()
    return outputs, done


def _empty_outputs(count: int) -> dict[str, np.ndarray]:
    outputs = {name: np.empty(count) for name in ("std_error", "max_error", "iterations")}
    outputs["converged"] = np.zeros(count, dtype=bool)
    return outputs


def _solve_cases(cases, tol, max_iterations, progress, cancelled):
    """Outputs for ``cases`` (and which were done), in batches of equal sample count where the batch applies."""
    samples = np.array([case.crossing().sample_count() for case in cases])
    order = np.argsort(samples, kind="stable")  # batches of equal sample count
    outputs = _empty_outputs(len(cases))
    done = np.zeros(len(cases), dtype=bool)
    for start in range(0, len(cases), BATCH):
        if cancelled is not None and cancelled():
            break
        chunk = order[start : start + BATCH]
        batchable = np.array([_batchable(cases[i]) for i in chunk], dtype=bool)
        for count in np.unique(samples[chunk[batchable]]):
            members = chunk[batchable & (samples[chunk] == count)]
            solved = _solve_batch([cases[i] for i in members], int(count), tol, max_iterations)
            for name, column in solved.items():
                outputs[name][members] = column
            done[members] = True
        for i in chunk[~batchable]:  # other vehicles and bridges: one at a time, between cancel checks
            if cancelled is not None and cancelled():
                break
            result = simulate(cases[i], tol=tol, max_iterations=max_iterations)
            outputs["std_error"][i], outputs["max_error"][i] = result.std_error, result.max_error
            outputs["converged"][i], outputs["iterations"][i] = result.converged, result.iterations
            done[i] = True
            if progress is not None:
                progress(int(done.sum()), len(cases))
        if progress is not None:
            progress(int(done.sum()), len(cases))
    return outputs, done


def _batchable(case: Case) -> bool:
    """The batch realises the paper's problem only: a sprung mass on one simply-supported span."""
    one_span = len(case.spans) == 1 and case.modes_table is None
    return case.vehicle == "sdof" and one_span and case.approach_length == 0  # the batch grids start at the entry


def interaction_map(
    x: str, x_values: Iterable[float], y: str, y_values: Iterable[float], base: Case | None = None, **options
) -> dict:
    """σ_ε over the plane of two parameters, with the paper's guideline on the same grid.

    Returns ``x``, ``y`` (the axes' values), ``std_error`` and ``max_error`` (shape
    (len(y), len(x))), ``guideline_negligible`` (bool, same shape), ``threshold``
    and ``complete``. Options are those of :func:`sweep`.
    """
    if x == y:
        raise ValueError(f"the map needs two different parameters; got {x!r} twice")
    base = Case() if base is None else base
    x_values, y_values = np.asarray(list(x_values), dtype=float), np.asarray(list(y_values), dtype=float)
    table = sweep({x: x_values, y: y_values}, base, **options)
    shape = (len(y_values), len(x_values))
    std, largest = np.full(shape, np.nan), np.full(shape, np.nan)
    for row in range(len(table)):
        i = int(np.flatnonzero(np.isclose(x_values, table[x][row]))[0])
        j = int(np.flatnonzero(np.isclose(y_values, table[y][row]))[0])
        std[j, i], largest[j, i] = table["std_error"][row], table["max_error"][row]
    fixed = {name: getattr(base, name) for name in NONDIMENSIONAL}
    negligible = np.array(
        [[guideline(**{**fixed, x: xv, y: yv}).negligible for xv in x_values] for yv in y_values], dtype=bool
    )
    return {"x": x_values, "y": y_values, "x_name": x, "y_name": y, "std_error": std, "max_error": largest,
            "guideline_negligible": negligible, "threshold": THRESHOLD, "complete": table.complete}  # fmt: skip


def _solve_batch(cases: list[Case], n: int, tol: float, max_iterations: int) -> dict[str, np.ndarray]:
    """The paper's iteration, as in core.coupling.iterate, for many cases at once."""
    batch = _Batch.of(cases, n)
    _, _, y_initial = batch.bridge_response(batch.initial_loads)
    deflection, rate, _ = batch.bridge_response(batch.initial_loads)
    iterations = np.zeros(len(cases), dtype=int)
    converged = np.zeros(len(cases), dtype=bool)
    active = np.arange(len(cases))
    for _ in range(max_iterations):
        if not len(active):
            break
        sub = batch.take(active)
        target, target_rate, _ = sub.bridge_response(sub.loads_on(deflection[active], rate[active]))
        step = target - deflection[active]
        deflection[active] += 0.5 * step
        rate[active] += 0.5 * (target_rate - rate[active])
        scale = np.max(np.abs(deflection[active]), axis=-1)
        residual = 0.5 * np.max(np.abs(step), axis=-1) / np.where(scale > 0, scale, np.inf)
        iterations[active] += 1
        finished = residual < tol
        converged[active[finished]] = True
        active = active[~(finished | ~np.isfinite(residual) | (residual > _DIVERGED))]
    _, _, y_coupled = batch.bridge_response(batch.loads_on(deflection, rate))
    largest, sigma = error_measures(batch.t, (y_coupled - y_initial) / batch.static_deflection[:, None])
    return {"std_error": sigma, "max_error": largest, "converged": converged, "iterations": iterations}


@dataclass(frozen=True, eq=False)
class _Batch:
    """Cases sampled on grids of the same length, each array with the case axis first.

    The same realisation as core.crossing.Grid with core.vehicle.RoadLoads, for a sprung
    mass on a simply-supported beam: modal kernels of displacement and velocity, the
    vehicle in the state w = [z, m ż − c u], the input sharpened before the hold.
    """

    t: np.ndarray  # (B, n)
    shapes: np.ndarray  # (B, m, n): φ_n under the wheel
    shape_rates: np.ndarray  # (B, m, n): d/dt φ_n(x(t))
    at_midspan: np.ndarray  # (B, m)
    modal_mass: np.ndarray  # (B,)
    bridge: np.ndarray  # (B, 2, m, F): spectra of the displacement and velocity kernels
    vehicle: np.ndarray  # (B, F): spectrum of the load kernel
    feedthrough: np.ndarray  # (B,)
    damping: np.ndarray  # (B,)
    initial_loads: np.ndarray  # (B, n): P⁽⁰⁾, the loads on the undeflected road
    static_deflection: np.ndarray  # (B,)
    nfft: int

    @classmethod
    def of(cls, cases: list[Case], n: int) -> _Batch:
        modes = cases[0].modes
        span, speed = np.array([c.span for c in cases]), np.array([c.speed for c in cases])
        omega_1, zeta_b = np.array([c.omega_1 for c in cases]), np.array([c.zeta_b for c in cases])
        modal_mass = np.array([c.mass_per_length * c.span / 2 for c in cases])
        mass, omega_v = np.array([c.vehicle_mass for c in cases]), np.array([c.omega_v for c in cases])
        stiffness = mass * omega_v**2
        damping = 2 * np.array([c.zeta_v for c in cases]) * mass * omega_v
        weight = mass * np.array([c.gravity for c in cases])

        t = np.stack([np.linspace(0.0, length / v, n) for length, v in zip(span, speed, strict=True)])
        dt = t[:, 1] - t[:, 0]
        x = speed[:, None] * t
        wavenumbers = np.arange(1, modes + 1)[None, :] * np.pi / span[:, None]
        phase = wavenumbers[:, :, None] * x[:, None, :]
        on_span = ((x >= 0) & (x <= span[:, None]))[:, None, :]
        shapes = np.where(on_span, np.sin(phase), 0.0)
        shape_rates = speed[:, None, None] * np.where(on_span, wavenumbers[:, :, None] * np.cos(phase), 0.0)
        at_midspan = np.sin(wavenumbers * (span / 2)[:, None])
        omega = np.arange(1, modes + 1)[None, :] ** 2 * omega_1[:, None]
        nfft = sp_fft.next_fast_len(2 * n - 1, real=True)

        omega_d = omega * np.sqrt(1 - zeta_b[:, None] ** 2)
        poles = -zeta_b[:, None] * omega + 1j * omega_d
        kernel, _ = exponential_kernels(poles, dt[:, None], n)  # (B, m, n)
        scale = poles[:, None, :, None] ** np.array([0, 1])[None, :, None, None] / omega_d[:, None, :, None]
        bridge = sp_fft.rfft(np.imag(scale * kernel[:, None]), nfft, axis=-1)

        state = np.zeros((len(cases), 2, 2))
        state[:, 0, 1], state[:, 1, 0], state[:, 1, 1] = 1 / mass, -stiffness, -damping / mass
        inputs = np.stack([damping / mass, stiffness - damping**2 / mass], axis=1)
        outputs = np.stack([-stiffness, -damping / mass], axis=1)
        vehicle_poles, vectors = np.linalg.eig(state)
        residues = np.einsum("bi,bis->bs", outputs, vectors) * np.linalg.solve(vectors, inputs[:, :, None])[:, :, 0]
        vehicle_kernel, vehicle_start = exponential_kernels(vehicle_poles, dt[:, None], n)
        vehicle = sp_fft.rfft(np.real(np.einsum("bs,bsk->bk", residues, vehicle_kernel)), nfft, axis=-1)
        start = np.real(np.einsum("bs,bsk->bk", residues, vehicle_start))
        feedthrough = stiffness - damping**2 / mass

        # P⁽⁰⁾ is the vehicle's response to the road alone: the step at entry and any roughness.
        profiles = [c.profile() for c in cases]
        elevation = np.stack([p.height(row) for p, row in zip(profiles, x, strict=True)])
        elevation_rate = speed[:, None] * np.stack([p.slope(row) for p, row in zip(profiles, x, strict=True)])
        filtered = sp_fft.irfft(vehicle * sp_fft.rfft(_sharpen(elevation), nfft, axis=-1), nfft, axis=-1)[:, :n]
        initial_loads = (weight[:, None] + filtered + start * elevation[:, :1] + feedthrough[:, None] * elevation
                         + damping[:, None] * elevation_rate)  # fmt: skip
        static = np.array([c.static_deflection for c in cases])
        return cls(t, shapes, shape_rates, at_midspan, modal_mass, bridge, vehicle, feedthrough, damping,
                   initial_loads, static, nfft)  # fmt: skip

    def take(self, members: np.ndarray) -> _Batch:
        """The same batch restricted to ``members``."""
        return _Batch(**{name: value if name == "nfft" else value[members] for name, value in self.__dict__.items()})

    def bridge_response(self, loads: np.ndarray):
        """Deflection and its rate under the wheel, and at midspan, for loads (B, n) in N."""
        n = loads.shape[-1]
        forces = self.shapes * loads[:, None, :] / self.modal_mass[:, None, None]
        spectrum = sp_fft.rfft(_sharpen(forces), self.nfft, axis=-1)[:, None]
        states = sp_fft.irfft(self.bridge * spectrum, self.nfft, axis=-1)[..., :n]
        q, q_rate = states[:, 0], states[:, 1]
        under = np.einsum("bmk,bmk->bk", self.shapes, q)
        rate = np.einsum("bmk,bmk->bk", self.shape_rates, q) + np.einsum("bmk,bmk->bk", self.shapes, q_rate)
        return under, rate, np.einsum("bm,bmk->bk", self.at_midspan, q)

    def loads_on(self, deflection: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """Wheel loads when the road under the tyre is lowered by ``deflection`` (it starts from zero)."""
        n = deflection.shape[-1]
        spectrum = self.vehicle * sp_fft.rfft(_sharpen(deflection), self.nfft, axis=-1)
        filtered = sp_fft.irfft(spectrum, self.nfft, axis=-1)[:, :n]
        return self.initial_loads - (filtered + self.feedthrough[:, None] * deflection + self.damping[:, None] * rate)
