"""Modes damped beyond critical (Rayleigh damping makes the fastest ones so): exact, by two real poles."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from vbi import simulate
from vbi.case import Case


def _modal_reference(grid, loads, mode, frequency, ratio, modal_mass):
    """q_n by solve_ivp of q̈ + 2ζωq̇ + ω²q = Σ φ_n(x_l) P_l / M_n, the force interpolated linearly."""
    t = grid.t[0]
    force = np.einsum("wk,wk->k", grid.dense_shapes(0)[mode], loads) / modal_mass

    def motion(time, state):
        g = np.interp(time, t, force)
        return [state[1], g - 2 * ratio * frequency * state[1] - frequency**2 * state[0]]

    done = solve_ivp(motion, (t[0], t[-1]), [0.0, 0.0], t_eval=t, method="Radau", rtol=1e-10, atol=1e-16,
                     max_step=t[1] - t[0])  # fmt: skip
    return done.y


@pytest.mark.parametrize("ratio", [1.0, 40.0])
def test_a_modes_response_matches_an_independent_integration_at_any_damping(ratio):
    case = Case(alpha=0.3, modes=3, mode_damping=(0.02, 0.02, ratio))
    crossing = case.crossing()
    grid = crossing.grid()
    loads = np.broadcast_to(crossing.vehicle.static_loads[:, None], grid.t.shape).copy()[None]
    _, q, q_rate = grid.modal_states(loads)
    bridge = crossing.bridge
    reference, reference_rate = _modal_reference(grid, loads[0], 2, bridge.frequencies[2], ratio,
                                                 bridge.modal_masses[2])  # fmt: skip
    # the recursion holds the force linearly between samples (sharpened), as the reference interpolates it
    assert np.max(np.abs(q[0, 2] - reference)) < 2e-3 * np.max(np.abs(reference))
    assert np.max(np.abs(q_rate[0, 2] - reference_rate)) < 2e-2 * np.max(np.abs(reference_rate))


@pytest.mark.parametrize("ratio", [1.0, 3.0])
def test_the_iteration_and_the_monolithic_solve_agree_with_an_overdamped_mode(ratio):
    case = Case(alpha=0.3, modes=3, mode_damping=(0.02, 0.02, ratio), response_point=10.0 / 40.0 * 40.0)
    iterated = simulate(case, tol=1e-10)
    direct = simulate(case, method="monolithic")
    assert np.max(np.abs(iterated.y_coupled - direct.y_coupled)) < 1e-5 * np.max(np.abs(direct.y_coupled))


def test_rayleigh_damping_may_overdamp_the_fast_modes_but_not_the_first():
    vibrating = Case(modes=20, rayleigh=(0.4, 5e-4))
    ratios = vibrating.bridge().damping
    assert ratios[0] < 1 < ratios[-1]
    simulate(vibrating)  # runs
    with pytest.raises(ValueError, match="gives mode 1 ζ = .*; expected below 1"):
        Case(modes=3, rayleigh=(60.0, 0.0))
    with pytest.raises(ValueError, match=r"mode_damping\[0\] = 1.5 is out of range"):
        Case(modes=2, mode_damping=(1.5, 0.02))
