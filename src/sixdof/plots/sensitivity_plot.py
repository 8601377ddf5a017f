"""Bar chart of the standardised regression coefficients of a campaign (which sampled
inputs move the impact point), read from the ``sensitivity`` block of its summary
(:func:`sixdof.dispersion.sensitivity.input_sensitivity`); it computes nothing itself."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

#: (summary output key, panel title)
PANELS = (("impact_x_m", "Range (downrange impact)"), ("impact_y_m", "Cross-range impact"))
MOST = 12


def plot_sensitivity(sensitivity: Mapping[str, Any], most: int = MOST) -> Figure:
    """Horizontal bars of SRC for the ``most`` largest inputs of range and cross-range,
    with each panel's R^2 in its title (SRC^2 adds up to R^2 for independent inputs)."""
    fig = Figure(figsize=(11.0, 0.35 * most + 1.6), layout="constrained")
    FigureCanvasAgg(fig)
    fig.suptitle("What moves the impact point: standardised regression coefficients (SRC)")
    for panel, (key, title) in zip(fig.subplots(1, 2), PANELS, strict=True):
        block = sensitivity.get(key) or {}
        rows = [r for r in block.get("inputs", []) if r["src"] is not None][:most]
        panel.grid(True, axis="x", alpha=0.3)
        panel.set_xlabel("SRC")
        if not rows:
            panel.set_title(title)
            panel.text(0.5, 0.5, "no sampled inputs", ha="center", va="center",
                       transform=panel.transAxes)  # fmt: skip
            continue
        src = np.array([r["src"] for r in rows])[::-1]
        names = [r["input"] for r in rows][::-1]
        colours = ["tab:red" if s > 0 else "tab:blue" for s in src]
        panel.barh(np.arange(len(src)), src, color=colours)
        panel.set_yticks(np.arange(len(src)), names, fontsize="small")
        panel.axvline(0.0, color="black", lw=0.8)
        r2 = block.get("r2")
        panel.set_title(f"{title}, R² = {r2:.3f}" if r2 is not None else title)
    return fig
