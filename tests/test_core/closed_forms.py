"""Independent reference solutions, written from textbooks, not from core/."""

import numpy as np


def moving_force_midspan(t, force, speed, span, mass_per_length, omega_1, zeta, modes):
    """Midspan deflection (m) of a damped simply-supported beam under a constant moving force."""
    n = np.arange(1, modes + 1)
    return np.sin(n * np.pi / 2) @ moving_force_modes(t, force, speed, span, mass_per_length, omega_1, zeta, n)


def moving_force_modes(t, force, speed, span, mass_per_length, omega_1, zeta, n):
    """Modal coordinates q_n(t) (len(n), len(t)) of a damped simply-supported beam, φ_n = sin(nπx/L),
    under a constant force moving from x = 0 at t = 0 (valid while it is on the span).

    Frýba, Vibration of Solids and Structures under Moving Loads (1972), ch. 1: each
    mode q_n obeys q̈ + 2ζω_n q̇ + ω_n² q = (2F/mL) sin(Ω_n t), Ω_n = nπV/L, from rest.
    """
    t = np.asarray(t, dtype=float)[None, :]
    n = np.asarray(n, dtype=float)[:, None]
    omega = n**2 * omega_1
    forcing = n * np.pi * speed / span
    omega_d = omega * np.sqrt(1 - zeta**2)
    amplitude = 2 * force / (mass_per_length * span)
    detuning = omega**2 - forcing**2
    denominator = detuning**2 + (2 * zeta * omega * forcing) ** 2
    steady = detuning * np.sin(forcing * t) - 2 * zeta * omega * forcing * np.cos(forcing * t)
    transient = np.exp(-zeta * omega * t) * (
        2 * zeta * omega * forcing * np.cos(omega_d * t)
        + forcing / omega_d * (2 * zeta**2 * omega**2 - detuning) * np.sin(omega_d * t)
    )
    return amplitude / denominator * (steady + transient)


def static_midspan_modal(position, force, span, mass_per_length, omega_1, modes):
    """Static midspan deflection (m) for a force at ``position``, by modal superposition."""
    position = np.asarray(position, dtype=float)
    n = np.arange(1, modes + 1).reshape(-1, *[1] * position.ndim)
    stiffness = mass_per_length * span / 2 * (n**2 * omega_1) ** 2
    return np.sum(np.sin(n * np.pi / 2) * np.sin(n * np.pi * position / span) * force / stiffness, axis=0)


def static_midspan_beam(position, force, span, flexural_rigidity):
    """Exact Euler–Bernoulli midspan deflection (m) for a force at ``position`` (Mohr)."""
    a = np.minimum(position, span - np.asarray(position))
    return force * a * (3 * span**2 - 4 * a**2) / (48 * flexural_rigidity)


def base_step_acceleration(t, height, omega, zeta):
    """z̈ of a sprung mass (spring and damper in parallel) whose base steps up by ``height`` at t = 0.

    z = H [1 − e^{−ζωt}(cos ω_d t − (ζω/ω_d) sin ω_d t)], which includes the damper
    impulse c H at the step (ż(0+) = 2ζωH).
    """
    a = zeta * omega
    omega_d = omega * np.sqrt(1 - zeta**2)
    return (
        -height
        * np.exp(-a * t)
        * ((3 * a**2 - omega_d**2) * np.cos(omega_d * t) + a * (3 * omega_d**2 - a**2) / omega_d * np.sin(omega_d * t))
    )


def sinusoid_error_std(ratio_1, beta, theta):
    """σ_ε of y₁ = Y_st + Y₁ sin ωt against y₂ = Y_st + Y₂ sin(ωt + θ) (paper, appendix)."""
    return ratio_1 * np.sqrt(0.5 * (1 + beta**2 - 2 * beta * np.cos(theta)))
