"""The modal bridge and its FFT convolution, against closed forms."""

import numpy as np
import pytest
from closed_forms import moving_force_midspan, static_midspan_beam, static_midspan_modal

from vbi import Case, Crossing, LumpedVehicle, ModalBridge, Smooth, simulate, simulate_crossing
from vbi.convolution import FilterBank, exponential_kernels

FRYBA_CASES = {
    "fig4": Case(),
    "fast-heavily-damped": Case(alpha=0.2, zeta_b=0.05),
    "slow-5-modes": Case(alpha=0.05, modes=5),
    "undamped-10-modes": Case(alpha=0.3, zeta_b=0.0, modes=10),
    "near-critical-speed": Case(alpha=0.9, zeta_b=0.01, modes=4),
}


@pytest.mark.parametrize("case", FRYBA_CASES.values(), ids=FRYBA_CASES.keys())
def test_moving_force_matches_frybas_modal_series(case):
    result = simulate(case)
    exact = moving_force_midspan(
        result.t,
        case.vehicle_mass * case.gravity,
        case.speed,
        case.span,
        case.mass_per_length,
        case.omega_1,
        case.zeta_b,
        case.modes,
    )
    assert np.max(np.abs(exact / result.static_deflection - result.y_constant_force)) < 1e-5


def test_simply_supported_modes_follow_the_beam_formulas():
    bridge = ModalBridge.simply_supported(40.0, 12_000.0, 20.0, 0.02, modes=3)
    np.testing.assert_allclose(bridge.frequencies, [20.0, 80.0, 180.0])
    np.testing.assert_allclose(bridge.modal_masses, 12_000.0 * 40.0 / 2)
    x = np.array([0.0, 10.0, 20.0, 40.0, 41.0])
    np.testing.assert_allclose(bridge.shape(x)[1], [0.0, 1.0, 0.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(bridge.slope(np.array([0.0]))[0], [np.pi / 40])


@pytest.mark.parametrize("modes", [1, 3, 20, 50])
def test_sine_shapes_by_rotation_equal_the_sines(modes):
    """The shapes of one span come from e^{i k₁ x} raised to each mode's power (one sine and one cosine
    per point); they equal sin(nπx/L) and its slope to 1e-13, and vanish off the span."""
    bridge = ModalBridge.simply_supported(37.0, 9000.0, 15.0, 0.02, modes=modes)
    assert bridge.shape.harmonic and bridge.slope.harmonic
    x = np.linspace(-5.0, 42.0, 4001)[None, :]
    k = (np.arange(1, modes + 1) * np.pi / 37.0)[:, None, None]
    on = (x >= 0) & (x <= 37.0)
    np.testing.assert_allclose(bridge.shape(x), np.where(on, np.sin(k * x), 0.0), rtol=0, atol=1e-13)
    np.testing.assert_allclose(bridge.slope(x) / k.max(), np.where(on, k * np.cos(k * x), 0.0) / k.max(),
                               rtol=0, atol=1e-13)  # fmt: skip
    assert not np.any(bridge.shape(x)[..., ~on[0]]) and not np.any(bridge.slope(x)[..., ~on[0]])


def test_sine_shapes_of_any_wavenumbers_are_evaluated_directly():
    from vbi.bridge import _SineShapes

    shapes = _SineShapes(10.0, np.array([0.3, 0.7]))
    assert not shapes.harmonic
    x = np.array([-1.0, 2.0, 9.5, 11.0])
    np.testing.assert_allclose(shapes(x), [[0, np.sin(0.6), np.sin(2.85), 0], [0, np.sin(1.4), np.sin(6.65), 0]],
                               rtol=0, atol=1e-15)  # fmt: skip


def test_static_deflection_is_the_modal_value_and_close_to_the_beam():
    case = Case()
    load = case.vehicle_mass * case.gravity
    modal = static_midspan_modal(case.span / 2, load, case.span, case.mass_per_length, case.omega_1, case.modes)
    assert case.static_deflection == pytest.approx(float(modal), rel=1e-12)
    assert simulate(case).static_deflection == pytest.approx(float(modal), rel=1e-12)
    rigidity = case.mass_per_length * case.omega_1**2 * case.span**4 / np.pi**4
    exact = static_midspan_beam(case.span / 2, load, case.span, rigidity)
    assert 1 - modal / exact == pytest.approx(0.0023, abs=0.0001)  # method.md: 0.23 %


def test_fft_convolution_equals_direct_summation_and_does_not_wrap():
    rng = np.random.default_rng(7)
    n, dt = 257, 0.01
    poles = np.array([-0.3 + 12j, -2.0 + 40j])
    kernel, start = exponential_kernels(poles, dt, n)
    bank = FilterBank(np.real(kernel)[:, None, :], np.real(start)[:, None, :])
    signal = rng.normal(size=(1, n))
    sharpened = signal.copy()
    sharpened[:, 1:-1] -= (signal[:, 2:] - 2 * signal[:, 1:-1] + signal[:, :-2]) / 12
    for mode in range(2):
        direct = np.convolve(np.real(kernel[mode]), sharpened[0])[:n] + np.real(start[mode]) * signal[0, 0]
        np.testing.assert_allclose(bank(signal)[mode], direct, atol=1e-12)
    late = np.zeros((1, n))
    late[0, -5:] = 1.0  # an input at the end must not reach the start
    assert np.all(bank(late)[:, : n - 6] == pytest.approx(0.0, abs=1e-14))


def test_exponential_kernels_integrate_a_linear_input_exactly():
    # e^{λt} driven by g(τ) = τ: x(t) = (e^{λt} − 1 − λt) / λ², for any step size.
    pole, dt, n = np.array([-0.5 + 30j]), 0.05, 40
    kernel, start = exponential_kernels(pole, dt, n)
    t = dt * np.arange(n)
    computed = np.convolve(kernel[0], t)[:n] + start[0] * t[0]
    exact = (np.exp(pole[0] * t) - 1 - pole[0] * t) / pole[0] ** 2
    np.testing.assert_allclose(computed, exact, atol=1e-13)


def test_tabulated_modes_reproduce_the_formula_bridge():
    case = Case(alpha=0.15)
    formula = case.crossing()
    stations = np.linspace(0, case.span, 81)
    table = ModalBridge.from_table(
        case.span,
        stations,
        formula.bridge.shape(stations),
        formula.bridge.frequencies,
        formula.bridge.damping,
        formula.bridge.modal_masses,
    )
    tabulated = Crossing(table, formula.vehicle, formula.profile, formula.speed)
    expected, got = simulate(case), simulate_crossing(tabulated)
    np.testing.assert_allclose(got.y_coupled, expected.y_coupled, atol=1e-4)
    assert got.std_error == pytest.approx(expected.std_error, abs=1e-5)


@pytest.mark.parametrize(
    "x, shapes, message",
    [
        ([0.0], [[0.0]], "at least 2 stations"),
        ([0.0, 20.0, 10.0], [[0, 1, 0]], "strictly increasing"),
        ([0.0, 20.0, 50.0], [[0, 1, 0]], "within the span"),
        ([0.0, 20.0, 40.0], [[0, 1]], "one column per station"),
        ([0.0, 20.0, 40.0], [[0, np.nan, 0]], "finite"),
    ],
    ids=["one-station", "unsorted", "beyond-span", "ragged", "nan"],
)
def test_bad_mode_tables_are_rejected(x, shapes, message):
    with pytest.raises(ValueError, match=message):
        ModalBridge.from_table(40.0, x, shapes, [20.0], [0.02], [240_000.0])


def test_bad_modal_properties_name_the_field():
    shape = ModalBridge.simply_supported(40, 12_000, 20, 0.02, 1).shape
    with pytest.raises(ValueError, match=r"frequencies\[0\] = -1"):
        ModalBridge(40.0, [-1.0], [0.02], [1.0], shape, shape)
    with pytest.raises(ValueError, match="one value per mode"):
        ModalBridge(40.0, [20.0, 80.0], [0.02], [1.0], shape, shape)


def test_a_wheel_off_the_span_loads_nothing():
    bridge = ModalBridge.simply_supported(40, 12_000, 20, 0.02, 3)
    vehicle = LumpedVehicle.sdof(50_000, 20, 0.1)
    grid = Crossing(bridge, vehicle, Smooth(), 20.0).grid()
    assert np.all(bridge.shape(np.array([-1.0, 40.5])) == 0)
    assert grid.dense_shapes(0)[:, 0, -1] == pytest.approx(0.0, abs=1e-12)  # at x = L
