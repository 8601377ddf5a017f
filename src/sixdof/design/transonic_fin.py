"""Transonic fin lift-curve slope by USAF DATCOM's method for straight-tapered wings
(docs/aerodynamics.md §2.4; ``Methods(fin_transonic="datcom")``).

USAF Stability and Control DATCOM (D. E. Hoak et al., Air Force Flight Dynamics
Laboratory, 1960; revised 1978 by R. D. Finck, AFWAL-TR-83-3048), §4.1.3.2, transonic,
straight-tapered wings. For the two-fin wing of aspect ratio
A, thickness ratio t/c and half-chord sweep Lambda_c/2:

1. the force-break Mach number M_FB: M_FB0(t/c, A) of an unswept wing (Fig. 4.1.3.2-53A),
   raised for sweep to M_FB(Lambda_c/2, M_FB0) (Fig. 4.1.3.2-53B);
2. the slope at force break, C_La,FB = k(t/c, A) C_La,sub(M_FB) (Fig. 4.1.3.2-54A, k the
   empirical correction to the subsonic slope there);
3. C_La = (1 - a/c) C_La,FB at M_FB + 0.07 (Fig. 4.1.3.2-54B) and (1 - b/c) C_La,FB at
   M_FB + 0.14 (Fig. 4.1.3.2-54C, a function of t/c alone);
4. the subsonic slope at M_lo = min(0.75, M_FB - 0.1) and the supersonic one at
   M_hi = 1.4; a smooth curve faired through the five points.

Here the subsonic slope is the library's (Diederich, ``normal_force.fin_lift_slope_
subsonic``; DATCOM uses Helmbold's form, the same at beta = 1, whose sonic value is
below pi A / 2 for a swept wing) and the supersonic one the library's (Ackeret with the
tip-cone loss and Busemann's factor) at M_hi = max(1.4, beta A = 1.5), where that theory
holds. The fairing is a cubic Hermite curve (``fair``): the end slopes are those of the
two formulas, so C_La and its Mach derivative are continuous at M_lo and M_hi; the
interior slopes are the mean of the neighbouring secants, zero at a peak or a trough
(which, for slopes per degree, is what Digital DATCOM's fairing gives: its sample case 2
reads 0.02645 per degree at M 0.9 between its points, so does this curve).

Outside the charts: t/c and A are held at the charts' edges (t/c 0-14 %, A 0-8 for
Fig. 53A, A 1-8 for Figs. 54A/B), except that below A = 1, where Figs. 54A/B stop, k - 1,
a/c and b/c are taken to zero in proportion to A: slender-wing theory (R. T. Jones,
NACA TR 835) gives pi A / 2 whatever the Mach number as A -> 0, which the charts' own
A = 0 row of Fig. 53A (M_FB0 = 1 at any thickness) also says. This is the library's
extension, not DATCOM's.

Chart values: digitised in the public Digital DATCOM (the aircraft program, AFFDL-TR-79-
3032), routine TRSONI, DATA arrays T43A/D43A, T43B/D43B, T44A/D44A, T44B/D44B, T44C/D44C
of ``DIGITAL/datcom.f`` in github.com/lkampoli/DATCOM, commit 52d19e97b6e8c1a5f0eaae06b2
83271ce76e4df4; they are the printed figures' values (facts), transcribed below as
tables; no code was taken. Check: with Helmbold's slope and the section slope ratio of
Digital DATCOM's sample case 2 (its ``ex2.out``), the points here reproduce that
output's printed force-break Mach numbers and lift-slope table to its four digits
(tests/unit/design/test_transonic_fin.py).
"""

from __future__ import annotations

import bisect
import functools
import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from sixdof.design.geometry import FinSet
from sixdof.design.memo import per_shape

