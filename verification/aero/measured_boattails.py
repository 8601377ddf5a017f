"""The supersonic boattail term against independent boattail data (docs/aerodynamics.md §6.7).

The Arcas Robin's fins-off forebody C_A misses above M 1.2 by about the share of the
boattail term that the data lack. This checks that term on boattails that are not the
Arcas Robin, so nothing here comes from the TN D-4013/4014 data:

* ``VAN_DYKE``: inviscid theory against inviscid theory. J. R. Jack, *Theoretical
  pressure distributions and wave drags for conical boattails*, NACA TN 2972, 1953,
  Fig. 3: Van Dyke's second-order theory for a conical boattail behind a semi-infinite
  cylinder, C_D on the cylinder's cross-section (read at each legible curve, +-0.001 at
  M 1.5, +-0.0007 at 2.5, +-0.0005 at 3.5 and 4.5). Against ``drag.boattail_recompression``
  on the wall (no layer) and against ``boattail_characteristics.boattail_cp_characteristics``
  (the method of characteristics, the default since this comparison).
* ``MEASURED``: measured boattail pressure drag (the boattail's surface only, jet off,
  alpha 0, on the cylinder's cross-section) behind a cylinder, with the boundary-layer
  thickness at the boattail's start the reports state (delta/d): Cortright & Schroeder,
  NACA RM E51F26, 1951 (M 1.91, figs. 29-30); de Moraes & Nowitzky, NACA RM L54C16, 1954
  (M 1.59, fig. 5(b); delta not stated, 0.1 d assumed); Compton, NASA TN D-6789, 1972
  (M 1.83 and 2.2, fig. 12, transition fixed); Moskowitz & Jack, NACA RM E54B11, 1954
  (M 3.12, fig. 4; delta not stated, 0.1 d assumed); Cubbage, NACA RM L57B21, 1957 (M 1.2
  and 1.28, figs. 7-9, delta about 0.2 d). Against the default build-up's boattail term
  (``drag.transition_drag``: the characteristics on the displacement body), and with
  ``Methods(boattail="second_order")`` (TR 1328's march, the former default), on a body
  whose run ahead gives that delta.

All values as read from the reports' figures by nrdptel/hpr-sim
(``validation/fixtures/aero/measured-boattails.json``, commit 6b8c285a, each with its
reading uncertainty; the Van Dyke rows are a subset, area ratios 0.25, 0.35, 0.5, 0.7).
US Government works. Run from the repository root:

    .venv/bin/python verification/aero/measured_boattails.py
"""

from __future__ import annotations

import math
from typing import NamedTuple

from scipy.optimize import brentq

from sixdof.design import boattail_viscous
from sixdof.design.boattail_characteristics import boattail_cp_characteristics
from sixdof.design.drag import boattail_recompression, transition_drag
from sixdof.design.geometry import VehicleGeometry
from sixdof.design.normal_force import Methods

#: (Mach, area ratio (d_b/d)^2, half angle deg, C_D) of Van Dyke's second-order theory
#: (NACA TN 2972 Fig. 3), C_D on the cylinder's cross-section.
VAN_DYKE: tuple[tuple[float, float, int, float], ...] = tuple(
    (m, a, t, c)
    for m, table in (
        (1.5, {0.25: {11: .1351, 9: .1036, 7: .0722},
               0.35: {11: .1279, 9: .0990, 7: .0697, 5: .0438},
               0.5: {11: .1104, 9: .0864, 7: .0633, 5: .0405, 3: .0191},
               0.7: {11: .0738, 9: .0595, 7: .0457, 5: .0305, 3: .0150}}),
        (2.5, {0.25: {11: .0749, 9: .0610, 7: .0449, 5: .0296},
               0.35: {11: .0684, 9: .0562, 7: .0422, 5: .0283, 3: .0137},
               0.5: {11: .0562, 9: .0467, 7: .0358, 5: .0244, 3: .0123},
               0.7: {11: .0359, 9: .0301, 7: .0235, 5: .0162, 3: .0085}}),
        (3.5, {0.25: {11: .0509, 9: .0425, 7: .0327, 5: .0230, 3: .0119},
               0.35: {11: .0457, 9: .0385, 7: .0300, 5: .0214, 3: .0113},
               0.5: {11: .0368, 9: .0313, 7: .0248, 5: .0179, 3: .0096},
               0.7: {11: .0231, 9: .0199, 7: .0159, 5: .0117, 3: .0065}}),
        (4.5, {0.25: {11: .0364, 9: .0310, 7: .0248, 5: .0184},
               0.35: {11: .0324, 9: .0277, 7: .0224, 5: .0167, 3: .0092},
               0.5: {11: .0257, 9: .0220, 7: .0181, 5: .0137}}),
    )
    for a, row in table.items()
    for t, c in row.items()
)  # fmt: skip


