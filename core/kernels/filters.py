"""The exact recursive filters: each mode of the bridge and each pole of the vehicle, sample by sample.

Every filter is a sum of first-order modes e^{λt} driven by a sampled input held linearly between samples
(:mod:`vbi.convolution`); its FFT convolution with the exactly integrated kernel equals, sample for sample,
the recursion

    u_0 = −h g_0,   u_{k+1} = a (u_k + b g_k),   z_k = h g_k + u_k,

with a = e^{λΔt}, h the kernel's head weight and b its body weight, on the sharpened input g. The recursion
costs O(samples) per mode with no padding and no transforms (tests/test_core/test_compiled.py checks it
against the FFT convolution). Its state u_k is all a filter carries from the past, so a pass can start
anywhere: the march solves a crossing a window at a time, each window entering with the states the one
before left.

A bridge's model is the tuple (shapes, shape_rates, start, point_shape, bridge, scales), a vehicle's
(vehicle, left, right, feed); the kernels take them whole.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .interrupt import interruptible


@njit(cache=True, nogil=True)
def _recursion(g_real, g_imag, lo, hi, a, h, b, u, z_real, z_imag, mark):
    """``z`` over [lo, hi) = the first-order-hold convolution of the complex samples ``g`` with e^{λt},
    a = e^{λΔt} (see above), in real arithmetic, entered with the state ``u`` (at lo = 0 the convolution
    starts, and ``u`` is not used). The samples are sharpened on the way, g − Δ²g / 12 inside the window
    (see :func:`vbi.convolution._sharpen`), which reads sample lo − 1. Returns the state on reaching
    sample ``mark`` (lo < mark ≤ hi)."""
    if lo == 0:
        u_real = -(h.real * g_real[0] - h.imag * g_imag[0])
        u_imag = -(h.real * g_imag[0] + h.imag * g_real[0])
    else:
        u_real, u_imag = u.real, u.imag
    marked = complex(u_real, u_imag)
    for k in range(lo, hi):
        x_real, x_imag = g_real[k], g_imag[k]
        if 0 < k < hi - 1:
            x_real -= (g_real[k + 1] - 2.0 * x_real + g_real[k - 1]) * (1.0 / 12.0)
            x_imag -= (g_imag[k + 1] - 2.0 * x_imag + g_imag[k - 1]) * (1.0 / 12.0)
        z_real[k] = h.real * x_real - h.imag * x_imag + u_real
        z_imag[k] = h.real * x_imag + h.imag * x_real + u_imag
        v_real = u_real + b.real * x_real - b.imag * x_imag
        v_imag = u_imag + b.real * x_imag + b.imag * x_real
        u_real, u_imag = a.real * v_real - a.imag * v_imag, a.real * v_imag + a.imag * v_real
        if k + 1 == mark:
            marked = complex(u_real, u_imag)
    return marked


@njit(cache=True, nogil=True)
def _vehicle_departure(deflection, rate, model, lo, hi, states, mark, marked, work, out):
    """The wheel loads' departure from static (W, samples [lo, hi)) when the surface under each tyre is
    lowered by ``deflection`` with ``rate`` (see :meth:`vbi.vehicle.RoadLoads.dynamic`), the poles
    entering with ``states`` and leaving theirs at ``mark`` in ``marked``. ``model`` is the vehicle's
    (vehicle, left, right, feed): ``vehicle`` holds the poles' e^{λΔt}, head and body weights (3, poles);
    each pole s is driven by Σ_i right[s, i] u_i and loads wheel o by Re(left[o, s] z_s); ``feed`` holds
    the feedthroughs of u and u̇ (2, W, W); ``work`` (4, n) takes a pole's input and output, real and
    imaginary parts."""
    vehicle, left, right, feed = model
    wheels = deflection.shape[0]
    first = max(lo - 1, 0)
    g_real, g_imag, z_real, z_imag = work[0], work[1], work[2], work[3]
    out[:, lo:hi] = 0.0
    for s in range(vehicle.shape[1]):
        g_real[first:hi] = 0.0
        g_imag[first:hi] = 0.0
        for i in range(wheels):
            weight_real, weight_imag = right[s, i].real, right[s, i].imag
            if weight_real == 0.0 and weight_imag == 0.0:  # another vehicle's wheel, in traffic (block-diagonal)
                continue
            for k in range(first, hi):
                g_real[k] += weight_real * deflection[i, k]
                g_imag[k] += weight_imag * deflection[i, k]
        marked[s] = _recursion(g_real, g_imag, lo, hi, vehicle[0, s], vehicle[1, s], vehicle[2, s], states[s], z_real,
                               z_imag, mark)  # fmt: skip
        for o in range(wheels):
            weight_real, weight_imag = left[o, s].real, left[o, s].imag
            if weight_real == 0.0 and weight_imag == 0.0:
                continue
            for k in range(lo, hi):
                out[o, k] += weight_real * z_real[k] - weight_imag * z_imag[k]
    for o in range(wheels):
        for i in range(wheels):
            d, c = feed[0, o, i], feed[1, o, i]
            if d != 0.0 or c != 0.0:
                for k in range(lo, hi):
                    out[o, k] += d * deflection[i, k] + c * rate[i, k]


@njit(cache=True, nogil=True)
def _from_the_start(start):
    """Whether every band starts at the grid's first sample."""
    for first in start:
        if first != 0:
            return False
    return True


