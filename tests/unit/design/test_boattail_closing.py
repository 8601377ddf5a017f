"""A boattail that closes almost to a point is warned about, naming its key and value
(issue 10: refuse or warn loudly outside each method's range). Before, aft_diameter_m =
1e-4 on a 0.1 m body gave a table without a word: the base pressure on a vanishing base
and TR 1328's march to the tip, where the tail lies inside its boundary layer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sixdof.design.boattail_limits import closing_notes
from sixdof.design.boattail_viscous import displacement_radius, momentum_area_at
from sixdof.design.geometry import VehicleGeometry
from sixdof.design.predict import MACH_GRID, predict

A_REF = math.pi * 0.1**2 / 4.0


def _geometry(aft_diameter_m: float) -> VehicleGeometry:
    fin = {"count": 4, "root_chord_m": 0.2, "tip_chord_m": 0.1, "span_m": 0.1}
    fin |= {"sweep_m": 0.1, "root_le_station_m": 0.5, "thickness_m": 0.004}
    tail = {"kind": "transition", "length_m": 0.2, "fore_diameter_m": 0.1}
    return VehicleGeometry(
        nose={"shape": "von_karman", "length_m": 0.4, "diameter_m": 0.1},
        body=[{"kind": "tube", "length_m": 1.4, "diameter_m": 0.1},
              tail | {"aft_diameter_m": aft_diameter_m}],
        fins=[fin],
    )  # fmt: skip


def _thinnest_displacement(aft_diameter_m: float) -> float:
    g, r1 = _geometry(aft_diameter_m), 0.5 * aft_diameter_m
    return min(
        displacement_radius(r1, momentum_area_at(g, 1, mc, A_REF), mc) - r1 for mc in MACH_GRID
    )


def test_a_tail_closing_to_a_point_is_named_with_its_key_and_value() -> None:
    (line,) = closing_notes(_geometry(1e-4), MACH_GRID, A_REF)
    assert line.startswith("body[1] (boattail): aft_diameter_m = 0.0001: the boattail closes")
    assert "inside the boundary layer's displacement thickness" in line
    assert "TR 1328" in line and "base pressure" in line


def test_the_limit_is_the_layer_displacement_at_the_end() -> None:
    """Warned exactly where the end radius is below the thinnest displacement thickness
    over the grid (found by bisection on the aft diameter, which the thickness varies
    with): a shallow boattail to 0.8 calibre is not."""
    assert closing_notes(_geometry(0.08), MACH_GRID, A_REF) == []
    lo, hi = 1e-4, 0.08
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if 0.5 * mid < _thinnest_displacement(mid) else (lo, mid)
    assert closing_notes(_geometry(0.999 * lo), MACH_GRID, A_REF) != []
    assert closing_notes(_geometry(1.001 * hi), MACH_GRID, A_REF) == []


def test_predict_warns_and_still_gives_a_finite_table() -> None:
    with pytest.warns(UserWarning, match=r"body\[1\] \(boattail\): aft_diameter_m = 0\.0001"):
        p = predict(_geometry(1e-4), reference_point_m=0.9, mach=(0.5, 2.0), alpha_deg=(0.0,))
    assert any(w.startswith("body[1] (boattail): aft_diameter_m") for w in p.warnings)
    assert all(math.isfinite(v) for v in p.aerodynamics["coefficients"]["cx0"])


def test_momentum_area_over_the_grid_at_once_is_the_per_mach_value() -> None:
    """``momentum_area_at`` on an array of Mach numbers (as ``closing_notes`` calls it, one
    call for the grid) is its per-Mach float at each, to round-off (1e-15 relative: the
    same elementwise operations)."""
    g = _geometry(0.05)
    at_once = momentum_area_at(g, 1, np.asarray(MACH_GRID), A_REF)
    for mc, area in zip(MACH_GRID, at_once, strict=True):
        assert area == pytest.approx(momentum_area_at(g, 1, mc, A_REF), rel=1e-15, abs=0)
