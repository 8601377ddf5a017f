"""The axisymmetric method of characteristics for a conical boattail
(design/boattail_characteristics.py, docs/aerodynamics.md §3): its planar limit, its net's
convergence, the inverse Prandtl-Meyer function, and the hook in the build-up
(``Methods.boattail = "characteristics"``, the default). Its check against Van Dyke's
second-order theory is in tests/validation/test_boattail_independent.py."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sixdof.design import boattail_viscous
from sixdof.design.boattail_characteristics import (
    NetError,
    boattail_cp_characteristics,
    characteristics_boattail_suction,
    mach_from_nu,
)
from sixdof.design.drag import (
    boattail_suction,
    expansion_pressure,
    prandtl_meyer,
    transition_drag,
)
from sixdof.design.geometry import VehicleGeometry
from sixdof.design.normal_force import Methods

INCH = 0.0254
D = 2.25 * INCH
A_REF = math.pi * D * D / 4.0


def _arcas(shape: str = "conical") -> VehicleGeometry:
    """The Arcas Robin's short fins-off body (verification/aero/cases.py), nose a tangent
    ogive here: 15 deg boattail of 1.757 in to 1.308 in behind 29.8 in of cylinder."""
    return VehicleGeometry(
        nose={"shape": "tangent_ogive", "length_m": 9.375 * INCH, "diameter_m": D},
        body=[
            {"kind": "tube", "length_m": 29.765 * INCH, "diameter_m": D},
            {
                "kind": "transition",
                "length_m": 1.757 * INCH,
                "fore_diameter_m": D,
                "aft_diameter_m": 1.308 * INCH,
                "shape": shape,
            },
        ],
        fins=[],
        roughness_m=2e-6,
        reynolds_per_m=9.8e6,
    )


@pytest.mark.parametrize("mach", [1.5, 2.5, 4.5])
@pytest.mark.parametrize("deg", [5.0, 15.0, 25.0])
def test_planar_limit_is_the_simple_wave(mach: float, deg: float) -> None:
    """On a body of radius 1e5 m the axisymmetric terms vanish and the flow behind the
    corner is a simple wave: the mean C_p is the Prandtl-Meyer expansion's
    (``drag.expansion_pressure``, bisection on the closed form) within 1e-5."""
    r0, length = 1e5, 0.3
    cp = boattail_cp_characteristics(mach, r0, r0 - length * math.tan(math.radians(deg)), length)
    assert cp == pytest.approx(expansion_pressure(mach, math.radians(deg)), abs=1e-5)


@pytest.mark.parametrize("mach", [1.2, 1.5, 2.3, 4.63])
def test_default_net_converged(mach: float) -> None:
    """The default net (8 fan waves, 40 lines) within 1e-3 of a 48 x 240 net on the Arcas
    Robin's boattail (1.125 to 0.654 in over 1.757 in), and the net's error falls as it is
    refined (second order in the spacing: 16 x 80 at least 2.5 times closer)."""
    args = (mach, 1.125, 0.654, 1.757)
    fine = boattail_cp_characteristics(*args, 48, 240)
    coarse, mid = boattail_cp_characteristics(*args), boattail_cp_characteristics(*args, 16, 80)
    assert abs(coarse / fine - 1.0) < 1e-3
    assert abs(mid - fine) * 2.5 < abs(coarse - fine) + 1e-12


def test_mach_from_nu_inverts_prandtl_meyer() -> None:
    """``mach_from_nu`` against the closed form nu(M): 1e-10 in M from M 1.01 to 8, from a
    poor first guess."""
    for m in np.linspace(1.01, 8.0, 40):
        assert mach_from_nu(prandtl_meyer(float(m)), guess=3.0) == pytest.approx(m, abs=1e-10)


def test_recompression_behind_the_corner() -> None:
    """Axisymmetric flow recompresses a converging boattail behind the corner's expansion:
    the mean suction is below the simple wave's and above zero, at M 1.5-4.63 (Arcas)."""
    for mach in (1.5, 2.3, 4.63):
        cp = boattail_cp_characteristics(mach, 1.125, 0.654, 1.757)
        assert expansion_pressure(mach, math.radians(15.0)) < cp < 0.0


