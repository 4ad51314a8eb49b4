"""A small side view of a vehicle, drawn as inline SVG from its axle positions and loads."""

from __future__ import annotations

import html

import numpy as np


def vehicle_svg(vehicle, width: int = 340, height: int = 90) -> str:
    """Wheels at the axle positions (the leading axle on the right, travelling right), a body over them,
    and each axle's static load in kN."""
    offsets = vehicle.axle_offsets
    length = max(float(offsets.max()), 1.0)
    margin = 30
    scale = (width - 2 * margin) / length
    x = width - margin - offsets * scale
    wheel_y, radius = height - 22, 9
    body_top = 18
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" role="img" '
             f'aria-label="{html.escape(vehicle.name)}">']  # fmt: skip
    left, right = float(x.min()) - 18, float(x.max()) + 18
    parts.append(f'<rect x="{left:.1f}" y="{body_top}" width="{right - left:.1f}" height="26" rx="4" '
                 'fill="#1f4e79" opacity="0.85"/>')  # fmt: skip
    for position, load in zip(x, vehicle.static_loads, strict=True):
        parts.append(f'<line x1="{position:.1f}" y1="{body_top + 26}" x2="{position:.1f}" y2="{wheel_y - radius}" '
                     'stroke="#555" stroke-width="2" stroke-dasharray="3,2"/>')  # fmt: skip
        parts.append(f'<circle cx="{position:.1f}" cy="{wheel_y}" r="{radius}" fill="#333"/>')
        parts.append(f'<text x="{position:.1f}" y="{height - 2}" font-size="10" text-anchor="middle">'
                     f"{load / 1000:.0f} kN</text>")  # fmt: skip
    parts.append(f'<line x1="0" y1="{wheel_y + radius}" x2="{width}" y2="{wheel_y + radius}" stroke="#999"/>')
    parts.append("</svg>")
    return "".join(parts)


def vehicle_table(vehicle, modes, peaks=None) -> str:
    """HTML: the vehicle's name, total weight, axle positions and loads, and its modes on rigid ground; with
    ``peaks`` (:meth:`core.results.Result.wheel_loads`), each axle's peak coupled load and its ratio to the static."""
    peaks = peaks or [None] * vehicle.wheels
    rows = "".join(
        f"<tr><td>{i + 1}</td><td>{x:.2f}</td><td>{p / 1000:.1f}</td>"
        + ("" if peak is None else f"<td>{peak['peak_coupled_kN']:.1f} (×{peak['ratio_coupled']:.3f})</td>")
        + "</tr>"
        for i, (x, p, peak) in enumerate(zip(vehicle.axle_offsets, vehicle.static_loads, peaks, strict=True))
    )
    listed = ", ".join(
        f"{m.frequency / (2 * np.pi):.2f} Hz (ζ {m.damping_ratio:.3f}, {100 * m.mass_share:.0f} % of mass)"
        for m in modes
    )
    peak_header = "" if peaks[0] is None else "<th>peak coupled load (kN)</th>"
    return (f"<p><b>{html.escape(vehicle.name)}</b>, scaled to the case. Weight <b>{vehicle.weight / 1000:.1f} kN</b>. "
            f"Modes on rigid ground: {listed}.</p>"
            '<table class="vbi-axles"><thead><tr><th>axle</th><th>position (m)</th><th>static load (kN)</th>'
            f"{peak_header}</tr></thead><tbody>{rows}</tbody></table>")  # fmt: skip
