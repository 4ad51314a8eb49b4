"""Two routes to the coupled bridge–vehicle response.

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

from . import compiled
from .crossing import Grid

UPDATES = ("auto", "gmres", "average", "anderson")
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
    route : str, what produced the result: "gmres", "average", "anderson" or "monolithic"
    """

    loads: np.ndarray
    deflection: np.ndarray
    under_wheels: np.ndarray
    converged: bool
    iterations: int
    residuals: tuple[float, ...]
    message: str
    route: str = "average"


def couple(grid: Grid, tol: float, max_iterations: int, update: str = "auto", initial=None) -> list[CoupledSolution]:
    """The coupled solution of every case of ``grid`` by iteration, falling back when it fails.

    ``update`` "gmres", "average" or "anderson" runs that scheme alone (see :func:`solve_gmres` and
    :func:`iterate`). "auto" runs GMRES; cases it does not converge within ``max_iterations`` are
    solved by the monolithic route. Each solution says which route produced it. ``initial``, the
    (deflection, rate, response-point deflection) under the initial loads, saves recomputing it.
    """
    if update in ("average", "anderson"):
        return iterate(grid, tol, max_iterations, update, initial)
    solutions = solve_gmres(grid, tol, max_iterations, initial)
    if update == "gmres":
        return solutions
    for i, first in enumerate(solutions):
        if not first.converged:
            direct = solve_monolithic(grid.take(np.array([i])))[0]
            solutions[i] = _after(direct, first, f"GMRES {first.message}; the monolithic route")
    return solutions


def _after(solution: CoupledSolution, first: CoupledSolution, story: str) -> CoupledSolution:
    """``solution``, recording that it replaced the averaged iteration's ``first``."""
    return CoupledSolution(solution.loads, solution.deflection, solution.under_wheels, solution.converged,
                           first.iterations + solution.iterations, first.residuals + solution.residuals,
                           f"{story} {solution.message}", solution.route)  # fmt: skip


def iterate(
    grid: Grid, tol: float, max_iterations: int, update: str = "average", initial=None
) -> list[CoupledSolution]:
    """The paper's iterative scheme on every case of ``grid``, together.

    Parameters
    ----------
    grid : Grid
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
    for :func:`couple`.
    """
    count = len(grid)
    deflection, rate, _ = grid.bridge_response(grid.initial_loads) if initial is None else initial
    deflection, rate = deflection.copy(), rate.copy()
    histories = [_AndersonHistory(_ANDERSON_DEPTH) for _ in range(count)] if update == "anderson" else None
    residuals: list[list[float]] = [[] for _ in range(count)]
    messages = [""] * count
    converged = np.zeros(count, dtype=bool)
    active, sub = np.arange(count), grid
    for iteration in range(1, max_iterations + 1):
        target, target_rate, _ = sub.bridge_response(sub.loads_on(deflection[active], rate[active]))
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
                messages[case] = f"converged in {iteration} iterations (residual {value:.3g} < tol {tol:g})"
        if leaving.any():
            active = active[~leaving]
            if not len(active):
                break
            sub = grid.take(active)
    for case in active:
        messages[case] = (f"did not converge in {max_iterations} iterations "
                          f"(last residual {residuals[case][-1]:.3g}, tol {tol:g})")  # fmt: skip
    loads = grid.loads_on(deflection, rate)
    under, _, at_point = grid.bridge_response(loads)
    route = "anderson" if update == "anderson" else "average"
    return [CoupledSolution(loads[i], at_point[i], under[i], bool(converged[i]), len(residuals[i]),
                            tuple(residuals[i]), messages[i], route) for i in range(count)]  # fmt: skip


KRYLOV_VECTORS = 40  # kept before GMRES restarts: memory is (KRYLOV_VECTORS + 1) × 2 × wheels per sample


