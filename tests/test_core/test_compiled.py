"""The compiled recursions against the FFT convolution they replace on the solve path."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from vbi import Case, vehicles
from vbi.bridge import modal_filter, modal_recursion
from vbi.convolution import FilterBank, exponential_kernels
from vbi.grid import Grid
from vbi.kernels.filters import modal_states


@settings(max_examples=25, deadline=None)
@given(
    frequency=st.floats(1.0, 400.0),
    damping=st.floats(0.0, 50.0),  # above 1, overdamped: two real poles
    dt=st.floats(1e-4, 2e-2),
    n=st.integers(3, 600),
    seed=st.integers(0, 2**16),
)
@example(frequency=100.0, damping=1.0, dt=1e-3, n=300, seed=1)  # critical: moved to the band's edge
@example(frequency=400.0, damping=50.0, dt=2e-2, n=50, seed=2)  # a pole far beyond the step
def test_the_modal_recursion_equals_the_fft_convolution(frequency, damping, dt, n, seed):
    rng = np.random.default_rng(seed)
    forces = rng.standard_normal((1, 1, n))  # a unit modal mass, a unit shape: the loads are the forces
    frequencies, dampings, step = np.array([[frequency]]), np.array([[damping]]), np.array([dt])
    states = modal_filter(frequencies, dampings, step, n)(forces[:, 0])
    bridge, scales = modal_recursion(frequencies, dampings, step, np.ones((1, 1)))
    _, q, q_rate = modal_states(forces, np.ones((1, 1, 1, n)), np.zeros((1, 1), dtype=np.int64), bridge, scales)
    scale = max(np.max(np.abs(states)), 1e-300)
    np.testing.assert_allclose(q[0, 0], states[0, 0], atol=1e-12 * scale)
    np.testing.assert_allclose(q_rate[0, 0], states[0, 1], atol=1e-12 * scale)


@pytest.mark.parametrize("name", ["quarter-car", "two-axle", "five-axle"])
def test_the_vehicles_recursion_equals_the_fft_convolution(name):
    vehicle = vehicles.vehicle(name)
    n, dt = 500, 2e-3
    loads = vehicle.load_model(dt)
    rng = np.random.default_rng(3)
    u, u_rate = rng.standard_normal((vehicle.wheels, n)) * 1e-3, rng.standard_normal((vehicle.wheels, n)) * 1e-2
    kernel, start = exponential_kernels(loads.poles, np.array([[dt]]), n)
    bank = FilterBank(np.real(np.einsum("bois,bsk->boik", loads.residues, kernel)),
                      np.real(np.einsum("bois,bsk->boik", loads.residues, start)))  # fmt: skip
    expected = bank(u[None])[0] + loads.feedthrough[0] @ u + loads.rate_feedthrough[0] @ u_rate
    scale = np.max(np.abs(expected))
    np.testing.assert_allclose(loads.dynamic(u, u_rate), expected, atol=1e-11 * scale)


def test_a_pass_on_the_grid_equals_the_fft_convolution_of_its_modal_forces():
    grid = Grid.of([Case(vehicle="two-axle", modes=5, bump=3).crossing()])
    forces, q, q_rate = grid.modal_states(grid.initial_loads)
    crossing = grid.crossing
    bank = modal_filter(crossing.bridge.frequencies[None], crossing.bridge.damping[None], grid.dt, grid.t.shape[1])
    states = bank(forces)
    scale = np.max(np.abs(states))
    modes = crossing.bridge.modes
    np.testing.assert_allclose(q, states[:, :modes], atol=1e-12 * scale)
    np.testing.assert_allclose(q_rate, states[:, modes:], atol=1e-12 * scale)