@njit(cache=True, nogil=True)
def _modal_force(loads, shapes, start, inverse_mass, m, lo, hi, force):
    """g_m = Σ_l φ_m(x_l) P_l / M_m over samples [lo, hi), each wheel's shapes over its band from ``start``
    (:attr:`vbi.grid.Grid.band_start`; off it they are zero)."""
    wheels, width = loads.shape[0], shapes.shape[2]
    if width == loads.shape[1] and _from_the_start(start):  # every band the whole grid: sample by sample
        for k in range(lo, hi):
            total = 0.0
            for w in range(wheels):
                total += shapes[m, w, k] * loads[w, k]
            force[k] = total * inverse_mass
        return
    force[lo:hi] = 0.0  # wheel by wheel, each over its band: the same sums, in the same order
    for w in range(wheels):
        first = start[w]
        for k in range(max(lo, first), min(hi, first + width)):
            force[k] += shapes[m, w, k - first] * loads[w, k]
    for k in range(lo, hi):
        force[k] *= inverse_mass


@njit(cache=True, nogil=True)
def _modal_recursion(force, lo, hi, mode, inverse_damped, u, q, q_rate, mark):
    """A mode's q and q̇ over [lo, hi) under its modal ``force``: :func:`_recursion` of a real input,
    with q = Im(z)/ω_d and q̇ = Im(λz)/ω_d taken as it goes (it is the chain of dependent multiplications
    that sets the pace). ``mode`` holds λ, e^{λΔt} and the head and body weights; returns the state at
    ``mark``."""
    lam, a, h, b = mode[0], mode[1], mode[2], mode[3]
    if lam.imag < 0:
        return _overdamped_recursion(force, lo, hi, mode, inverse_damped, u, q, q_rate, mark)
    rate_real, rate_imag = lam.real * inverse_damped, lam.imag * inverse_damped
    if lo == 0:
        u_real, u_imag = -h.real * force[0], -h.imag * force[0]
    else:
        u_real, u_imag = u.real, u.imag
    marked = complex(u_real, u_imag)
    for k in range(lo, hi):
        g = force[k]
        if 0 < k < hi - 1:
            g -= (force[k + 1] - 2.0 * g + force[k - 1]) * (1.0 / 12.0)
        z_real, z_imag = h.real * g + u_real, h.imag * g + u_imag
        v_real, v_imag = u_real + b.real * g, u_imag + b.imag * g
        u_real, u_imag = a.real * v_real - a.imag * v_imag, a.real * v_imag + a.imag * v_real
        q[k] = z_imag * inverse_damped
        q_rate[k] = rate_real * z_imag + rate_imag * z_real
        if k + 1 == mark:
            marked = complex(u_real, u_imag)
    return marked


@njit(cache=True, nogil=True)
def _overdamped_recursion(force, lo, hi, mode, inverse_gap, u, q, q_rate, mark):
    """:func:`_modal_recursion` of an overdamped mode: its two real poles' recursions, packed as the real
    and imaginary parts of ``mode`` (its body weights multiplied by e^{λΔt}: alone, a fast pole's overflows)
    and of the state, with q = (z₁ − z₂)/(λ₁ − λ₂) and
    q̇ = (λ₁z₁ − λ₂z₂)/(λ₁ − λ₂)."""
    lam, a, h, b = mode[0], mode[1], mode[2], mode[3]
    if lo == 0:
        u_one, u_two = -h.real * force[0], -h.imag * force[0]
    else:
        u_one, u_two = u.real, u.imag
    marked = complex(u_one, u_two)
    for k in range(lo, hi):
        g = force[k]
        if 0 < k < hi - 1:
            g -= (force[k + 1] - 2.0 * g + force[k - 1]) * (1.0 / 12.0)
        z_one, z_two = h.real * g + u_one, h.imag * g + u_two
        u_one, u_two = a.real * u_one + b.real * g, a.imag * u_two + b.imag * g  # b holds e^{λΔt}·body
        q[k] = (z_one - z_two) * inverse_gap
        q_rate[k] = (lam.real * z_one - lam.imag * z_two) * inverse_gap
        if k + 1 == mark:
            marked = complex(u_one, u_two)
    return marked


