"""Three ways to the coupled bridge–vehicle response (:mod:`vbi.routes` makes them the routes).

* :func:`iterate` is the paper's scheme (§3.1): drive the vehicle over the
  deflected surface, recompute the deflection under its wheels, and relax
  towards the fixed point (plain averaging as in the paper, or Anderson
  acceleration of it).
* :func:`solve_gmres` finds the same fixed point with the same passes (each one
  drives the vehicle over a deflected surface and recomputes the deflection), but
  combines them by GMRES, the Krylov method that minimises the residual: the
  coupled problem is linear, so this needs the fewest passes of the three.
* :func:`solve_monolithic` integrates bridge modes and vehicle as one linear
  time-varying ODE system with the two-stage Gauss–Legendre method (order 4).

They share nothing but the problem statement, so their agreement is a check.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .grid import Grid, LinearVehicles
from .kernels.gauss_legendre import gauss_legendre_steps
from .kernels.gmres import solve_gmres as gmres_kernel

_DIVERGED = 1e8  # relative residual taken as divergence


@dataclass(frozen=True, eq=False)
class CoupledSolution:
    """Coupled wheel loads and deflections on a grid, with convergence information.

    Attributes
    ----------
    loads : ndarray (wheels, n), wheel loads P(t) (N)
    deflection : ndarray (n,), deflection at the response point (m, downward)
    under_wheels : ndarray (wheels, n), deflection under each wheel (m, downward; zero off the span)
    converged : bool
    iterations : int, coupling iterations taken (0 for a direct solve)
    residuals : tuple of float, the relative residual after each iteration (see :func:`iterate`)
    message : str
    route : str, what produced the result: "march", "gmres", "average", "anderson" or "monolithic"
    windows : int, windows marched through before the passes over the whole crossing (0 for none)
    window_passes : int, the passes over those windows
    """

    loads: np.ndarray
    deflection: np.ndarray
    under_wheels: np.ndarray
    converged: bool
    iterations: int
    residuals: tuple[float, ...]
    message: str
    route: str = "average"
    windows: int = 0
    window_passes: int = 0


def iterate(
    grid: Grid, tol: float, max_iterations: int, update: str = "average", initial=None, vehicles=None
) -> list[CoupledSolution]:
    """The paper's iterative scheme on every case of ``grid``, together.

    Parameters
    ----------
    grid : Grid
    vehicles : :class:`vbi.grid.VehicleResponse`, the vehicle pass; the grid's linear vehicles by default
    tol : float
        Convergence tolerance on max|Y_{j+1} − Y_j| / max|Y_{j+1}|, the relative change
        of the deflection Y under the wheels. For the Anderson update, Y_{j+1} − Y_j is
        taken as the averaging step ½(Ŷ_j − Y_j), a true fixed-point residual.
    max_iterations : int, cap on the number of bridge solves after the first
    update : str
        "average": Y ← (Y + Ŷ)/2, the paper's. "anderson": Anderson acceleration of
        that average over the last few iterates (it reduces to the average when
        the history is empty), usually several times fewer iterations.

    A case leaves the batch when it converges or diverges; the others go on. ``initial`` is as
    for :class:`vbi.routes.Coupler`.
    """
    count = len(grid)
    vehicles = LinearVehicles(grid) if vehicles is None else vehicles
    deflection, rate, _ = vehicles.response(vehicles.initial_loads) if initial is None else initial
    deflection, rate = deflection.copy(), rate.copy()
    histories = [_AndersonHistory(_ANDERSON_DEPTH) for _ in range(count)] if update == "anderson" else None
    residuals: list[list[float]] = [[] for _ in range(count)]
    messages = [""] * count
    converged = np.zeros(count, dtype=bool)
    active, sub = np.arange(count), vehicles
    for iteration in range(1, max_iterations + 1):
        target, target_rate, _ = sub.response(sub.loads_on(deflection[active], rate[active]))
        step = target - deflection[active]
        if histories is None:  # the paper's average
            deflection[active] += _MIXING * step
            rate[active] += _MIXING * (target_rate - rate[active])
        else:
            for j, case in enumerate(active):
                deflection[case], rate[case] = histories[case].advance(
                    deflection[case], rate[case], step[j], target_rate[j] - rate[case]
                )
        scale = np.max(np.abs(deflection[active]), axis=(1, 2))
        residual = 0.5 * np.max(np.abs(step), axis=(1, 2)) / np.where(scale > 0, scale, np.inf)
        leaving = np.zeros(len(active), dtype=bool)
        for j, case in enumerate(active):
            value = float(residual[j])
            residuals[case].append(value)
            if not np.isfinite(value) or value > _DIVERGED:
                messages[case] = f"diverged at iteration {iteration} (residual {value:.3g})"
                leaving[j] = True
            elif value < tol:
                converged[case], leaving[j] = True, True
                messages[case] = _converged(iteration, value, tol)
        if leaving.any():
            active = active[~leaving]
            if not len(active):
                break
            sub = vehicles.take(active)
    for case in active:
        messages[case] = _not_converged(max_iterations, residuals[case][-1], tol)
    loads = vehicles.loads_on(deflection, rate)
    under, _, at_point = vehicles.response(loads)
    route = "anderson" if update == "anderson" else "average"
    return [CoupledSolution(loads[i], at_point[i], under[i], bool(converged[i]), len(residuals[i]),
                            tuple(residuals[i]), messages[i], route) for i in range(count)]  # fmt: skip


_STALL = 0.5  # GMRES gives up when a cycle of KRYLOV_VECTORS passes does not halve its residual
KRYLOV_VECTORS = 40  # kept before GMRES restarts: memory is (KRYLOV_VECTORS + 1) × 2 × wheels per sample
MARCH_WINDOW = 0.75  # periods of the bridge's slowest mode kept by each window of the march
MARCH_BEYOND = 6  # windows a crossing must exceed to be marched
WINDOW_TOLERANCE = 0.25  # of tol, on the residual in each window, measured against the whole crossing's deflection


def solve_gmres(grid: Grid, tol: float, max_iterations: int, initial=None, march: bool = True) -> list[CoupledSolution]:
    """The coupled solution of every case of ``grid`` by GMRES on the paper's fixed point, together.

    The unknowns are the deflection Y under the wheels and its rate. A pass of the paper's scheme,
    Ŷ = G(Y), drives the vehicle over the surface lowered by Y and computes the bridge's deflection
    under the loads; G is affine, G(Y) = G(0) − B V Y, so the fixed point solves (I + B V) Y = G(0).
    GMRES starts from the paper's first iterate, the uncoupled deflection G(0), and each iteration
    costs one pass. The residual recorded is the paper's, ½ max|G(Y_j) − Y_j| / max|Y_j|, at each
    iterate, and the iteration stops when it falls below ``tol``; ``max_iterations`` caps the passes.
    The loads and the deflection at the response point follow from the passes already made, by
    linearity, so a converged solve makes no pass beyond them. GMRES keeps KRYLOV_VECTORS passes
    and then restarts; a cycle that does not halve the residual ends the solve as stalled, since
    restarting would only crawl (slow multi-axle crossings), and the default update goes on by the
    monolithic route.

    GMRES over the whole crossing needs more passes the longer the crossing, as a correction travels
    along it. With ``march``, a crossing longer than MARCH_BEYOND windows of MARCH_WINDOW periods of
    the bridge's slowest mode is first marched (a shorter one costs less whole): each window's
    coupled answer by GMRES (to WINDOW_TOLERANCE × ``tol`` of the whole crossing's uncoupled
    deflection), the vehicle's and the bridge's states carried into the next, so the passes per
    window do not grow with the crossing. The sharpened hold reads one sample ahead, so a window
    solves a few samples beyond those it keeps. The marched answer is then GMRES's start on the whole
    crossing, whose first pass measures its residual; the route is "march".
    """
    under, under_rate, at_point = grid.bridge_response(grid.initial_loads) if initial is None else initial
    slowest = np.array([crossing.bridge.frequencies.min() for crossing in grid.crossings])
    windows = np.rint(MARCH_WINDOW * 2 * np.pi / (slowest * grid.dt)).astype(np.int64)
    if not march or grid.t.shape[1] <= MARCH_BEYOND * windows.max():
        windows[:] = 0  # a short crossing costs less whole
    road = grid.road_loads
    uncoupled = (grid.initial_loads, *(np.ascontiguousarray(part) for part in (under, under_rate, at_point)))
    bridge = (grid.shapes, grid.shape_rates, grid.band_start, grid.point_shape, *grid.bridge_recursion)
    vehicle = (road.recursion, road.filtered_left, road.filtered_right, road.feeds)
    control = (float(tol), int(max_iterations), max(1, min(KRYLOV_VECTORS, int(max_iterations))), _STALL,
               WINDOW_TOLERANCE * float(tol))  # fmt: skip
    loads, deflection, under_wheels, passes, history, stalled, marched = gmres_kernel(
        uncoupled, 1 / slowest, bridge, vehicle, control, windows)
    solutions = []
    for case, (count, (windows, window_passes)) in enumerate(zip(passes.tolist(), marched.tolist(), strict=True)):
        residuals = tuple(history[case, :count].tolist())
        converged = residuals[-1] < tol
        story = f"marched through {windows} windows ({window_passes} passes), then " if windows else ""
        if converged:
            message = _converged(count, residuals[-1], tol)
        elif stalled[case]:
            message = (f"stalled after {count} iterations (residual {residuals[-1]:.3g}, tol {tol:g}; "
                       f"its last {KRYLOV_VECTORS} did not halve it)")  # fmt: skip
        else:
            message = _not_converged(count, residuals[-1], tol)
        solutions.append(CoupledSolution(loads[case], deflection[case], under_wheels[case], converged, count,
                                         residuals, story + message, "march" if windows else "gmres", windows,
                                         window_passes))  # fmt: skip
    return solutions


def _converged(iterations: int, residual: float, tol: float) -> str:
    return f"converged in {iterations} iterations (residual {residual:.3g} < tol {tol:g})"


def _not_converged(iterations: int, residual: float, tol: float) -> str:
    return f"did not converge in {iterations} iterations (last residual {residual:.3g}, tol {tol:g})"


_ANDERSON_DEPTH = 5
_MIXING = 0.5  # the paper's average


class _AndersonHistory:
    """Anderson acceleration of the averaged fixed-point update, ``depth`` iterates deep (≥ 1).

    With an iterate x, its step f = G(x) − x and mixing β, the update is
    x ← x + βf − (ΔX + βΔF) c, where c minimises |f − ΔF c| over the differences
    of the last ``depth`` iterates. The coefficients come from the deflections;
    the deflection rates follow with the same combination, as they are linear in it.
    """

    def __init__(self, depth: int):
        self.depth = depth
        self._iterates: list[np.ndarray] = []
        self._steps: list[np.ndarray] = []

    def advance(self, deflection, rate, step, rate_step):
        iterate = np.concatenate([deflection.ravel(), rate.ravel()])
        full_step = np.concatenate([step.ravel(), rate_step.ravel()])
        update = iterate + _MIXING * full_step
        if self._iterates:
            size = step.size
            d_iterates = np.stack([iterate - x for x in self._iterates], axis=1)
            d_steps = np.stack([full_step - f for f in self._steps], axis=1)
            coefficients = np.linalg.lstsq(d_steps[:size], step.ravel(), rcond=None)[0]
            update -= (d_iterates + _MIXING * d_steps) @ coefficients
        self._iterates = [iterate, *self._iterates][: self.depth]
        self._steps = [full_step, *self._steps][: self.depth]
        half = deflection.size
        return update[:half].reshape(deflection.shape), update[half:].reshape(rate.shape)


# Two-stage Gauss–Legendre: nodes c, matrix a, weights ½, ½.
_ROOT3 = np.sqrt(3.0)
_GAUSS_NODES = np.array([0.5 - _ROOT3 / 6, 0.5 + _ROOT3 / 6])
_GAUSS_MATRIX = np.array([[0.25, 0.25 - _ROOT3 / 6], [0.25 + _ROOT3 / 6, 0.25]])


CHUNK_BYTES = 16 * 2**20  # working memory for one chunk of steps' stage shapes and states


def chunk_steps(modes: int, wheels: int, size: int) -> int:
    """Steps advanced together: about CHUNK_BYTES of their two stages' shapes and rates under each wheel
    (with the temporaries that evaluate them) and their states."""
    return max(16, CHUNK_BYTES // (16 * (6 * modes * wheels + size)))


class _Stepper:
    """Gauss–Legendre steps of one crossing's coupled system (:func:`vbi.kernels.gauss_legendre.gauss_legendre_steps`):
    the constant part of the system, and the inverse of the constant stage matrix for each step width."""

    def __init__(self, grid: Grid):
        crossing = grid.crossing
        self.crossing, bridge, vehicle = crossing, crossing.bridge, crossing.vehicle
        modes, dofs = bridge.modes, vehicle.mass.shape[0]
        size = 2 * (modes + dofs)
        m_vehicle = np.linalg.inv(vehicle.mass)
        constant = np.zeros((size, size))
        constant[:modes, modes : 2 * modes] = np.eye(modes)
        constant[modes : 2 * modes, :modes] = -np.diag(bridge.frequencies**2)
        constant[modes : 2 * modes, modes : 2 * modes] = -np.diag(2 * bridge.damping * bridge.frequencies)
        constant[2 * modes : 2 * modes + dofs, 2 * modes + dofs :] = np.eye(dofs)
        constant[2 * modes + dofs :, 2 * modes : 2 * modes + dofs] = -m_vehicle @ vehicle.stiffness
        constant[2 * modes + dofs :, 2 * modes + dofs :] = -m_vehicle @ vehicle.damping
        self.constant = constant
        self.vehicle_gain = np.ascontiguousarray(m_vehicle @ vehicle.contact.T)
        traffic = crossing.traffic
        self.inertia = None  # the bodies' longitudinal inertia, M_v⁻¹ Q(t) (vbi.traffic), when it transfers load
        if traffic is not None and traffic.transfers_load:
            self.inertia = lambda t: (m_vehicle @ traffic.inertia_forces(t)).T
        self._inverses: dict[float, np.ndarray] = {}

    def inverse(self, h: float) -> np.ndarray:
        """(I − h (a ⊗ A₀))⁻¹ for steps of width ``h``."""
        if h not in self._inverses:
            size = len(self.constant)
            self._inverses[h] = np.linalg.inv(np.eye(2 * size) - h * np.kron(_GAUSS_MATRIX, self.constant))
        return self._inverses[h]

    def __call__(self, state: np.ndarray, starts: np.ndarray, h: float, jumps: np.ndarray) -> np.ndarray:
        """The states after steps of width ``h`` from each of ``starts``, ``jumps`` added after each."""
        crossing = self.crossing
        bridge, vehicle, profile = crossing.bridge, crossing.vehicle, crossing.profile
        stage_times = (starts[:, None] + h * _GAUSS_NODES[None, :]).ravel()
        positions = crossing.positions(stage_times)  # (W, 2k)
        speed = crossing.wheel_speeds(stage_times)  # (W, 2k)
        count = len(starts)
        shape, slope = crossing.wheel_shapes
        shapes = shape(positions).transpose(2, 1, 0).reshape(count, 2, vehicle.wheels, bridge.modes)
        rates = (speed * slope(positions)).transpose(2, 1, 0).reshape(count, 2, vehicle.wheels, bridge.modes)
        kt, ct = vehicle.tyre_stiffness[:, None], vehicle.tyre_damping[:, None]
        offsets = (kt * profile.height(positions) + ct * speed * profile.slope(positions)).T.reshape(count, 2, -1)
        inertia = (np.zeros((count, 2, vehicle.mass.shape[0])) if self.inertia is None
                   else self.inertia(stage_times).reshape(count, 2, -1))  # fmt: skip
        method = (_GAUSS_MATRIX, self.inverse(float(h)), self.constant)
        stages = (np.ascontiguousarray(shapes), np.ascontiguousarray(rates), np.ascontiguousarray(offsets),
                  np.ascontiguousarray(inertia))  # fmt: skip
        tyres = (vehicle.tyre_stiffness.astype(float), vehicle.tyre_damping.astype(float),
                 np.ascontiguousarray(vehicle.contact, dtype=float), vehicle.static_loads.astype(float))  # fmt: skip
        return gauss_legendre_steps(np.ascontiguousarray(state, dtype=float), float(h), method, stages, tyres,
                                    (self.vehicle_gain, 1 / bridge.modal_masses),
                                    np.ascontiguousarray(jumps, dtype=float))  # fmt: skip


def solve_monolithic(grid: Grid) -> list[CoupledSolution]:
    """Integrate the coupled equations of each case of ``grid`` with the Gauss–Legendre method.

    A step at entry reaches each wheel at its own time; an interval in which that
    falls is split there, so that the impulse is applied when it happens. The stages'
    shapes are evaluated a chunk of steps at a time, and each step's stage system is
    solved by the Woodbury identity (:func:`vbi.kernels.gauss_legendre.gauss_legendre_steps`), so
    memory grows with the samples times the states, not with their square. Every mode is integrated, the quasi-static
    ones too: the method is A-stable, and with the forcing resolved they follow it.
    """
    return [_solve_monolithic(grid.take(np.array([i]))) for i in range(len(grid))]


def _event(t: np.ndarray, time: float, jump: np.ndarray, jumps: np.ndarray, inside: dict) -> None:
    """Record an event at ``time`` with the state's ``jump``: at a sample, or inside the interval it splits."""
    steps, dt = len(t) - 1, t[1] - t[0]
    index = int(np.floor((time - t[0]) / dt + 1e-9))
    if abs(time - t[min(index, steps)]) <= 1e-9 * dt:
        jumps[min(index, steps)] += jump
    else:
        inside.setdefault(index, []).append((float(time), jump))


