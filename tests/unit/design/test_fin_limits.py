"""A fin thicker than the fin methods' range is warned about (issue 10 item 1: each
coefficient's validity range, refuse or warn loudly outside it). Before, a fin of
t/c = 0.32 gave a table without a word."""

from __future__ import annotations

import pytest

from sixdof.design.fin_limits import MAX_THICKNESS_RATIO, notes
from sixdof.design.geometry import VehicleGeometry
from sixdof.design.predict import predict


def _geometry(thickness_m: float) -> VehicleGeometry:
    # root 0.2, tip 0.1: MAC = (2/3)(0.3 - 0.02/0.3) = 0.155556 m (Barrowman's closed form)
    fin = {"count": 4, "root_chord_m": 0.2, "tip_chord_m": 0.1, "span_m": 0.1}
    fin |= {"sweep_m": 0.1, "root_le_station_m": 0.2, "thickness_m": thickness_m}
    return VehicleGeometry(
        nose={"shape": "von_karman", "length_m": 0.4, "diameter_m": 0.1},
        body=[{"kind": "tube", "length_m": 1.6, "diameter_m": 0.1}],
        fins=[fin],
    )


MAC = (2.0 / 3.0) * (0.3 - 0.02 / 0.3)


def test_the_limit_is_the_transonic_charts_edge() -> None:
    assert pytest.approx(0.14, abs=1e-15) == MAX_THICKNESS_RATIO  # Fig. 4.1.3.2-53A


def test_a_fin_past_the_limit_is_named_with_its_ratio() -> None:
    assert notes(_geometry(0.999 * MAX_THICKNESS_RATIO * MAC)) == []
    (line,) = notes(_geometry(0.05))
    assert line.startswith(f"fins[0]: thickness ratio t/c = {0.05 / MAC:.3g} (thickness_m = 0.05")
    assert "t/c <= 0.14" in line


def test_predict_warns_and_still_gives_the_table() -> None:
    with pytest.warns(UserWarning, match=r"fins\[0\]: thickness ratio t/c = 0\.321"):
        p = predict(_geometry(0.05), reference_point_m=0.9, mach=(0.5, 1.0), alpha_deg=(0.0,))
    assert any(w.startswith("fins[0]: thickness ratio") for w in p.warnings)
    assert len(p.aerodynamics["mach"]) == 2
