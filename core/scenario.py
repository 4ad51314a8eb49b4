"""The physical scenario: a bridge, a vehicle, a road and a speed, in SI units.

A :class:`Scenario` is what an engineer describes; :class:`core.case.Case` is the paper's
non-dimensional description of the same problem. Each builds the other exactly
(:meth:`Scenario.case`, :meth:`core.case.Case.scenario`), and a scenario reports its α, γ, κ,
ζ_v, ζ_b and h_s (:meth:`Scenario.nondimensional`). For a multi-axle vehicle γ and ζ_v are those
of its body-bounce mode and κ is its total mass over M₁; for a continuous beam or a modes file,
M₁ is the first modal mass with the largest |φ₁| scaled to 1, and α = πV/(ω₁L) with L the whole
length (docs/beyond-the-paper.md).

A scenario round-trips through JSON and TOML with the same keys::

    [bridge]   span_m, spans_m (continuous, optional), mass_per_length_kg_per_m,
               first_frequency_hz, damping, modes, modes_file (a modes JSON object, optional)
    [vehicle]  model (a library name, or "file"), mass_kg, bounce_frequency_hz, bounce_damping,
               file (a vehicle-file object, with model = "file")
    [road]     step_height_m, exit_step_height_m (optional), roughness, seed, tyre_patch_m, approach_m,
               profile ({x_m: [...], height_m: [...]}, optional)
    speed_m_per_s, gravity_m_per_s2, response_point_m (optional)
"""

from __future__ import annotations

import json
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from .files import read_keyed
from .modes_file import ModeTable, read_modes
from .parameters import PARAMETERS
from .roughness import ProfileTable
from .validation import check_choice, check_number, known_keys
from .vehicle_file import VehicleSpec, spec_from_dict

MAX_BYTES = 10_000_000