class Boattail(NamedTuple):
    """A measured conical boattail: length and base diameter in calibres, C_D on the
    cylinder's cross-section with its reading uncertainty, delta/d at its start."""

    source: str
    mach: float
    length_cal: float
    base_cal: float
    cd: float
    uncertainty: float
    delta_cal: float
    attached: bool = True


MEASURED: tuple[Boattail, ...] = (
    Boattail("Cortright RM E51F26", 1.91, 2.5, 0.506, 0.041, 0.001, 0.06),
    Boattail("Cortright RM E51F26", 1.91, 2.0, 0.506, 0.056, 0.001, 0.06),
    Boattail("Cortright RM E51F26", 1.91, 1.5, 0.506, 0.077, 0.001, 0.06),
    Boattail("Cortright RM E51F26", 1.91, 1.5, 0.704, 0.033, 0.001, 0.06),
    Boattail("Cortright RM E51F26", 1.91, 1.2, 0.704, 0.045, 0.001, 0.06),
    Boattail("Cortright RM E51F26", 1.91, 0.9, 0.704, 0.062, 0.001, 0.06),
    Boattail("de Moraes RM L54C16", 1.59, 1.92, 0.664, 0.034, 0.003, 0.1),
    Boattail("de Moraes RM L54C16", 1.59, 0.94, 0.669, 0.085, 0.005, 0.1),
    Boattail("Compton TN D-6789", 1.83, 1.0, 0.653, 0.085, 0.003, 0.1),
    Boattail("Compton TN D-6789", 2.2, 1.0, 0.653, 0.062, 0.003, 0.1),
    Boattail("Compton TN D-6789", 1.83, 0.8, 0.722, 0.070, 0.003, 0.1),
    Boattail("Compton TN D-6789", 2.2, 0.8, 0.722, 0.055, 0.003, 0.1),
    Boattail("Compton TN D-6789", 1.83, 0.6, 0.792, 0.059, 0.003, 0.1),
    Boattail("Compton TN D-6789", 2.2, 0.6, 0.792, 0.044, 0.003, 0.1),
    Boattail("Moskowitz RM E54B11", 3.12, 2.0, 0.5, 0.0383, 0.0005, 0.1),
    Boattail("Cubbage RM L57B21", 1.2, 1.53, 0.7, 0.062, 0.005, 0.2),
    Boattail("Cubbage RM L57B21", 1.28, 1.53, 0.7, 0.056, 0.005, 0.2),
    Boattail("Cubbage RM L57B21", 1.2, 1.07, 0.7, 0.093, 0.007, 0.2),
    Boattail("Cubbage RM L57B21", 1.28, 1.07, 0.7, 0.087, 0.006, 0.2),
    Boattail("Cubbage RM L57B21", 1.2, 0.26, 0.85, 0.120, 0.010, 0.2),
    Boattail("Cubbage RM L57B21", 1.2, 0.52, 0.7, 0.195, 0.005, 0.2),
    Boattail("Cubbage RM L57B21", 1.28, 0.52, 0.7, 0.176, 0.006, 0.2),
    Boattail("Cubbage RM L57B21", 1.2, 0.78, 0.55, 0.212, 0.018, 0.2),
    Boattail("Cubbage RM L57B21", 1.28, 0.78, 0.55, 0.203, 0.006, 0.2),
    Boattail("Cubbage RM L57B21", 1.2, 0.26, 0.7, 0.100, 0.010, 0.2, False),
    Boattail("Cubbage RM L57B21", 1.2, 0.39, 0.55, 0.150, 0.010, 0.2, False),
    Boattail("Cubbage RM L57B21", 1.2, 0.23, 0.55, 0.145, 0.010, 0.2, False),
)

D = 0.1  # m; only delta/d enters (the run is chosen to give it)
RE_PER_M = 1.35e7  # Cubbage's 3.4e6-4.8e6 per ft; with delta/d fixed it hardly matters


def half_angle_deg(length_cal: float, base_cal: float) -> float:
    """Half angle (deg) of a conical boattail from its length and base in calibres."""
    return math.degrees(math.atan(0.5 * (1.0 - base_cal) / length_cal))