def test_hook_in_the_build_up() -> None:
    """The default build-up's supersonic boattail term (M 1.2 on, the fade from M 1 done)
    is -C_p ring of the characteristics on the cone through the displacement body's end
    radii; without the layer, on the wall; a curved boattail keeps the second-order
    march; ``boattail = "second_order"`` gives the march (the former default)."""
    g, ring = _arcas(), 1.0 - (1.308 / 2.25) ** 2
    for mach in (1.2, 2.3, 3.96):
        a_theta = boattail_viscous.momentum_area_at(g, 1, mach, A_REF)
        r0, r1 = (
            boattail_viscous.displacement_radius(r, a_theta, mach)
            for r in (D / 2, 1.308 * INCH / 2)
        )
        want = -boattail_cp_characteristics(mach, r0, r1, 1.757 * INCH) * ring
        assert float(transition_drag(g, mach, A_REF)) == pytest.approx(want, rel=1e-12)
        bare = Methods(boattail_boundary_layer=False)
        wall = -boattail_cp_characteristics(mach, D / 2, 1.308 * INCH / 2, 1.757 * INCH) * ring
        assert float(transition_drag(g, mach, A_REF, bare)) == pytest.approx(wall, rel=1e-12)
        march = Methods(boattail="second_order")
        old = -boattail_viscous.displaced_boattail_suction(g, 1, mach, ring, A_REF)
        assert float(transition_drag(g, mach, A_REF, march)) == pytest.approx(old, rel=1e-12)
    curved = _arcas("tangent_ogive")
    got = characteristics_boattail_suction(curved, 1, 2.3, ring, A_REF, True)
    assert got == boattail_viscous.displaced_boattail_suction(curved, 1, 2.3, ring, A_REF)


def _cone(aft_cal: float, deg: float) -> VehicleGeometry:
    """The Arcas body with a conical boattail to ``aft_cal`` calibres at ``deg``."""
    g = _arcas()
    length = 0.5 * D * (1.0 - aft_cal) / math.tan(math.radians(deg))
    tail = g.body[1].model_copy(update={"length_m": length, "aft_diameter_m": aft_cal * D})
    return g.model_copy(update={"body": [g.body[0], tail]})


def test_falls_back_to_the_march() -> None:
    """Where the net does not hold, the build-up keeps TR 1328's march (with its vacuum
    limit, boattail_limits): a wall past 95 % of the largest supersonic turn (80 deg at
    M 4.5, limit 58.7 deg), on the wall and on the displacement body; and a net that
    folds (the wall, 15 deg to d_b/d 0.1 at M 1.2: the recompression toward the axis
    turns sonic, ``NetError``; the displacement body there is shallower and its net
    holds)."""
    g, ring = _cone(0.6, 80.0), 1.0 - 0.36
    got = characteristics_boattail_suction(g, 1, 4.5, ring, A_REF, True)
    assert got == boattail_viscous.displaced_boattail_suction(g, 1, 4.5, ring, A_REF)
    wall = characteristics_boattail_suction(g, 1, 4.5, ring, A_REF, False)
    assert wall == boattail_suction(g.body[1], 4.5, ring)
    g, ring = _cone(0.1, 15.0), 1.0 - 0.01
    r0, r1 = D / 2, 0.05 * D
    with pytest.raises(NetError):
        boattail_cp_characteristics(1.2, r0, r1, (r0 - r1) / math.tan(math.radians(15.0)))
    wall = characteristics_boattail_suction(g, 1, 1.2, ring, A_REF, False)
    assert wall == boattail_suction(g.body[1], 1.2, ring)
    assert -1.0 < characteristics_boattail_suction(g, 1, 1.2, ring, A_REF, True) < 0.0