@dataclass(frozen=True)
class Scenario:
    """A vehicle crossing a bridge, in physical terms; frozen and hashable.

    Attributes
    ----------
    span_m : float, the whole length L (m); the sum of ``spans_m`` for a continuous beam
    spans_m : tuple of float, the spans of a continuous beam (m); empty for one span
    mass_per_length_kg_per_m, first_frequency_hz, bridge_damping : the bridge's m, f₁ and ζ_b
    modes : int, bridge modes
    modes_table : ModeTable or None, the bridge's modes from a file (it sets span, f₁, modes and m)
    vehicle : str, a library model or "file"; vehicle_file : VehicleSpec or None
    vehicle_mass_kg, vehicle_frequency_hz, vehicle_damping : the vehicle's total mass and its
        body-bounce mode's frequency and damping ratio (the model is scaled to them)
    speed_m_per_s : V
    step_height_m : H_s, the rise at the bridge entry
    roughness, seed, tyre_patch_m, approach_m, measured_profile : the road beyond the step
    gravity_m_per_s2 : g
    response_point_m : where deflections are measured (m from the entry); None for midspan of the
        longest span (or the modes file's own point)
    effects, fatigue : tuple of str, the design effects (``KIND@X``) and the fatigue sections a run reports
    realisations : int, Monte Carlo realisations over the roughness (seeds ``seed`` on), 1 for one crossing
    method, tol : how the run is solved ("iterative" or "monolithic"; the iteration's tolerance, None for the
        default)
    """

    span_m: float
    mass_per_length_kg_per_m: float
    first_frequency_hz: float
    bridge_damping: float
    vehicle_mass_kg: float
    vehicle_frequency_hz: float
    vehicle_damping: float
    speed_m_per_s: float
    step_height_m: float = 0.0
    modes: int = 3
    spans_m: tuple[float, ...] = ()
    modes_table: ModeTable | None = None
    vehicle: str = "sdof"
    vehicle_file: VehicleSpec | None = None
    roughness: str = "none"
    seed: int = 0
    tyre_patch_m: float = 0.0
    approach_m: float = 0.0
    measured_profile: ProfileTable | None = None
    gravity_m_per_s2: float = 9.81
    response_point_m: float | None = None
    exit_step_height_m: float = 0.0
    effects: tuple[str, ...] = ()
    fatigue: tuple[str, ...] = ()
    realisations: int = 1
    method: str = "iterative"
    tol: float | None = None

    def case(self):
        """The non-dimensional :class:`core.case.Case` of this scenario (validated there)."""
        from .case import Case

        beyond = {"vehicle": self.vehicle, "roughness": self.roughness, "seed": self.seed,
                  "tyre_patch": self.tyre_patch_m, "approach": self.approach_m, "modes_table": self.modes_table,
                  "measured_profile": self.measured_profile, "vehicle_file": self.vehicle_file,
                  "response_point": self.response_point_m, "exit_step": self.exit_step_height_m}  # fmt: skip
        if len(self.spans_m) > 1:
            beyond["spans"] = tuple(self.spans_m)
        return Case.from_physical(
            span=sum(self.spans_m) if len(self.spans_m) > 1 else self.span_m,
            mass_per_length=self.mass_per_length_kg_per_m, bridge_frequency=self.first_frequency_hz,
            bridge_damping=self.bridge_damping, vehicle_mass=self.vehicle_mass_kg,
            vehicle_frequency=self.vehicle_frequency_hz, vehicle_damping=self.vehicle_damping,
            speed=self.speed_m_per_s, step_height=self.step_height_m, modes=self.modes,
            gravity=self.gravity_m_per_s2, **beyond,
        )  # fmt: skip

    def nondimensional(self) -> dict[str, float]:
        """α, γ, κ, ζ_v, ζ_b and h_s of this scenario (and the number of modes)."""
        return self.case().nondimensional()

    def replace(self, **changes) -> Scenario:
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        unknown = set(changes) - set(values)
        if unknown:
            raise ValueError(f"unknown scenario field(s) {', '.join(sorted(unknown))}")
        return Scenario(**{**values, **changes})

    def to_dict(self) -> dict:
        """The scenario's keys (see the module), for JSON or TOML."""
        bridge = {"span_m": self.span_m, "mass_per_length_kg_per_m": self.mass_per_length_kg_per_m,
                  "first_frequency_hz": self.first_frequency_hz, "damping": self.bridge_damping,
                  "modes": self.modes}  # fmt: skip
        if len(self.spans_m) > 1:
            bridge["spans_m"] = list(self.spans_m)
        if self.modes_table is not None:
            bridge["modes_file"] = _modes_dict(self.modes_table)
        vehicle = {"model": self.vehicle, "mass_kg": self.vehicle_mass_kg,
                   "bounce_frequency_hz": self.vehicle_frequency_hz,
                   "bounce_damping": self.vehicle_damping}  # fmt: skip
        if self.vehicle_file is not None:
            vehicle["file"] = self.vehicle_file.to_dict()
        road = {"step_height_m": self.step_height_m, "roughness": self.roughness, "seed": self.seed,
                "tyre_patch_m": self.tyre_patch_m, "approach_m": self.approach_m}  # fmt: skip
        if self.exit_step_height_m:
            road["exit_step_height_m"] = self.exit_step_height_m
        if self.measured_profile is not None:
            road["profile"] = {"x_m": list(self.measured_profile.x), "height_m": list(self.measured_profile.heights),
                               "name": self.measured_profile.name}  # fmt: skip
        data = {"bridge": bridge, "vehicle": vehicle, "road": road, "speed_m_per_s": self.speed_m_per_s,
                "gravity_m_per_s2": self.gravity_m_per_s2}  # fmt: skip
        if self.response_point_m is not None:
            data["response_point_m"] = self.response_point_m
        data.update({"effects": list(self.effects), "fatigue": list(self.fatigue), "realisations": self.realisations,
                     "method": self.method})  # fmt: skip
        if self.tol is not None:
            data["tol"] = self.tol
        return data

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2, ensure_ascii=False)

    def to_toml(self) -> str:
        return _toml(self.to_dict())


TOP_KEYS = ("bridge", "vehicle", "road", "speed_m_per_s", "gravity_m_per_s2", "response_point_m", "effects", "fatigue",
            "realisations", "method", "tol")  # fmt: skip
METHODS = ("iterative", "monolithic")
BRIDGE_KEYS = ("span_m", "spans_m", "mass_per_length_kg_per_m", "first_frequency_hz", "damping", "modes",
               "modes_file")  # fmt: skip
VEHICLE_KEYS = ("model", "mass_kg", "bounce_frequency_hz", "bounce_damping", "file")
ROAD_KEYS = ("step_height_m", "exit_step_height_m", "roughness", "seed", "tyre_patch_m", "approach_m", "profile")
PROFILE_KEYS = ("x_m", "height_m", "name")
MAX_PROFILE_POINTS = 200_000