#: Fig. 4.1.3.2-53A: force-break Mach number of an unswept wing, M_FB0, against t/c (%)
#: (columns) for each aspect ratio (rows).
FIG_53A_TC = (0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0)
FIG_53A_A = (0.0, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0)
FIG_53A = (
    (1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0),
    (1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.98, 0.9),
    (1.0, 1.0, 1.0, 1.0, 1.0, 0.983, 0.89, 0.855),
    (1.0, 1.0, 1.0, 1.0, 0.939, 0.888, 0.857, 0.835),
    (1.0, 1.0, 0.958, 0.904, 0.869, 0.842, 0.82, 0.802),
    (1.0, 0.952, 0.908, 0.872, 0.842, 0.816, 0.80, 0.787),
    (1.0, 0.952, 0.908, 0.872, 0.842, 0.816, 0.80, 0.787),
)
#: Fig. 4.1.3.2-53B: force-break Mach number of the swept wing, M_FB, against the
#: half-chord sweep (deg, columns) for each M_FB0 (rows).
FIG_53B_SWEEP = (0.0, 10.0, 20.0, 30.0, 40.0, 60.0, 70.0, 90.0)
FIG_53B_MFB0 = (0.8, 0.85, 0.9, 0.95, 1.0)
FIG_53B = (
    (0.8, 0.807, 0.82, 0.841, 0.867, 0.918, 0.945, 1.0),
    (0.85, 0.855, 0.865, 0.88, 0.9, 0.938, 0.958, 1.0),
    (0.90, 0.903, 0.91, 0.92, 0.932, 0.958, 0.974, 1.0),
    (0.95, 0.952, 0.955, 0.96, 0.967, 0.98, 0.987, 1.0),
    (1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0),
)
#: Fig. 4.1.3.2-54A: correction k to the subsonic slope at M_FB, against t/c (%) for each
#: aspect ratio.
FIG_54A_TC = (0.0, 2.0, 4.0, 6.0, 8.0, 12.0, 14.0)
FIG_54A_A = (1.0, 2.0, 3.0, 4.0, 6.0, 8.0)
FIG_54A = (
    (1.09, 1.088, 1.056, 1.008, 0.962, 0.872, 0.828),
    (0.98, 1.088, 1.1, 1.05, 0.992, 0.882, 0.83),
    (0.85, 1.0, 1.075, 1.06, 1.005, 0.89, 0.835),
    (0.74, 0.9, 1.015, 1.07, 1.025, 0.895, 0.837),
    (1.15, 1.15, 1.15, 1.15, 1.07, 0.915, 0.915),
    (1.12, 1.12, 1.12, 1.12, 1.12, 0.94, 0.94),
)
#: Fig. 4.1.3.2-54B: a/c, the slope's fall (rise if negative) at M_FB + 0.07 as a fraction
#: of C_La,FB, against t/c (%) for each aspect ratio.
FIG_54B_TC = (0.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0)
FIG_54B_A = (1.0, 2.0, 3.0, 4.0, 6.0, 8.0)
FIG_54B = (
    (-0.14, -0.14, -0.14, -0.14, -0.14, 0.0, 0.44),
    (-0.07, -0.07, -0.07, -0.07, 0.0, 0.31, 0.64),
    (0.05, 0.05, 0.05, 0.06, 0.23, 0.49, 0.75),
    (0.06, 0.06, 0.06, 0.15, 0.35, 0.58, 0.79),
    (0.08, 0.08, 0.14, 0.29, 0.48, 0.66, 0.84),
    (0.09, 0.15, 0.24, 0.39, 0.555, 0.72, 0.89),
)
#: Fig. 4.1.3.2-54C: b/c, the same at M_FB + 0.14, against t/c (%).
FIG_54C_TC = (0.0, 2.0, 4.0, 6.0, 8.0, 16.0)
FIG_54C = (-0.04, 0.01, 0.075, 0.13, 0.15, 0.15)

#: the Mach steps of points 3 and the supersonic point's Mach number (DATCOM §4.1.3.2)
STEP_A, STEP_B, MACH_SUPERSONIC = 0.07, 0.14, 1.4


def interp(x: float, xs: Sequence[float], fs: Sequence[float]) -> float:
    """``np.interp(x, xs, fs)`` of one float, by the same operations as numpy's loop (bit
    for bit: the value at a node, else the segment's slope times x - xs[j] plus fs[j]),
    x held at the ends; without building arrays (a chart is read a few times per fin)."""
    x = min(max(x, xs[0]), xs[-1])
    j = bisect.bisect_right(xs, x) - 1
    if j >= len(xs) - 1 or xs[j] == x:
        return fs[min(j, len(xs) - 1)]
    return (fs[j + 1] - fs[j]) / (xs[j + 1] - xs[j]) * (x - xs[j]) + fs[j]