def solve_gmres(grid: Grid, tol: float, max_iterations: int, initial=None) -> list[CoupledSolution]:
    """The coupled solution of every case of ``grid`` by GMRES on the paper's fixed point, together.

    The unknowns are the deflection Y under the wheels and its rate. A pass of the paper's scheme,
    Ŷ = G(Y), drives the vehicle over the surface lowered by Y and computes the bridge's deflection
    under the loads; G is affine, G(Y) = G(0) − B V Y, so the fixed point solves (I + B V) Y = G(0).
    GMRES starts from the paper's first iterate, the uncoupled deflection G(0), and each iteration
    costs one pass. The residual recorded is the paper's, ½ max|G(Y_j) − Y_j| / max|Y_j|, at each
    iterate, and the iteration stops when it falls below ``tol``; ``max_iterations`` caps the passes.
    The loads and the deflection at the response point follow from the passes already made, by
    linearity, so a converged solve makes no pass beyond them.
    """
    under, under_rate, at_point = grid.bridge_response(grid.initial_loads) if initial is None else initial
    weights = np.array([1 / crossing.bridge.frequencies.min() for crossing in grid.crossings])
    road = grid.road_loads
    loads, deflection, under_wheels, passes, history = compiled.solve_gmres(
        grid.initial_loads, *(np.ascontiguousarray(part) for part in (under, under_rate, at_point)), weights,
        grid.shapes, grid.shape_rates, grid.point_shape, *grid.bridge_recursion, road.recursion, road.left,
        road.right, road.feeds, tol, max_iterations, max(1, min(KRYLOV_VECTORS, max_iterations)),
    )  # fmt: skip
    solutions = []
    for case, count in enumerate(passes):
        residuals = tuple(float(value) for value in history[case, :count])
        converged = residuals[-1] < tol
        if converged:
            message = f"converged in {count} iterations (residual {residuals[-1]:.3g} < tol {tol:g})"
        else:
            message = f"did not converge in {count} iterations (last residual {residuals[-1]:.3g}, tol {tol:g})"
        solutions.append(CoupledSolution(loads[case], deflection[case], under_wheels[case], converged, int(count),
                                         residuals, message, "gmres"))  # fmt: skip
    return solutions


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


def _coupled_system(grid: Grid, t: np.ndarray):
    """Matrices of ẋ = A(t) x + b(t) and of the loads P = P_st + F(t) x + f(t).

    The state is x = [q_bridge, q̇_bridge, q_vehicle, q̇_vehicle].
    """
    crossing = grid.crossing
    bridge, vehicle, profile, speed = crossing.bridge, crossing.vehicle, crossing.profile, crossing.speed
    modes, dofs = bridge.modes, vehicle.mass.shape[0]
    size = 2 * (modes + dofs)
    positions = crossing.positions(t)
    shapes = bridge.shape(positions).transpose(2, 1, 0)  # (T, wheels, modes)
    shape_rates = speed * bridge.slope(positions).transpose(2, 1, 0)
    kt, ct = vehicle.tyre_stiffness[:, None], vehicle.tyre_damping[:, None]  # (wheels, 1)
    count = len(t)

    # Tyre force f = kt (u − A q_v) + ct (u̇ − A q̇_v), u = r − Φ q_b, u̇ = ṙ − Φ' q_b − Φ q̇_b.
    load_gain = np.zeros((count, vehicle.wheels, size))
    load_gain[:, :, :modes] = -kt * shapes - ct * shape_rates
    load_gain[:, :, modes : 2 * modes] = -ct * shapes
    load_gain[:, :, 2 * modes : 2 * modes + dofs] = -kt * vehicle.contact
    load_gain[:, :, 2 * modes + dofs :] = -ct * vehicle.contact
    load_offset = (kt * profile.height(positions) + ct * speed * profile.slope(positions)).T

    m_bridge = 1 / bridge.modal_masses
    m_vehicle = np.linalg.inv(vehicle.mass)
    system = np.zeros((count, size, size))
    system[:, :modes, modes : 2 * modes] = np.eye(modes)
    system[:, modes : 2 * modes, :modes] = -np.diag(bridge.frequencies**2)
    system[:, modes : 2 * modes, modes : 2 * modes] = -np.diag(2 * bridge.damping * bridge.frequencies)
    system[:, modes : 2 * modes] += m_bridge[None, :, None] * np.einsum("twn,tws->tns", shapes, load_gain)
    system[:, 2 * modes : 2 * modes + dofs, 2 * modes + dofs :] = np.eye(dofs)
    system[:, 2 * modes + dofs :, 2 * modes : 2 * modes + dofs] = -m_vehicle @ vehicle.stiffness
    system[:, 2 * modes + dofs :, 2 * modes + dofs :] = -m_vehicle @ vehicle.damping
    system[:, 2 * modes + dofs :] += np.einsum("dw,tws->tds", m_vehicle @ vehicle.contact.T, load_gain)

    forcing = np.zeros((count, size))
    wheel_loads = vehicle.static_loads[None, :] + load_offset
    forcing[:, modes : 2 * modes] = m_bridge * np.einsum("twn,tw->tn", shapes, wheel_loads)
    forcing[:, 2 * modes + dofs :] = load_offset @ (m_vehicle @ vehicle.contact.T).T
    return system, forcing, load_gain, load_offset


