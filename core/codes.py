"""What design codes allow for dynamic amplification: for comparison with the computed DAFs, not a code check.

Each allowance is written as a factor on the static effect (1 + IM, 1 + DLA, Δφ_fat), beside
the clause and edition it comes from. docs/effects.md says which values were checked against
the standards' own text.
"""

from __future__ import annotations

from dataclasses import dataclass

NOTE = "for comparison, not a code check"
EXPANSION_JOINT_REACH = 6.0  # m: EN 1991-2's Δφ_fat is 1 beyond this distance from a joint


@dataclass(frozen=True)
class Allowance:
    """A code's dynamic allowance, as a factor on the static effect."""

    code: str
    edition: str
    clause: str
    applies_to: str
    factor: float

    def summary(self) -> dict:
        return {"code": self.code, "edition": self.edition, "clause": self.clause, "applies_to": self.applies_to,
                "factor": self.factor}  # fmt: skip


def aashto() -> list[Allowance]:
    """AASHTO LRFD Table 3.6.2.1-1, dynamic load allowance IM."""
    edition, clause = "AASHTO LRFD Bridge Design Specifications, 9th edition (2020)", "Table 3.6.2.1-1"
    return [
        Allowance("AASHTO LRFD", edition, clause, "all other components, all other limit states (IM 33 %)", 1.33),
        Allowance("AASHTO LRFD", edition, clause, "fatigue and fracture limit state (IM 15 %)", 1.15),
        Allowance("AASHTO LRFD", edition, clause, "deck joints, all limit states (IM 75 %)", 1.75),
    ]


def csa(axles: int) -> Allowance:
    """CSA S6 dynamic load allowance by the number of the truck's axles in the loading."""
    allowance = 0.40 if axles == 1 else 0.30 if axles == 2 else 0.25
    counted = "one axle" if axles == 1 else "two axles" if axles == 2 else "three or more axles"
    return Allowance("CSA S6", "CSA S6:19, Canadian Highway Bridge Design Code", "clause 3.8.4.5.3",
                     f"{counted}, as this vehicle has (DLA {allowance:.2f})", 1 + allowance)  # fmt: skip


def eurocode_fatigue(distance: float) -> float:
    """EN 1991-2's additional amplification for fatigue near an expansion joint: 1.30 (1 − D/26) ≥ 1."""
    return max(1.0, 1.30 * (1 - distance / 26.0))


def allowances(axles: int, effects=(), span: float | None = None) -> dict:
    """The codes' allowances for a vehicle of ``axles`` axles, and EN 1991-2's fatigue factor at each
    effect's section, taking the expansion joints at the deck's ends (0 and ``span``)."""
    rows = [*aashto(), csa(axles)]
    for effect in effects:
        if effect.kind in ("acceleration", "deflection") or span is None:  # Δφ_fat amplifies internal forces
            continue
        distance = min(effect.x, span - effect.x)
        rows.append(Allowance("EN 1991-2", "EN 1991-2:2003", "4.6.1(6) and Fig. 4.7 (clause unverified here)",
                              f"{effect.label}: fatigue, section D = {distance:g} m from an expansion joint "
                              "at the deck's end", eurocode_fatigue(distance)))  # fmt: skip
    return {"note": NOTE, "allowances": [row.summary() for row in rows]}
