"""A study case in the paper's non-dimensional parameters (eq. 12, Table 3).

A :class:`Case` is a sprung-mass vehicle crossing a simply-supported bridge,
described by

=========  ===========================  ================  ===============
symbol     meaning                      definition        accepted range
=========  ===========================  ================  ===============
α          speed parameter              π V / (ω_1 L)     0 < α ≤ 2
γ          frequency ratio              ω_v / ω_1         0 < γ ≤ 10
κ          modal mass ratio             2 m_v / (m L)     0 < κ ≤ 10
ζ_v        vehicle damping ratio        c_v / (2 m_v ω_v) 0 ≤ ζ_v < 1
ζ_b        bridge damping (all modes)                     0 ≤ ζ_b < 1
h_s        step height at entry         H_s / y_st        0 ≤ h_s ≤ 100
=========  ===========================  ================  ===============

plus a reference bridge that turns them into physical quantities; results
divided by y_st against t/T_v do not depend on it. The default is the paper's
Fig. 4 case on the Pirton Lane bridge: L = 40 m, m = 12 000 kg/m,
ω_1 = 20 rad/s, three modes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from .bridge import ModalBridge
from .crossing import Crossing
from .profile import Smooth, Step
from .validation import check_integer, check_number
from .vehicle import LumpedVehicle

# name: (low, high, low_open, high_open)
RANGES = {
    "alpha": (0.0, 2.0, True, False),
    "gamma": (0.0, 10.0, True, False),
    "kappa": (0.0, 10.0, True, False),
    "zeta_v": (0.0, 1.0, False, True),
    "zeta_b": (0.0, 1.0, False, True),
    "bump": (0.0, 100.0, False, False),
    "span": (0.0, None, True, False),
    "mass_per_length": (0.0, None, True, False),
    "omega_1": (0.0, None, True, False),
    "gravity": (0.0, None, True, False),
}
MODES_RANGE = (1, 20)
NONDIMENSIONAL = ("alpha", "gamma", "kappa", "zeta_v", "zeta_b", "bump")


@dataclass(frozen=True)
class Case:
    """A sprung mass crossing a simply-supported bridge, in non-dimensional form.

    Attributes
    ----------
    alpha, gamma, kappa, zeta_v, zeta_b, bump : float
        The paper's parameters; see the module table for definitions and ranges.
    modes : int, number of bridge modes, 1 to 20
    span : float, reference span L (m)
    mass_per_length : float, reference m (kg/m)
    omega_1 : float, reference first natural frequency (rad/s)
    gravity : float, g (m/s²)
    """

    alpha: float = 0.1
    gamma: float = 1.0
    kappa: float = 0.32
    zeta_v: float = 0.05
    zeta_b: float = 0.02
    bump: float = 0.0
    modes: int = 3
    span: float = 40.0
    mass_per_length: float = 12_000.0
    omega_1: float = 20.0
    gravity: float = 9.81

    def __post_init__(self):
        for name, (low, high, low_open, high_open) in RANGES.items():
            value = check_number(name, getattr(self, name), low, high, low_open=low_open, high_open=high_open)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "modes", check_integer("modes", self.modes, *MODES_RANGE))

    @classmethod
    def from_physical(
        cls,
        *,
        span: float,
        mass_per_length: float,
        bridge_frequency: float,
        bridge_damping: float,
        vehicle_mass: float,
        vehicle_frequency: float,
        vehicle_damping: float,
        speed: float,
        step_height: float = 0.0,
        modes: int = 3,
        gravity: float = 9.81,
    ) -> Case:
        """Build a case from physical quantities in SI units.

        Parameters
        ----------
        span : float, L (m)
        mass_per_length : float, m (kg/m)
        bridge_frequency : float, first natural frequency f_1 (Hz)
        bridge_damping : float, ζ_b for every mode
        vehicle_mass : float, m_v (kg)
        vehicle_frequency : float, body-bounce frequency f_v (Hz)
        vehicle_damping : float, ζ_v
        speed : float, V (m/s)
        step_height : float, H_s (m), the rise at the bridge entry
        modes : int
        gravity : float, g (m/s²)
        """
        span = check_number("span", span, 0, low_open=True)
        mass_per_length = check_number("mass_per_length", mass_per_length, 0, low_open=True)
        bridge_frequency = check_number("bridge_frequency", bridge_frequency, 0, low_open=True)
        vehicle_mass = check_number("vehicle_mass", vehicle_mass, 0, low_open=True)
        vehicle_frequency = check_number("vehicle_frequency", vehicle_frequency, 0, low_open=True)
        speed = check_number("speed", speed, 0, low_open=True)
        step_height = check_number("step_height", step_height, 0)
        omega_1 = 2 * math.pi * bridge_frequency
        smooth = cls(
            alpha=math.pi * speed / (omega_1 * span),
            gamma=vehicle_frequency / bridge_frequency,
            kappa=2 * vehicle_mass / (mass_per_length * span),
            zeta_v=vehicle_damping,
            zeta_b=bridge_damping,
            bump=0.0,
            modes=modes,
            span=span,
            mass_per_length=mass_per_length,
            omega_1=omega_1,
            gravity=gravity,
        )
        bump = step_height / smooth.static_deflection
        check_number("step_height / static deflection (bump)", bump, *RANGES["bump"][:2])
        return smooth.replace(bump=bump)

    def replace(self, **changes) -> Case:
        """A copy with some fields changed (validated again)."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        unknown = set(changes) - set(values)
        if unknown:
            raise ValueError(f"unknown Case field(s): {', '.join(sorted(unknown))}; expected {', '.join(values)}")
        values.update(changes)
        return Case(**values)

    # Physical quantities implied by the parameters and the reference bridge.
    @property
    def speed(self) -> float:
        """V (m/s)."""
        return self.alpha * self.omega_1 * self.span / math.pi

    @property
    def vehicle_mass(self) -> float:
        """m_v (kg)."""
        return self.kappa * self.mass_per_length * self.span / 2

    @property
    def omega_v(self) -> float:
        """Body-bounce frequency ω_v (rad/s)."""
        return self.gamma * self.omega_1

    @property
    def crossing_time(self) -> float:
        """T_v = L / V (s)."""
        return self.span / self.speed

    @property
    def static_deflection(self) -> float:
        """y_st (m): static midspan deflection under m_v g, from the modal model."""
        bridge = self._bridge()
        loads = [[self.vehicle_mass * self.gravity]]
        return float(bridge.static_response(self.span / 2, [[self.span / 2]], loads)[0])

    @property
    def step_height(self) -> float:
        """H_s = h_s y_st (m)."""
        return self.bump * self.static_deflection

    def nondimensional(self) -> dict[str, float]:
        """The six non-dimensional parameters and the number of modes."""
        values = {name: getattr(self, name) for name in NONDIMENSIONAL}
        values["modes"] = self.modes
        return values

    def physical(self) -> dict[str, float]:
        """Physical quantities in SI units (plus Hz and km/h for convenience)."""
        return {
            "span_m": self.span,
            "mass_per_length_kg_per_m": self.mass_per_length,
            "bridge_frequency_hz": self.omega_1 / (2 * math.pi),
            "bridge_damping": self.zeta_b,
            "vehicle_mass_kg": self.vehicle_mass,
            "vehicle_frequency_hz": self.omega_v / (2 * math.pi),
            "vehicle_damping": self.zeta_v,
            "speed_m_per_s": self.speed,
            "speed_km_per_h": self.speed * 3.6,
            "step_height_m": self.step_height,
            "static_deflection_m": self.static_deflection,
            "crossing_time_s": self.crossing_time,
        }

    def _bridge(self) -> ModalBridge:
        return ModalBridge.simply_supported(self.span, self.mass_per_length, self.omega_1, self.zeta_b, self.modes)

    def crossing(self) -> Crossing:
        """The physical problem: bridge, vehicle, profile and speed."""
        vehicle = LumpedVehicle.sdof(self.vehicle_mass, self.omega_v, self.zeta_v, self.gravity)
        profile = Step(self.step_height) if self.bump > 0 else Smooth()
        return Crossing(self._bridge(), vehicle, profile, self.speed)
