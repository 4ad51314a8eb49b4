"""The ``vbi`` command line.

Exit status: 0 on success, 2 for invalid input or an unwritable output, 3 when
the coupling iteration did not converge (the results are still reported).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from . import __version__
from .case import Case
from .guideline import THRESHOLD
from .results import Result
from .simulate import DEFAULT_MAX_ITERATIONS, DEFAULT_TOL, METHODS, simulate

EXIT_INPUT, EXIT_NOT_CONVERGED = 2, 3
CASE_OPTIONS = {  # option: (Case field, help)
    "--alpha": ("alpha", "speed parameter α = πV/(ω₁L); 0 < α ≤ 2 (paper: 0.05–0.20)"),
    "--gamma": ("gamma", "frequency ratio γ = ω_v/ω₁; 0 < γ ≤ 10 (paper: 0.5–2)"),
    "--kappa": ("kappa", "modal mass ratio κ = 2m_v/(mL); 0 < κ ≤ 10 (paper: 0.16–0.64)"),
    "--zeta-v": ("zeta_v", "vehicle damping ratio ζ_v; 0 ≤ ζ_v < 1 (paper: 0.01–0.20)"),
    "--zeta-b": ("zeta_b", "bridge damping ratio ζ_b, all modes; 0 ≤ ζ_b < 1 (paper: 0.01–0.05)"),
    "--bump": ("bump", "step height at entry h_s = H_s/y_st; 0 ≤ h_s ≤ 100 (paper: 0–10)"),
}


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line, without the usage block."""

    def error(self, message):
        self.exit(EXIT_INPUT, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="vbi",
        description="VBI Explorer: dynamic interaction between heavy vehicles and highway bridges "
        "(Green & Cebon, Computers & Structures 62(2), 1997).",
    )
    parser.add_argument("--version", action="version", version=f"vbi-explorer {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    run = commands.add_parser(
        "run",
        help="simulate one crossing and report the error of ignoring interaction",
        description="Simulate a sprung-mass vehicle crossing a simply-supported bridge (default: the "
        "paper's Fig. 4 case on the Pirton Lane bridge) and report σ_ε and max|ε|.",
        epilog="Exit status: 0 success, 2 invalid input or unwritable --csv, 3 iteration did not converge.",
    )
    defaults = Case()
    for option, (field, text) in CASE_OPTIONS.items():
        run.add_argument(option, type=_number, default=getattr(defaults, field), help=f"{text} [default: %(default)g]")
    run.add_argument(
        "--modes", type=_integer, default=defaults.modes, help="number of bridge modes, 1–20 [default: %(default)s]"
    )
    run.add_argument("--method", choices=METHODS, default="iterative", help="coupling route [default: %(default)s]")
    run.add_argument(
        "--tol",
        type=_number,
        default=DEFAULT_TOL,
        help="iteration tolerance, 0 < tol < 1; the paper used 0.02 [default: %(default)g]",
    )
    run.add_argument(
        "--update", choices=("average", "anderson"), default="average", help="iteration update [default: %(default)s]"
    )
    run.add_argument(
        "--max-iterations",
        type=_integer,
        default=DEFAULT_MAX_ITERATIONS,
        help="iteration cap, 1–10000 [default: %(default)s]",
    )
    run.add_argument("--json", action="store_true", help="print one JSON object instead of a summary")
    run.add_argument(
        "--csv",
        type=Path,
        metavar="PATH",
        help="write the time histories: t (s), x (m), y_constant_force, y_initial, y_coupled, error "
        "(all ÷ y_st), P_initial and P_coupled (N)",
    )
    serve = commands.add_parser(
        "serve",
        help="start the interactive dashboard",
        description="Serve the dashboard with `panel serve`; open the printed address in a browser.",
    )
    serve.add_argument("--port", type=_integer, default=5006, help="port, 1–65535 [default: %(default)s]")
    serve.add_argument("--address", default="127.0.0.1", help="address to listen on [default: %(default)s]")
    serve.add_argument("--show", action="store_true", help="open a browser tab")
    return parser


