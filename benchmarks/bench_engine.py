"""The solver engine against its targets (issue 12), every ratio against a baseline of the same run.

Run:  python benchmarks/bench_engine.py [--cases 100000]

Prints, for each row of the target table: the measured figure, its target, and where a
ratio is asked for, the baseline timed in this run. Peak memory is each solve's own peak
RSS in a fresh process (resource.getrusage), less that process's RSS before the solve.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from timing import median_seconds  # noqa: E402

from core import Case, monte_carlo, simulate  # noqa: E402
from core.sweep import sweep  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIG6 = {"alpha": [0.05, 0.10, 0.15, 0.20], "gamma": np.linspace(0.25, 2.0, 71)}


def six_parameter_grid(cases: int) -> dict:
    """A grid over all six parameters: 10 values of α, γ, κ and ζ_v, 5 of ζ_b, 2 of h_s (10⁵ cases),
    or fewer values of α for a smaller ``cases``."""
    alphas = max(1, min(10, cases // 10_000))
    return {
        "alpha": np.linspace(0.05, 0.2, alphas),
        "gamma": np.linspace(0.5, 2.0, 10),
        "kappa": np.linspace(0.16, 0.64, 10),
        "zeta_v": np.linspace(0.01, 0.2, 10),
        "zeta_b": np.linspace(0.01, 0.05, 5),
        "bump": [0.0, 5.0],
    }


def solve_ivp_fig4(case: Case) -> None:
    """The coupled and the uncoupled (initial-load) problem of a sprung mass, by DOP853 at rtol 1e-8."""
    modes = case.modes
    n = np.arange(1, modes + 1)
    omega, zeta, span, speed = n**2 * case.omega_1, case.zeta_b, case.span, case.speed
    modal_mass = case.mass_per_length * span / 2
    m_v = case.vehicle_mass
    k_v, c_v = m_v * case.omega_v**2, 2 * case.zeta_v * m_v * case.omega_v
    weight, height = m_v * case.gravity, case.step_height

    def rhs(t, state, coupled):
        q, q_dot, z, z_dot = state[:modes], state[modes : 2 * modes], state[-2], state[-1]
        x = speed * t
        on = 0.0 <= x <= span
        phi = np.sin(n * np.pi * x / span) if on else np.zeros(modes)
        phi_rate = speed * n * np.pi / span * np.cos(n * np.pi * x / span) if on else np.zeros(modes)
        u = height - (phi @ q if coupled else 0.0)
        u_dot = -(phi_rate @ q + phi @ q_dot) if coupled else 0.0
        force = k_v * (u - z) + c_v * (u_dot - z_dot)
        q_ddot = -(omega**2) * q - 2 * zeta * omega * q_dot + phi * (weight + force) / modal_mass
        return np.concatenate([q_dot, q_ddot, [z_dot, force / m_v]])

    start = np.zeros(2 * modes + 2)
    start[-1] = c_v * height / m_v
    for coupled in (True, False):
        solve_ivp(rhs, (0, case.crossing_time), start, method="DOP853", rtol=1e-8, atol=1e-14, args=(coupled,))


def peak_in_fresh_process(arguments: dict) -> dict:
    """Seconds and peak RSS growth (MB) of one simulate() call in a new interpreter."""
    script = f"""