def _step_maps(grid: Grid, starts: np.ndarray, widths: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One Gauss–Legendre step from each of ``starts`` over ``widths``: x ← T x + i, as (T, i)."""
    size = 2 * (grid.crossing.bridge.modes + grid.crossing.vehicle.mass.shape[0])
    stage_times = (starts[:, None] + widths[:, None] * _GAUSS_NODES[None, :]).ravel()
    system, forcing, _, _ = _coupled_system(grid, stage_times)
    system = system.reshape(-1, 2, size, size)
    forcing = forcing.reshape(-1, 2, size)
    steps = len(starts)
    # Stage equations k_i = A_i (x + h Σ_j a_ij k_j) + b_i, solved for all steps at once.
    lhs = np.zeros((steps, 2 * size, 2 * size))
    for i in range(2):
        for j in range(2):
            block = -widths[:, None, None] * _GAUSS_MATRIX[i, j] * system[:, i]
            if i == j:
                block = block + np.eye(size)
            lhs[:, i * size : (i + 1) * size, j * size : (j + 1) * size] = block
    rhs = np.concatenate([system.reshape(steps, 2 * size, size), forcing.reshape(steps, 2 * size, 1)], axis=2)
    stages = np.linalg.solve(lhs, rhs)
    combined = 0.5 * widths[:, None, None] * (stages[:, :size] + stages[:, size:])
    return combined[:, :, :size] + np.eye(size), combined[:, :, size]


CHUNK_BYTES = 16 * 2**20  # working memory for one chunk of step matrices


def chunk_steps(size: int) -> int:
    """Steps whose Gauss–Legendre matrices are built together: about CHUNK_BYTES of the ~12 arrays of
    (steps, size, size) floats that :func:`_step_maps` holds at once."""
    return max(16, CHUNK_BYTES // (12 * 8 * size * size))


def solve_monolithic(grid: Grid) -> list[CoupledSolution]:
    """Integrate the coupled equations of each case of ``grid`` with the Gauss–Legendre method.

    A step at entry reaches each wheel at its own time; an interval in which that
    falls is split there, so that the impulse is applied when it happens. The step
    matrices are built a chunk of steps at a time, so memory grows with the samples
    times the states, not with their square. Every mode is integrated, the quasi-static
    ones too: the method is A-stable, and with the forcing resolved they follow it.
    """
    return [_solve_monolithic(grid.take(np.array([i]))) for i in range(len(grid))]


def _solve_monolithic(grid: Grid) -> CoupledSolution:
    crossing, t, dt = grid.crossing, grid.t[0], grid.dt[0]
    bridge, vehicle = crossing.bridge, crossing.vehicle
    modes, dofs = bridge.modes, vehicle.mass.shape[0]
    size = 2 * (modes + dofs)
    steps = len(t) - 1

    # Sudden rises under each tyre at its entry become velocity jumps (impulses).
    jumps = np.zeros((steps + 1, size))
    inside: dict[int, list[tuple[float, np.ndarray]]] = {}
    for wheel, time in enumerate(vehicle.axle_offsets / crossing.speed):
        rise = np.zeros(vehicle.wheels)
        rise[wheel] = crossing.profile.entry_step
        if not rise.any() or time > t[-1]:
            continue
        jump = np.zeros(size)
        jump[2 * modes + dofs :] = vehicle.entry_velocity(rise)
        index = int(np.floor((time - t[0]) / dt + 1e-9))
        if abs(time - t[min(index, steps)]) <= 1e-9 * dt:
            jumps[min(index, steps)] += jump
        else:
            inside.setdefault(index, []).append((float(time), jump))

    states = np.empty((steps + 1, size))
    state = jumps[0].copy()
    states[0] = state
    chunk = chunk_steps(size)
    for first in range(0, steps, chunk):
        last = min(first + chunk, steps)
        transition, increment = _step_maps(grid, t[first:last], np.full(last - first, dt))
        for index in (i for i in inside if first <= i < last):  # compose the split pieces of such an interval
            events = sorted(inside[index], key=lambda event: event[0])
            edges = np.array([t[index], *(time for time, _ in events), t[index + 1]])
            pieces, offsets = _step_maps(grid, edges[:-1], np.diff(edges))
            combined, offset = pieces[0], offsets[0]
            for (_, jump), piece, piece_offset in zip(events, pieces[1:], offsets[1:], strict=True):
                combined, offset = piece @ combined, piece @ (offset + jump) + piece_offset
            transition[index - first], increment[index - first] = combined, offset
        for k in range(first, last):
            state = transition[k - first] @ state + increment[k - first] + jumps[k + 1]
            states[k + 1] = state

    loads = np.empty((vehicle.wheels, len(t)))
    for first in range(0, len(t), chunk):
        last = min(first + chunk, len(t))
        _, _, load_gain, load_offset = _coupled_system(grid, t[first:last])
        loads[:, first:last] = (vehicle.static_loads[None, :] + load_offset
                                + np.einsum("tws,ts->tw", load_gain, states[first:last])).T  # fmt: skip
    deflection = states[:, :modes] @ grid.point_shape[0]
    under = np.einsum("nwk,kn->wk", grid.shapes[0], states[:, :modes])
    return CoupledSolution(loads, deflection, under, True, 0, (), "direct solve (Gauss–Legendre, order 4)",
                           "monolithic")  # fmt: skip