def scenario_from_dict(data, label: str = "scenario") -> Scenario:
    """A :class:`Scenario` from its keys; a missing, unknown or mistyped key is one ValueError naming it.

    Numbers must be numbers (not text, lists or booleans), and counts whole numbers: ``"modes": 3.9`` is
    refused, not truncated to 3. Ranges are checked where the case is built (:meth:`Scenario.case`).
    """
    if not isinstance(data, dict):
        raise ValueError(f"{label}: expected an object with bridge, vehicle, road and speed_m_per_s")
    known_keys(label, "", data, TOP_KEYS)
    bridge, vehicle, road = (_section(label, data, name) for name in ("bridge", "vehicle", "road"))
    known_keys(label, "bridge.", bridge, BRIDGE_KEYS)
    known_keys(label, "vehicle.", vehicle, VEHICLE_KEYS)
    known_keys(label, "road.", road, ROAD_KEYS)
    modes_table = None
    if "modes_file" in bridge:
        if not isinstance(bridge["modes_file"], dict):
            raise ValueError(f"{label}: bridge.modes_file must be a modes JSON object")
        modes_table = read_modes(json.dumps(bridge["modes_file"]).encode(), name=f"{label}: bridge.modes_file")
    vehicle_file = None
    if "file" in vehicle:
        vehicle_file = spec_from_dict(vehicle["file"], f"{label}: vehicle.file")
    model = _text(label, "vehicle.model", vehicle, "model", "file" if vehicle_file else "sdof")
    return Scenario(
        span_m=_number(label, "bridge.", bridge, "span_m"),
        spans_m=_numbers(label, "bridge.spans_m", bridge.get("spans_m", []), 10),
        mass_per_length_kg_per_m=_number(label, "bridge.", bridge, "mass_per_length_kg_per_m"),
        first_frequency_hz=_number(label, "bridge.", bridge, "first_frequency_hz"),
        bridge_damping=_number(label, "bridge.", bridge, "damping"),
        modes=_integer(label, "bridge.", bridge, "modes", 3, PARAMETERS["modes"]),
        modes_table=modes_table,
        vehicle=model,
        vehicle_file=vehicle_file,
        vehicle_mass_kg=_number(label, "vehicle.", vehicle, "mass_kg"),
        vehicle_frequency_hz=_number(label, "vehicle.", vehicle, "bounce_frequency_hz"),
        vehicle_damping=_number(label, "vehicle.", vehicle, "bounce_damping"),
        speed_m_per_s=_number(label, "", data, "speed_m_per_s"),
        step_height_m=_number(label, "road.", road, "step_height_m", 0.0),
        exit_step_height_m=_number(label, "road.", road, "exit_step_height_m", 0.0),
        roughness=_text(label, "road.roughness", road, "roughness", "none"),
        seed=_integer(label, "road.", road, "seed", 0, PARAMETERS["seed"]),
        tyre_patch_m=_number(label, "road.", road, "tyre_patch_m", 0.0),
        approach_m=_number(label, "road.", road, "approach_m", 0.0),
        measured_profile=_profile(label, road["profile"]) if "profile" in road else None,
        gravity_m_per_s2=_number(label, "", data, "gravity_m_per_s2", 9.81),
        response_point_m=_number(label, "", data, "response_point_m", None),
        effects=_labels(label, "effects", data.get("effects", [])),
        fatigue=_labels(label, "fatigue", data.get("fatigue", [])),
        realisations=_integer(label, "", data, "realisations", 1, PARAMETERS["realisations"]),
        method=check_choice(f"{label}: method", _text(label, "method", data, "method", "iterative"), METHODS),
        tol=_number(label, "", data, "tol", None),
    )


def _labels(label: str, key: str, values) -> tuple[str, ...]:
    """Effects ``KIND@X`` as listed in a scenario: each parsed, so that a bad one is refused by name."""
    from .effects import parse_effects

    if not isinstance(values, list) or not all(isinstance(value, str) for value in values):
        raise ValueError(f"{label}: {key} must be a list of KIND@X, e.g. [\"moment@20\"]")
    try:
        return tuple(effect.label for effect in parse_effects(values))
    except ValueError as error:
        raise ValueError(f"{label}: {key}: {error}") from None