import json, resource, time
from core import Case, simulate
case = Case(**{arguments["case"]!r})
simulate(Case(), method={arguments["method"]!r})  # load everything first: the baseline includes the libraries
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
start = time.perf_counter()
result = simulate(case, method={arguments["method"]!r})
seconds = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps(dict(seconds=seconds, growth_mb=(peak - before) / 1024, samples=len(result.t), route=result.route)))
"""
    done = subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True, text=True, check=True)
    return json.loads(done.stdout)


def row(what: str, figure: str, target: str) -> None:
    print(f"  {what:58s} {figure:>30s}   target {target}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=100_000, help="size of the six-parameter study")
    cases = parser.parse_args().cases

    fig4 = Case()
    ivp = median_seconds(lambda: solve_ivp_fig4(fig4), repeats=3)
    iterative = median_seconds(lambda: simulate(fig4), repeats=101)
    monolithic = median_seconds(lambda: simulate(fig4, method="monolithic"), repeats=101)
    print("Engine benchmark (medians; ratios against baselines timed in this run)\n")
    print(f"  baseline: solve_ivp DOP853 rtol 1e-8, coupled + uncoupled Fig. 4 case: {1e3 * ivp:.1f} ms\n")
    row("Fig. 4 case, iterative, default tolerance", f"{1e3 * iterative:.2f} ms, {ivp / iterative:.0f}x solve_ivp",
        "<= 1 ms; >= 250x")  # fmt: skip
    row("Fig. 4 case, monolithic", f"{1e3 * monolithic:.2f} ms", "<= 2 ms")

    fig6 = median_seconds(lambda: sweep(FIG6), repeats=5)
    row("Fig. 6 sweep, 284 cases, in-process sweep()", f"{fig6:.3f} s ({1e3 * fig6 / 284:.2f} ms/case)", "<= 0.1 s")

    three = median_seconds(lambda: simulate(fig4), repeats=21)
    twenty = median_seconds(lambda: simulate(fig4.replace(modes=20)), repeats=21)
    many = fig4.replace(modes=20)
    fine = simulate(many, tol=1e-9, time_step=many.crossing().default_time_step() / 8)
    accuracy = np.max(np.abs(simulate(many, tol=1e-9).y_coupled - np.interp(simulate(many).t, fine.t, fine.y_coupled)))
    row("20 modes against 3 modes, Fig. 4 case", f"{twenty / three:.2f}x ({1e3 * twenty:.2f} / {1e3 * three:.2f} ms)",
        "<= 4x")  # fmt: skip
    print(f"  {'':58s} (20 modes within {accuracy:.1e} y_st of an 8x finer step)")
    slow_case = fig4.replace(alpha=0.01)
    slow = median_seconds(lambda: simulate(slow_case), repeats=11)
    row("alpha = 0.01 against alpha = 0.1", f"{slow / three:.2f}x ({1e3 * slow:.1f} / {1e3 * three:.2f} ms)", "<= 10x")
    whole = median_seconds(lambda: simulate(slow_case, update="gmres"), repeats=11)
    marched, unmarched = simulate(slow_case), simulate(slow_case, update="gmres")
    print(f"  {'':58s} (marched: {marched.windows} windows, {marched.window_passes} passes, then "
          f"{marched.iterations} over the whole crossing; GMRES over the whole crossing alone: {1e3 * whole:.1f} ms, "
          f"{whole / three:.1f}x, {unmarched.iterations} passes)")

    for method in ("iterative", "monolithic"):
        measured = peak_in_fresh_process({"case": dict(vehicle="five-axle", modes=20, alpha=0.01), "method": method})
        row(f"five-axle, 20 modes, alpha = 0.01, {method}",
            f"{measured['seconds']:.2f} s, +{measured['growth_mb']:.0f} MB", "<= 2 s and <= 1 GB")  # fmt: skip

    rough = Case(vehicle="two-axle", span=60.0, spans=(18, 24, 18), roughness="C")
    monte_carlo(rough, 4)
    realisations = median_seconds(lambda: monte_carlo(rough, 100), repeats=3)
    row("100 class-C realisations, two-axle, 18-24-18 m", f"{realisations:.3f} s", "<= 0.5 s")

    grid = six_parameter_grid(cases)
    count = int(np.prod([len(axis) for axis in grid.values()]))
    start = time.perf_counter()
    table = sweep(grid)
    seconds = time.perf_counter() - start
    row(f"{count:,} cases over all six parameters, one process",
        f"{seconds:.1f} s ({1e3 * seconds / count:.2f} ms/case)", "<= 120 s")  # fmt: skip
    print(f"  {'':58s} ({int(table['converged'].sum()):,} of {count:,} converged)")


if __name__ == "__main__":
    main()