@njit(cache=True, nogil=True)
def _bridge_response(loads, model, lo, hi, states, mark, marked, work, out):
    """Deflection under the wheels, its rate and at the response point over samples [lo, hi) (see
    :meth:`vbi.grid.Grid.bridge_response`) for wheel ``loads`` (W, n), the modes entering with
    ``states`` and leaving theirs at ``mark`` in ``marked``, into ``out`` = (under, under_rate, point).
    ``model`` is the bridge's (shapes, shape_rates, start, point_shape, bridge, scales): the shapes over each
    wheel's band from ``start`` (:attr:`vbi.grid.Grid.band_start`), ``bridge`` the modes' λ, e^{λΔt}, head
    and body weights (4, modes); ``scales`` 1/M_n and 1/ω_d (2, modes); ``work`` (3, n) takes a mode's
    force, q and q̇."""
    shapes, shape_rates, start, point_shape, bridge, scales = model
    under, under_rate, point = out
    modes, wheels, width = shapes.shape
    force, q, q_rate = work[0], work[1], work[2]
    under[:, lo:hi] = 0.0
    under_rate[:, lo:hi] = 0.0
    point[lo:hi] = 0.0
    for m in range(modes):
        _modal_force(loads, shapes, start, scales[0, m], m, max(lo - 1, 0), hi, force)
        marked[m] = _modal_recursion(force, lo, hi, bridge[:, m], scales[1, m], states[m], q, q_rate, mark)
        at = point_shape[m]
        for k in range(lo, hi):
            point[k] += at * q[k]
        for w in range(wheels):  # off its band a wheel's shapes are zero: nothing to add
            first = start[w]
            for k in range(max(lo, first), min(hi, first + width)):
                phi = shapes[m, w, k - first]
                under[w, k] += phi * q[k]
                under_rate[w, k] += shape_rates[m, w, k - first] * q[k] + phi * q_rate[k]


@interruptible
@njit(cache=True, nogil=True)
def vehicle_departures(deflection, rate, vehicle, left, right, feed):
    """:func:`_vehicle_departure` of each case of a batch, over the whole crossing: arrays with a leading case axis."""
    cases, wheels, n = deflection.shape
    out = np.empty((cases, wheels, n))
    work = np.empty((4, n))
    states = np.zeros(vehicle.shape[2], dtype=np.complex128)
    marked = np.empty(vehicle.shape[2], dtype=np.complex128)
    for c in range(cases):
        model = (vehicle[c], left[c], right[c], feed[c])
        _vehicle_departure(deflection[c], rate[c], model, 0, n, states, n, marked, work, out[c])
    return out


@interruptible
@njit(cache=True, nogil=True)
def modal_states(loads, shapes, start, bridge, scales):
    """Modal forces g_n (N/kg), coordinates q_n and rates (each (B, modes, n)) under wheel ``loads`` (B, W, n),
    the shapes (B, modes, W, width) over each wheel's band from ``start`` (B, W)."""
    cases, modes, n = shapes.shape[0], shapes.shape[1], loads.shape[2]
    forces, q, q_rate = np.empty((cases, modes, n)), np.empty((cases, modes, n)), np.empty((cases, modes, n))
    for c in range(cases):
        for m in range(modes):
            _modal_force(loads[c], shapes[c], start[c], scales[c, 0, m], m, 0, n, forces[c, m])
            _modal_recursion(forces[c, m], 0, n, bridge[c, :, m], scales[c, 1, m], 0j, q[c, m], q_rate[c, m], n)
    return forces, q, q_rate


@interruptible
@njit(cache=True, nogil=True)
def bridge_responses(loads, shapes, shape_rates, start, point_shape, bridge, scales):
    """:func:`_bridge_response` of each case of a batch, over the whole crossing: (B, W, n), (B, W, n) and (B, n)."""
    cases, modes, wheels, n = shapes.shape[0], shapes.shape[1], loads.shape[1], loads.shape[2]
    under, under_rate, point = np.empty((cases, wheels, n)), np.empty((cases, wheels, n)), np.empty((cases, n))
    work = np.empty((3, n))
    states, marked = np.zeros(modes, dtype=np.complex128), np.empty(modes, dtype=np.complex128)
    for c in range(cases):
        model = (shapes[c], shape_rates[c], start[c], point_shape[c], bridge[c], scales[c])
        _bridge_response(loads[c], model, 0, n, states, n, marked, work, (under[c], under_rate[c], point[c]))
    return under, under_rate, point


@interruptible
@njit(cache=True, nogil=True)
def free_effects(poles, amplitudes, counts, step, samples, weights):
    """The effects ``weights`` (E, modes) @ q of a bridge's free vibration q_n(t) = 2 Re(c_n e^{λ_n t}) (below
    critical damping), at t = step, 2 step, … (``samples`` of them): mode n only for its first ``counts[n]`` (it has
    faded after), each by the recurrence c e^{λt} · e^{λ step}, one complex product a sample, not an exponential."""
    effects = np.zeros((weights.shape[0], samples))
    for m in range(len(poles)):
        turn = np.exp(poles[m] * step)
        value = amplitudes[m]
        for k in range(min(counts[m], samples)):
            value *= turn
            q = 2.0 * value.real
            for e in range(weights.shape[0]):
                effects[e, k] += weights[e, m] * q
    return effects