def _profile(label: str, given) -> ProfileTable:
    if not isinstance(given, dict) or {"x_m", "height_m"} - set(given):
        raise ValueError(f"{label}: road.profile needs x_m and height_m")
    known_keys(label, "road.profile.", given, PROFILE_KEYS)
    return ProfileTable(_numbers(label, "road.profile.x_m", given["x_m"], MAX_PROFILE_POINTS),
                        _numbers(label, "road.profile.height_m", given["height_m"], MAX_PROFILE_POINTS),
                        _text(label, "road.profile.name", given, "name", "measured profile")[:120])  # fmt: skip


_REQUIRED = object()


def _number(label: str, prefix: str, mapping: dict, key: str, default=_REQUIRED):
    """A finite number (an int or a float, not a boolean, text or list) at ``key``, or ``default``."""
    if key not in mapping:
        if default is _REQUIRED:
            raise ValueError(f"{label}: {prefix}{key} is missing")
        return default
    return _value(label, f"{prefix}{key}", mapping[key])


def _value(label: str, where: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{label}: {where} = {str(value)[:40]!r} is not a number")
    return check_number(f"{label}: {where}", value)


def _integer(label: str, prefix: str, mapping: dict, key: str, default: int, parameter) -> int:
    """A whole number at ``key`` in the parameter's range (``3.0`` passes; ``3.9`` and ``true`` do not)."""
    if key not in mapping:
        return default
    return parameter.check(mapping[key], f"{label}: {prefix}{key}")


def _text(label: str, where: str, mapping: dict, key: str, default: str) -> str:
    value = mapping.get(key, default)
    if not isinstance(value, str):
        raise ValueError(f"{label}: {where} = {str(value)[:40]!r} is not text")
    return value


def _numbers(label: str, where: str, values, most: int) -> tuple[float, ...]:
    if not isinstance(values, list):
        raise ValueError(f"{label}: {where} must be a list of numbers")
    if len(values) > most:
        raise ValueError(f"{label}: {where} has {len(values)} values; at most {most} are accepted")
    if all(type(value) in (int, float) for value in values):  # the common case, checked at once
        array = np.array(values, dtype=float)
        if np.all(np.isfinite(array)):
            return tuple(array.tolist())
    return tuple(_value(label, f"{where}[{i}]", value) for i, value in enumerate(values))


def read_scenario(source: str | Path | bytes, name: str | None = None) -> Scenario:
    """A scenario from a JSON or TOML file (a path or its bytes)."""
    label = name or ("scenario" if isinstance(source, bytes) else Path(source).name)
    return scenario_from_dict(read_keyed(source, "scenario", label, MAX_BYTES), label)


def _section(label, data, name) -> dict:
    section = data.get(name, {})
    if not isinstance(section, dict):
        raise ValueError(f"{label}: {name} must be a table of keys")
    return section


def _modes_dict(table: ModeTable) -> dict:
    modes = [{"frequency_hz": f, "modal_mass_kg": m, "shape": list(shape)}
             for f, m, shape in zip(table.frequencies, table.modal_masses, table.shapes, strict=True)]  # fmt: skip
    if table.damping is not None:
        for mode, damping in zip(modes, table.damping, strict=True):
            mode["damping"] = damping
    data = {"name": table.name, "span_m": table.span, "x_m": list(table.x), "modes": modes}
    if table.response_point is not None:
        data["response_point_m"] = table.response_point
    return data


def _toml(data: dict, prefix: str = "") -> str:
    """TOML for the scenario's nesting: tables, arrays of numbers, and arrays of tables."""
    scalars, tables, arrays = [], [], []
    for key, value in data.items():
        if value is None:
            continue
        if isinstance(value, dict):
            tables.append((key, value))
        elif isinstance(value, list) and value and all(isinstance(item, dict) for item in value):
            arrays.append((key, value))
        else:
            scalars.append(f"{key} = {_toml_value(value)}")
    text = "\n".join(scalars) + ("\n" if scalars else "")
    for key, value in tables:
        name = f"{prefix}{key}"
        text += f"\n[{name}]\n" + _toml(value, f"{name}.")
    for key, items in arrays:
        for item in items:
            name = f"{prefix}{key}"
            text += f"\n[[{name}]]\n" + _toml(item, f"{name}.")
    return text


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(item) for item in value) + "]"
    raise ValueError(f"cannot write {value!r} as TOML")