def _serve(args) -> int:
    """Run `panel serve` on the dashboard; core itself imports nothing of Panel."""
    if not 1 <= args.port <= 65535:
        raise ValueError(f"port = {args.port} is out of range; expected an integer from 1 to 65535")
    spec = importlib.util.find_spec("dashboard")
    if spec is None or spec.origin is None:
        raise ValueError("the dashboard package is not installed; run: pip install -e .")
    app = Path(spec.origin).with_name("app.py")
    origin = f"{args.address}:{args.port}"
    command = [sys.executable, "-m", "panel", "serve", str(app), "--port", str(args.port),
               "--address", args.address, "--allow-websocket-origin", origin]  # fmt: skip
    if args.show:
        command.append("--show")
    print(f"VBI Explorer dashboard: http://{origin}/app  (Ctrl+C to stop)", flush=True)
    try:
        return subprocess.call(command)
    except KeyboardInterrupt:
        return 0


def write_csv(path: Path, columns: dict[str, np.ndarray]) -> None:
    """Write columns to ``path`` atomically: nothing is left behind on failure."""
    path = Path(path)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    try:
        with os.fdopen(handle, "w") as stream:
            stream.write(",".join(columns) + "\n")
            np.savetxt(stream, np.column_stack(list(columns.values())), delimiter=",", fmt="%.10g")
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def _percent(value: float) -> str:
    return f"{100 * value:.2f} %"


def format_summary(result: Result) -> str:
    """A short human-readable report of a result."""
    case = result.case
    phys = case.physical()
    verdict = "IMPORTANT" if result.interaction_important else "negligible"
    comparison = ">" if result.interaction_important else "≤"
    guide = result.guideline
    guide_says = "negligible" if guide.negligible else "important"
    agreement = "agrees" if result.guideline_agrees else "DISAGREES with the computed verdict"
    lines = [
        f"VBI Explorer {__version__}: Green & Cebon (1997), {result.method} solve",
        f"Case       α = {case.alpha:g}, γ = {case.gamma:g}, κ = {case.kappa:g}, ζ_v = {case.zeta_v:g}, "
        f"ζ_b = {case.zeta_b:g}, h_s = {case.bump:g}, {case.modes} modes",
        f"Physical   L = {phys['span_m']:g} m, m = {phys['mass_per_length_kg_per_m']:g} kg/m, "
        f"f₁ = {phys['bridge_frequency_hz']:.3g} Hz; m_v = {phys['vehicle_mass_kg'] / 1000:.3g} t, "
        f"f_v = {phys['vehicle_frequency_hz']:.3g} Hz, V = {phys['speed_m_per_s']:.3g} m/s "
        f"({phys['speed_km_per_h']:.3g} km/h), H_s = {1000 * phys['step_height_m']:.3g} mm",
        f"Error      σ_ε = {_percent(result.std_error)}, max|ε| = {_percent(result.max_error)}",
        f"Verdict    interaction is {verdict} (σ_ε {comparison} {_percent(THRESHOLD)})",
        f"Guideline  the paper's guideline says {guide_says} ({guide.reason}); it {agreement}",
        f"Amplify    max y/y_st: coupled {result.amplification_coupled:.4f}, "
        f"uncoupled {result.amplification_uncoupled:.4f}, constant force {result.amplification_constant_force:.4f}",
        f"Solve      {result.message}",
    ]
    if not guide.applies:
        lines.append("Caveat     the guideline's conditions are not met: " + "; ".join(guide.caveats))
    lines += [f"Warning    {text}" for text in result.warnings]
    return "\n".join(lines)


def _run(args) -> int:
    case = Case(**{field: getattr(args, field) for field, _ in CASE_OPTIONS.values()}, modes=args.modes)
    result = simulate(case, args.method, args.tol, max_iterations=args.max_iterations, update=args.update)
    if args.csv is not None:
        write_csv(args.csv, result.histories())
    if args.json:
        print(json.dumps({**result.summary(), "version": __version__}, indent=2, ensure_ascii=False))
    else:
        print(format_summary(result))
    return 0 if result.converged else EXIT_NOT_CONVERGED


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return _serve(args) if args.command == "serve" else _run(args)
    except ValueError as error:
        print(f"vbi {args.command}: error: {error}", file=sys.stderr)
    except OSError as error:
        print(f"vbi {args.command}: error: cannot write {args.csv}: {error.strerror or error}", file=sys.stderr)
    return EXIT_INPUT