def chart(
    xs: tuple[float, ...],
    ys: tuple[float, ...],
    table: tuple[tuple[float, ...], ...],
    x: float,
    y: float,
) -> float:
    """Bilinear interpolation of ``table[row y][column x]``, x and y held at the grid's
    edges (charts are read, not extrapolated): ``interp`` in x along the two rows about
    y, then in y; every DATCOM chart of design/ is read with it (``transonic_body`` too)."""
    y = min(max(y, ys[0]), ys[-1])
    j = bisect.bisect_right(ys, y) - 1
    lo = interp(x, xs, table[min(j, len(ys) - 1)])
    if j >= len(ys) - 1 or ys[j] == y:
        return lo
    hi = interp(x, xs, table[j + 1])
    return (hi - lo) / (ys[j + 1] - ys[j]) * (y - ys[j]) + lo


def force_break_mach(t_c: float, aspect: float, sweep_c2_rad: float) -> tuple[float, float]:
    """(M_FB0, M_FB): Figs. 4.1.3.2-53A and 53B at t/c (fraction), A and Lambda_c/2 (rad)."""
    m0 = chart(FIG_53A_TC, FIG_53A_A, FIG_53A, 100.0 * t_c, aspect)
    sweep = math.degrees(abs(sweep_c2_rad))
    return m0, chart(FIG_53B_SWEEP, FIG_53B_MFB0, FIG_53B, sweep, m0)


def break_factors(t_c: float, aspect: float) -> tuple[float, float, float]:
    """(k, a/c, b/c) of Figs. 4.1.3.2-54A/B/C at t/c (fraction) and A; below A = 1 (where
    the charts stop) k - 1, a/c and b/c scale with A to the slender-wing limit at A = 0."""
    tc = 100.0 * t_c
    k = chart(FIG_54A_TC, FIG_54A_A, FIG_54A, tc, aspect)
    a_c = chart(FIG_54B_TC, FIG_54B_A, FIG_54B, tc, aspect)
    b_c = interp(tc, FIG_54C_TC, FIG_54C)
    w = min(max(aspect, 0.0), 1.0)
    return 1.0 + w * (k - 1.0), w * a_c, w * b_c


def datcom_points(
    t_c: float,
    aspect: float,
    sweep_c2_rad: float,
    subsonic: Callable[[float], float],
    mach_hi: float,
    supersonic: Callable[[float], float],
) -> tuple[np.ndarray, np.ndarray, float, float]:
    """(Mach numbers, slopes, slope d C_La/dM at the first, at the last) of the five
    points of DATCOM's transonic method (module docstring), ``subsonic`` and
    ``supersonic`` the slope (per rad) as functions of Mach number, the latter used at
    ``mach_hi``; the end derivatives by central differences (step 1e-4)."""
    _, m_fb = force_break_mach(t_c, aspect, sweep_c2_rad)
    k, a_c, b_c = break_factors(t_c, aspect)
    m_lo = min(0.75, m_fb - 0.1)
    c_fb = k * subsonic(m_fb)
    mach = np.array([m_lo, m_fb, m_fb + STEP_A, m_fb + STEP_B, mach_hi])
    cla = np.array(
        [subsonic(m_lo), c_fb, (1.0 - a_c) * c_fb, (1.0 - b_c) * c_fb, supersonic(mach_hi)]
    )
    h = 1e-4
    d_lo = (subsonic(m_lo + h) - subsonic(m_lo - h)) / (2.0 * h)
    d_hi = (supersonic(mach_hi + h) - supersonic(mach_hi - h)) / (2.0 * h)
    return mach, cla, d_lo, d_hi


def fair_slopes(mach: np.ndarray, cla: np.ndarray, d_lo: float, d_hi: float) -> np.ndarray:
    """Slopes d C_La/dM at the points of the fairing (``fair``): the given end slopes,
    inside the mean of the neighbouring secants, zero where they differ in sign (a peak)."""
    s = np.diff(cla) / np.diff(mach)
    inner = np.where(s[:-1] * s[1:] > 0.0, 0.5 * (s[:-1] + s[1:]), 0.0)
    return np.concatenate([[d_lo], inner, [d_hi]])