def _solve_monolithic(grid: Grid) -> CoupledSolution:
    crossing, t, dt = grid.crossing, grid.t[0], grid.dt[0]
    bridge, vehicle = crossing.bridge, crossing.vehicle
    modes, dofs = bridge.modes, vehicle.mass.shape[0]
    size = 2 * (modes + dofs)
    steps = len(t) - 1

    # Sudden rises under each tyre at its entry become velocity jumps (impulses).
    jumps = np.zeros((steps + 1, size))
    inside: dict[int, list[tuple[float, np.ndarray]]] = {}
    for time, wheel, height, _ in grid.step_events(0):
        if time > t[-1]:
            continue
        rise = np.zeros(vehicle.wheels)
        rise[wheel] = height
        jump = np.zeros(size)
        jump[2 * modes + dofs :] = vehicle.entry_velocity(rise)
        _event(t, time, jump, jumps, inside)
    for time, bridge_jump in grid.step_impulses(0):  # over an elastic bearing the bridge feels the impulse too
        jump = np.zeros(size)
        jump[modes : 2 * modes] = bridge_jump
        _event(t, time, jump, jumps, inside)
    if crossing.traffic is not None and crossing.traffic.transfers_load:  # the braking switches off: no jump
        for time in crossing.traffic.stop_times():
            _event(t, time, np.zeros(size), jumps, inside)

    stepper = _Stepper(grid)
    states = np.empty((steps + 1, size))
    states[0] = jumps[0]
    chunk = chunk_steps(modes, vehicle.wheels, size)
    first = 0
    for split in [*sorted(inside), steps]:
        for start in range(first, split, chunk):  # regular steps, a chunk at a time
            last = min(start + chunk, split)
            states[start + 1 : last + 1] = stepper(states[start], t[start:last], dt, jumps[start + 1 : last + 1])
        if split < steps:  # an interval with events inside: its pieces, with each event's jump between them
            events = sorted(inside[split], key=lambda event: event[0])
            edges = [t[split], *(time for time, _ in events), t[split + 1]]
            state = states[split]
            for piece, (begin, end) in enumerate(zip(edges[:-1], edges[1:], strict=True)):
                after = events[piece][1] if piece < len(events) else jumps[split + 1]
                state = stepper(state, np.array([begin]), end - begin, after[None])[0]
            states[split + 1] = state
        first = split + 1

    # The tyre forces: f = kt (u − A q_v) + ct (u̇ − A q̇_v), with u = r − Φ q_b the road under the deflected bridge.
    q, q_rate = states[:, :modes].T, states[:, modes : 2 * modes].T
    under, under_rate, _ = grid.wheel_response(q[None], q_rate[None])
    kt, ct = vehicle.tyre_stiffness[:, None], vehicle.tyre_damping[:, None]
    contact = vehicle.contact
    road, road_rate = grid.elevation[0] - under[0], grid.elevation_rate[0] - under_rate[0]
    body, body_rate = contact @ states[:, 2 * modes : 2 * modes + dofs].T, contact @ states[:, 2 * modes + dofs :].T
    loads = vehicle.static_loads[:, None] + kt * (road - body) + ct * (road_rate - body_rate)
    deflection = states[:, :modes] @ grid.point_shape[0]
    under = under[0]
    return CoupledSolution(loads, deflection, under, True, 0, (), "direct solve (Gauss–Legendre, order 4)",
                           "monolithic")  # fmt: skip
