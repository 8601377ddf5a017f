"""Transonic body lift of a nose-cylinder(-boattail) by USAF DATCOM §4.2.1.1
(docs/aerodynamics.md §2.2; ``Methods(body_transonic="datcom")``).

USAF Stability and Control DATCOM (R. D. Finck, McDonnell Douglas for the Air Force
Flight Dynamics Laboratory, 1960, revised April 1978; a US Government work, public) gives
no transonic body chart: its transonic body lift is the subsonic value at M 0.6 faired
linearly in Mach into the supersonic value at M 1.4, which the USAF Digital DATCOM
(AFFDL-TR-79-3032, April 1979, approved for public release; routine TRSONI) computes as
C_N_a(M) = C_N_a(0.6) + (C_N_a(1.4) - C_N_a(0.6)) (M - 0.6)/0.8. The supersonic value is
read from two charts:

* Fig. 4.2.1.1-21A/B: C_N_a of ogive- and cone-cylinders (per rad, on the nose's base
  area) against beta/(l_N/d) and (l_A/d)/(l_N/d), l_A the cylinder's length;
* Fig. 4.2.1.1-22A: a boattail's increment, (Delta C_N_a)/(1 - (d_2/d_1)^2) against
  (l_BT/d_1)/beta; at beta -> 0 it is -2, slender-body theory's boattail.

The chart values below were read from the public Digital DATCOM Fortran (DIGITAL/datcom.f
of github.com/lkampoli/DATCOM, its DATA statements T4221A/D4221A, T4221B/D4221B,
T4222A/D4222A in routine SYPBOD), the program's digitisation of the manual's charts;
only the numbers (published chart data) are used, no code.

Here the subsonic end is sixdof's own (slender body, the boattail lifting: the Arcas
Robin's fins-off data at M 0.6-0.8 support it, Hopkins's body of DATCOM §4.2.1.1 does not,
docs §6.7), the supersonic end the charts at M 1.4, and the faired value is blended
(smoothstep) into the §2.2 supersonic body between M 1.2 and 1.5, so the table meets
slender-body theory at M 0.6 and §2.2 from M 1.5, continuously. Components: the nose
keeps 2 A_N/A_ref at its slender CP; the fairing's excess of the nose-cylinder chart over
2 (the cylinder's lift, which slender-body theory lacks) sits at the cylinder's
mid-length (no public CP chart holds for long cylinders near M 1: DATCOM's Fig.
4.2.2.1-23A puts it ahead of the nose there); the boattail's faired value at its slender
CP. Only for a nose, cylinders of its diameter and at most one boattail (the chart's
body; a curved boattail by its length and end diameters); other bodies keep the
theory.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from sixdof.design.geometry import BodyTube, Transition, VehicleGeometry
from sixdof.design.memo import per_body
from sixdof.design.transonic_fin import chart, interp

#: Mach numbers of DATCOM's transonic fairing (its subsonic and supersonic ends).
MACH_SUB, MACH_SUP = 0.6, 1.4
#: The faired value at full weight up to MACH_FULL, smoothstep into §2.2 by MACH_NONE.
MACH_FULL, MACH_NONE = 1.2, 1.5

# USAF DATCOM Fig. 4.2.1.1-21A, ogive-cylinder: C_N_a per rad on the nose's base area,
# rows (l_A/d)/(l_N/d), columns beta/(l_N/d). Digital DATCOM T4221A / D4221A.
_OGIVE_B = (0.0, 0.4, 0.6, 0.8, 1.0, 1.1, 1.25, 1.43, 1.667, 2.0, 10.0)
_OGIVE_A = (0.0, 0.4, 0.8, 1.2, 2.0, 3.0, 4.0, 5.0)
_OGIVE = (
    (2.25, 2.46, 2.42, 2.33, 2.21, 2.14, 2.07, 1.99, 1.91, 1.83, 1.43),
    (2.25, 2.63, 2.69, 2.71, 2.66, 2.61, 2.55, 2.48, 2.39, 2.30, 1.85),
    (2.25, 2.74, 2.87, 2.93, 2.93, 2.91, 2.87, 2.78, 2.68, 2.56, 1.96),
    (2.25, 2.78, 2.95, 3.04, 3.09, 3.08, 3.06, 2.96, 2.86, 2.71, 1.96),
    (2.25, 2.81, 3.01, 3.13, 3.25, 3.27, 3.25, 3.18, 3.06, 2.78, 1.38),
    (2.25, 2.83, 3.04, 3.19, 3.31, 3.33, 3.33, 3.26, 3.14, 2.87, 1.52),
    (2.25, 2.83, 3.04, 3.22, 3.34, 3.36, 3.35, 3.30, 3.18, 2.94, 1.74),
    (2.25, 2.83, 3.04, 3.22, 3.34, 3.36, 3.35, 3.30, 3.18, 2.94, 1.74),
)
# Fig. 4.2.1.1-21B, cone-cylinder, likewise (Digital DATCOM T4221B / D4221B).
_CONE_B = (0.0, 0.4, 0.6, 0.678, 0.8, 0.9, 1.0, 1.25, 2.0, 10.0)
_CONE_A = (0.0, 0.4, 0.8, 1.2, 2.0, 3.0, 4.0, 5.0)
_CONE = (
    (2.08, 1.96, 1.87, 1.84, 1.84, 1.85, 1.85, 1.85, 1.85, 1.85),
    (2.64, 2.59, 2.55, 2.53, 2.47, 2.42, 2.37, 2.35, 2.35, 2.43),
    (2.62, 2.77, 2.79, 2.80, 2.80, 2.80, 2.78, 2.76, 2.76, 2.77),
    (2.51, 2.84, 2.95, 2.98, 3.04, 3.07, 3.08, 3.04, 3.00, 2.94),
    (2.35, 2.86, 3.04, 3.10, 3.20, 3.24, 3.24, 3.28, 3.32, 3.43),
    (2.36, 2.90, 3.10, 3.18, 3.28, 3.30, 3.31, 3.38, 3.47, 3.62),
    (2.37, 2.92, 3.14, 3.25, 3.35, 3.36, 3.37, 3.47, 3.61, 3.80),
    (2.38, 2.95, 3.19, 3.33, 3.40, 3.41, 3.42, 3.56, 3.75, 3.98),
)
# Fig. 4.2.1.1-22A, boattail: Delta C_N_a / (1 - (d2/d1)^2) on the area of d1, against
# (l_BT/d1)/beta (Digital DATCOM T4222A / D4222A).
_BOATTAIL_X = (0.0, 0.5, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5)
_BOATTAIL = (0.0, -0.88, -1.44, -1.64, -1.80, -1.90, -1.97, -2.00)


def nose_cylinder_chart(kind: str, beta: float, fn: float, fa: float) -> float:
    """C_N_a (per rad, on the nose's base area) of Fig. 4.2.1.1-21A (``kind`` "ogive") or
    21B ("cone") at beta = sqrt(M^2 - 1), nose fineness ``fn`` = l_N/d and cylinder
    fineness ``fa`` = l_A/d; the chart's arguments held at its ends."""
    if kind == "cone":
        return chart(_CONE_B, _CONE_A, _CONE, beta / fn, fa / fn)
    return chart(_OGIVE_B, _OGIVE_A, _OGIVE, beta / fn, fa / fn)


def boattail_chart(beta: float, fb: float, d_ratio: float) -> float:
    """Delta C_N_a (per rad, on the area of the cylinder ahead) of a conical boattail of
    fineness ``fb`` = l_BT/d_1 and diameter ratio d_2/d_1 (Fig. 4.2.1.1-22A); beta -> 0
    gives slender-body theory's -2 (1 - (d2/d1)^2)."""
    x = fb / beta if beta > 0.0 else math.inf
    return interp(x, _BOATTAIL_X, _BOATTAIL) * (1.0 - d_ratio * d_ratio)


@per_body  # asked at every Mach number of a table; the same for every run that keeps the body
def chart_body(g: VehicleGeometry) -> dict[str, float] | None:
    """The chart parameters of the body, or None if it is not a nose, cylinders of the
    nose's diameter and at most one boattail: fn, fa, fb, d2/d1, the nose kind
    (1 for a cone), the cylinder's mid-station and the boattail's slender CP (m from
    the tip) and its slender C_N_a per rad on the nose's base area. A curved boattail
    enters the chart by its length and end diameters, as in Digital DATCOM (which reads
    no more of it); its slender CP is that of its own volume (``body_slender``)."""
    parts = list(g.body)
    d = g.nose_diameter_m
    n_tubes = 0
    while n_tubes < len(parts) and isinstance(parts[n_tubes], BodyTube):
        if abs(parts[n_tubes].diameter_m - d) > 1e-9 * d:  # type: ignore[union-attr]
            return None
        n_tubes += 1
    tail = parts[n_tubes:]
    if n_tubes == 0 or len(tail) > 1:
        return None
    x_nose = g.nose.length_m
    l_cyl = sum(p.length_m for p in parts[:n_tubes])
    out = {
        "fn": x_nose / d,
        "fa": l_cyl / d,
        "fb": 0.0,
        "d_ratio": 1.0,
        "cone": 1.0 if g.nose.shape == "conical" else 0.0,
        "x_cyl_mid_m": x_nose + 0.5 * l_cyl,
        "x_boattail_m": x_nose + l_cyl,
        "boattail_slender": 0.0,
    }
    if tail:
        bt = tail[0]
        if not isinstance(bt, Transition):
            return None
        if bt.fore_diameter_m != d or bt.aft_diameter_m >= d:
            return None
        k = bt.aft_diameter_m / d
        x1, x2 = x_nose + l_cyl, x_nose + l_cyl + bt.length_m
        a1, a2 = 1.0, k * k  # on the nose's base area
        if bt.shape == "conical":
            vol = (x2 - x1) * (1.0 + k + k * k) / 3.0
        else:
            vol = bt.volume_m3() / (math.pi * d * d / 4.0)
        out.update(
            fb=bt.length_m / d,
            d_ratio=k,
            x_boattail_m=(x2 * a2 - x1 * a1 - vol) / (a2 - a1),
            boattail_slender=2.0 * (a2 - a1),
        )
    return out


def chart_cn_alpha(p: dict[str, float], mach: float) -> tuple[float, float]:
    """(nose-cylinder, boattail) C_N_a per rad on the nose's base area of DATCOM's
    supersonic charts (Figs. 4.2.1.1-21A/B and -22A) at ``mach`` >= 1 for the body
    parameters ``p`` of ``chart_body``."""
    beta = math.sqrt(max(mach * mach - 1.0, 0.0))
    kind = "cone" if p["cone"] else "ogive"
    nc = nose_cylinder_chart(kind, beta, p["fn"], p["fa"])
    bt = boattail_chart(beta, p["fb"], p["d_ratio"]) if p["fb"] > 0.0 else 0.0
    return nc, bt


def mach_weight(mach: Any) -> Any:
    """Weight of the faired value against the theory: 0 up to M 0.6 (the fairing starts
    at the theory's own value there), 1 to M 1.2, smoothstep to 0 at M 1.5 (``mach`` a
    float or an array)."""
    mach = np.asarray(mach, dtype=float)
    u = np.clip((mach - MACH_FULL) / (MACH_NONE - MACH_FULL), 0.0, 1.0)
    w = 1.0 - u * u * (3.0 - 2.0 * u)
    return np.where((mach <= MACH_SUB) | (mach >= MACH_NONE), 0.0, w)[()]


@per_body  # the charts at M 1.4 hold for the whole table
def _supersonic_end(g: VehicleGeometry) -> tuple[float, float]:
    """(nose-cylinder, boattail) ``chart_cn_alpha`` at M 1.4 of a body that qualifies."""
    p = chart_body(g)
    assert p is not None
    return chart_cn_alpha(p, MACH_SUP)


def faired_body(g: VehicleGeometry, mach: Any) -> tuple[Any, Any, Any] | None:
    """(weight w, cylinder C_N_a, boattail C_N_a), per rad on the nose's base area, of
    DATCOM's transonic fairing at ``mach`` (a float or an array; the values likewise):
    t = (M - 0.6)/0.8 (held at 1 beyond M 1.4); cylinder t (C_21(1.4) - 2), the excess
    of the nose-cylinder chart over the nose's 2; boattail (1 - t) B_slender + t
    B_22(1.4). None where the body does not qualify; where w = 0 (the fairing does not
    apply) the theory is kept. The nose's own 2 is unchanged."""
    p = chart_body(g)
    if p is None:
        return None
    mach = np.asarray(mach, dtype=float)
    t = np.minimum((mach - MACH_SUB) / (MACH_SUP - MACH_SUB), 1.0)
    nc_sup, bt_sup = _supersonic_end(g)
    return (
        mach_weight(mach),
        (t * (nc_sup - 2.0))[()],
        ((1.0 - t) * p["boattail_slender"] + t * bt_sup)[()],
    )