def hermite(knots: np.ndarray, values: np.ndarray, slopes: np.ndarray, at: Any) -> Any:
    """Cubic Hermite curve through (knots, values) with ``slopes`` there, at ``at`` (a float
    or an array; beyond the ends the end cubics continue), as scipy's
    ``CubicHermiteSpline`` computes it (its polynomial coefficients on each interval
    [k_j, k_j+1), the last closed, summed in the same order): the same floats without
    building the spline object at every call."""
    return _hermite_at((knots, values, slopes, *_hermite_coefficients(knots, values, slopes)), at)


def _hermite_coefficients(
    knots: np.ndarray, values: np.ndarray, slopes: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(quadratic, cubic) coefficients of each interval's cubic in s = M - k_j (scipy's)."""
    dx = np.diff(knots)
    secant = np.diff(values) / dx
    t = (slopes[:-1] + slopes[1:] - 2 * secant) / dx
    return (secant - slopes[:-1]) / dx - t, t / dx


def _hermite_at(curve: tuple[np.ndarray, ...], at: Any) -> Any:
    """``hermite`` from (knots, values, slopes, quadratic, cubic coefficients)."""
    knots, values, slopes, c2, c3 = curve
    at = np.asarray(at, dtype=float)
    j = np.clip(np.searchsorted(knots, at, side="right") - 1, 0, len(knots) - 2)
    s = at - knots[j]
    return (values[j] + slopes[j] * s + c2[j] * (s * s) + c3[j] * (s * s * s))[()]


def fair(mach: np.ndarray, cla: np.ndarray, d_lo: float, d_hi: float) -> Callable[[Any], Any]:
    """Cubic Hermite curve (``hermite``) through the points with the given end slopes;
    interior slopes the mean of the neighbouring secants, zero where they differ in sign
    (a peak): a function of Mach (a float or an array)."""
    return functools.partial(hermite, mach, cla, fair_slopes(mach, cla, d_lo, d_hi))


@per_shape  # a table asks for the slope of the same fin two or three times
def datcom_fairing(fin: FinSet, second_order: bool) -> tuple[np.ndarray, ...]:
    """The fin's fairing: (Mach numbers, slopes per rad, d C_La/dM) at its five points
    (``datcom_points`` with the library's subsonic and supersonic slopes, ``fair_slopes``)
    and its intervals' quadratic and cubic coefficients (``hermite``)."""
    from sixdof.design import normal_force as nf

    m_hi = max(MACH_SUPERSONIC, nf.supersonic_start_mach(fin))
    mach, cla, d_lo, d_hi = datcom_points(
        fin.thickness_m / fin.mac_m,
        fin.aspect_ratio,
        fin.midchord_sweep_rad,
        lambda m: float(nf.fin_lift_slope_subsonic(fin, m)),
        m_hi,
        lambda m: float(nf.fin_lift_slope_supersonic(fin, m, second_order)),
    )
    slopes = fair_slopes(mach, cla, d_lo, d_hi)
    return mach, cla, slopes, *_hermite_coefficients(mach, cla, slopes)


def fin_lift_slope_datcom(fin: FinSet, mach: Any, second_order: bool) -> Any:
    """Two-fin wing slope on its own area (per rad) with DATCOM's transonic fairing
    between M_lo and M_hi (module docstring); the library's subsonic formula below and its
    supersonic one (``second_order``: with Busemann's factor) above. ``mach`` a float or
    an array. t/c is the thickness over the mean aerodynamic chord."""
    from sixdof.design import normal_force as nf

    curve = datcom_fairing(fin, second_order)
    m_lo, m_hi = float(curve[0][0]), float(curve[0][-1])
    mach = np.asarray(mach, dtype=float)
    sub = nf.fin_lift_slope_subsonic(fin, np.minimum(mach, m_lo))
    sup = nf.fin_lift_slope_supersonic(fin, np.maximum(mach, m_hi), second_order)
    mid = _hermite_at(curve, np.clip(mach, m_lo, m_hi))
    return np.where(mach <= m_lo, sub, np.where(mach >= m_hi, sup, mid))[()]
