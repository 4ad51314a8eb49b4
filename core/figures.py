"""The paper's parametric study (Figs 6–10): σ_ε against γ in families.

Each figure varies one parameter over four values spanning the paper's Table 3
range, with the others at the Fig. 4 base case (α = 0.1, κ = 0.32,
ζ_v = 0.05, ζ_b = 0.02, smooth). The captions' exact family values are not in
our source, so these are our choice; docs/parametric-study.md compares the
results with the paper's statements.
"""

from __future__ import annotations

import numpy as np

GAMMA = np.linspace(0.25, 2.0, 71)

FIGURES = {
    "fig6": ("alpha", (0.05, 0.10, 0.15, 0.20), "speed parameter α"),
    "fig7": ("kappa", (0.16, 0.32, 0.48, 0.64), "mass ratio κ"),
    "fig8": ("zeta_v", (0.01, 0.05, 0.10, 0.20), "vehicle damping ζ_v"),
    "fig9": ("zeta_b", (0.01, 0.02, 0.03, 0.05), "bridge damping ζ_b"),
    "fig10": ("bump", (0.0, 2.5, 5.0, 10.0), "step height h_s"),
}
