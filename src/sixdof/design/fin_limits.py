"""Where the fin methods stop holding for a fin's thickness.

The fin lift and drag methods are thin-fin theories: Barrowman's subsonic slope
(Diederich's planform formula), the supersonic Ackeret/Busemann strips and the linear
thickness drag (c_d ~ (t/c)^2) all take the section as a small disturbance, and the
transonic slope (``transonic_fin``, USAF DATCOM Figs. 4.1.3.2-53A/54A) reads charts that
stop at t/c = 14 %, holding a thicker fin at their edge. ``notes`` names each fin set
whose thickness over its mean aerodynamic chord is beyond that edge, for ``predict`` to
issue as a warning: the table is then an extrapolation (before, silently).
"""

from __future__ import annotations

from sixdof.design.geometry import VehicleGeometry
from sixdof.design.transonic_fin import FIG_53A_TC

#: Largest thickness ratio t/c (at the mean aerodynamic chord) of the transonic charts.
MAX_THICKNESS_RATIO = FIG_53A_TC[-1] / 100.0


def notes(g: VehicleGeometry) -> list[str]:
    """One line per fin set of ``g`` thicker than :data:`MAX_THICKNESS_RATIO` of its
    mean aerodynamic chord: the set, its t/c and the limit."""
    out: list[str] = []
    for i, fin in enumerate(g.fins):
        ratio = fin.thickness_m / fin.mac_m
        if ratio > MAX_THICKNESS_RATIO:
            out.append(
                f"fins[{i}]: thickness ratio t/c = {ratio:.3g} (thickness_m = "
                f"{fin.thickness_m:g} over the mean aerodynamic chord {fin.mac_m:.4g} m): "
                f"beyond the fin methods' range (t/c <= {MAX_THICKNESS_RATIO:g}: the DATCOM "
                "transonic charts stop there and are held at it; the subsonic and supersonic "
                "fin theories assume a thin fin); the fin lift and drag are extrapolated"
            )
    return out
