"""The dashboard's one door into core: a cached solve keyed on primitive values."""

import panel as pn

from core import Case, simulate


@pn.cache(max_items=512)
def solve(
    alpha: float,
    gamma: float,
    kappa: float,
    zeta_v: float,
    zeta_b: float,
    bump: float,
    modes: int,
    method: str,
    tol: float,
    span: float,
    mass_per_length: float,
    omega_1: float,
):
    """Simulate one case; raises ValueError for inputs core rejects."""
    case = Case(
        alpha=alpha, gamma=gamma, kappa=kappa, zeta_v=zeta_v, zeta_b=zeta_b, bump=bump, modes=modes,
        span=span, mass_per_length=mass_per_length, omega_1=omega_1,
    )  # fmt: skip
    return simulate(case, method=method, tol=tol)