def van_dyke_length_cal(area_ratio: float, half_angle: float) -> float:
    """Length in calibres of a conical boattail of area ratio (d_b/d)^2 and half angle."""
    return 0.5 * (1.0 - math.sqrt(area_ratio)) / math.tan(math.radians(half_angle))


def march_drag(mach: float, area_ratio: float, half_angle: float) -> float:
    """C_D on the cylinder's cross-section of ``drag.boattail_recompression`` on the wall
    of a conical boattail (no layer): -mean C_p times the aft-facing ring 1 - A_b/A."""
    r1 = 0.5 * math.sqrt(area_ratio)
    length = van_dyke_length_cal(area_ratio, half_angle)
    return -boattail_recompression(mach, (0.0, length), (0.5, r1)) * (1.0 - area_ratio)


def characteristics_drag(mach: float, area_ratio: float, half_angle: float) -> float:
    """As ``march_drag`` by the method of characteristics (``boattail_cp_characteristics``)."""
    r1 = 0.5 * math.sqrt(area_ratio)
    length = van_dyke_length_cal(area_ratio, half_angle)
    return -boattail_cp_characteristics(mach, 0.5, r1, length) * (1.0 - area_ratio)


def body(b: Boattail, run_cal: float) -> VehicleGeometry:
    """A 3-calibre tangent ogive and a cylinder to ``run_cal`` calibres, then ``b``."""
    return VehicleGeometry(
        nose={"shape": "tangent_ogive", "length_m": 3.0 * D, "diameter_m": D},
        body=[
            {"kind": "tube", "length_m": (run_cal - 3.0) * D, "diameter_m": D},
            {
                "kind": "transition",
                "length_m": b.length_cal * D,
                "fore_diameter_m": D,
                "aft_diameter_m": b.base_cal * D,
            },
        ],
        fins=[],
        roughness_m=1e-7,
        reynolds_per_m=RE_PER_M,
    )


def layer_thickness_cal(g: VehicleGeometry, mach: float) -> float:
    """delta/d of the build-up's layer at the boattail's start (the last body part):
    the 1/7-power profile's thickness for the momentum area of the run ahead
    (``boattail_viscous.momentum_area_at``), on the ring."""
    a_ref = math.pi * D * D / 4.0
    a_theta = boattail_viscous.momentum_area_at(g, len(g.body) - 1, mach, a_ref)
    _, _, th1, th2 = boattail_viscous.profile_moments(mach)
    b, c = 0.5 * D * th1, a_theta / (2.0 * math.pi)
    return 2.0 * c / (b + math.sqrt(b * b + 4.0 * th2 * c)) / D


def predicted(b: Boattail, m: Methods | None = None) -> float:
    """The build-up's boattail term (``drag.transition_drag``) for ``b`` on a body whose
    run gives the stated delta/d at the boattail's start."""
    run = brentq(lambda x: layer_thickness_cal(body(b, x), b.mach) - b.delta_cal, 3.2, 400.0)
    return float(transition_drag(body(b, run), b.mach, math.pi * D * D / 4.0, m or Methods()))


def main() -> None:
    march = Methods(boattail="second_order")
    print("| source | M | l/d | d_b/d | half angle | delta/d | measured | predicted | "
          "error | TR 1328 march | error | flow |")  # fmt: skip
    print("| --- " * 12 + "|")
    for b in MEASURED:
        p, q = predicted(b), predicted(b, march)
        print(
            f"| {b.source} | {b.mach:g} | {b.length_cal:g} | {b.base_cal:g} | "
            f"{half_angle_deg(b.length_cal, b.base_cal):.1f} | {b.delta_cal:g} | {b.cd:.4f} | "
            f"{p:.4f} | {p / b.cd - 1.0:+.0%} | {q:.4f} | {q / b.cd - 1.0:+.0%} | "
            f"{'attached' if b.attached else 'separated'} |"
        )
    print("\n| M | area ratio | half angle | l/d | Van Dyke (TN 2972) | characteristics | "
          "error | TR 1328 march | error |")  # fmt: skip
    print("| --- " * 9 + "|")
    for mach, ar, theta, cd in VAN_DYKE:
        c, p = characteristics_drag(mach, ar, theta), march_drag(mach, ar, theta)
        print(
            f"| {mach:g} | {ar:g} | {theta} | {van_dyke_length_cal(ar, theta):.2f} | "
            f"{cd:.4f} | {c:.4f} | {c / cd - 1.0:+.1%} | {p:.4f} | {p / cd - 1.0:+.1%} |"
        )


if __name__ == "__main__":
    main()
