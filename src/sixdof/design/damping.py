"""Roll forcing and damping, pitch damping from geometry (docs/aerodynamics.md §4).

Rate derivatives multiply rate * d / (2 V) and are per radian (the sixdof convention).
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

from sixdof.design.geometry import FinSet, VehicleGeometry
from sixdof.design.memo import per_body, per_shape
from sixdof.design.normal_force import (
    NormalForce,
    body_pitch_rate_loads,
    busemann_factor,
    fin_lift_slope,
    fin_radius,
    supersonic_start_mach,
)


@per_shape  # asked at every Mach number of a table
def fin_span_integrals(g: VehicleGeometry, fin: FinSet) -> tuple[float, float]:
    """(int c(y) y dy, int c(y) y^2 dy) over one exposed fin, y from the body axis (m^3, m^4)."""
    r = fin_radius(g, fin)
    y = np.linspace(r, r + fin.span_m, 801)
    c = fin.chord_at((y - r) / fin.span_m)[1]
    return float(np.trapezoid(c * y, y)), float(np.trapezoid(c * y**2, y))


def roll_coefficients(
    g: VehicleGeometry,
    mach: Any,
    a_ref: float,
    d_ref: float,
    second_order: bool,
    roll: str = "strip",
    transonic: str = "bridge",
) -> tuple[Any, Any]:
    """(C_l0, C_lp) of the fin sets, summed. ``roll = "strip"``: fin strip theory
    (Barrowman 1967) at every Mach number (:func:`strip_roll`). ``"slender_sonic"``:
    the slender-body value of each set (:func:`slender_roll`, Adams & Dugan, NACA TR 1088)
    where it is the smaller, at M <= 1; strip theory from ``supersonic_start_mach``;
    linear in Mach between (the same bridge as the fin slope's, now from the sonic limit
    of roll rather than strip theory with the sonic slope pi A/2). ``transonic``: the
    fin slope's transonic method (``normal_force.fin_lift_slope``). ``mach`` a float or
    an array (the values are then arrays)."""
    cl0 = clp = 0.0
    for fin in g.fins:
        if roll == "strip":
            c0, cp = strip_roll(g, fin, mach, a_ref, d_ref, second_order, transonic)
        else:
            c0, cp = _sonic_bridge_roll(g, fin, mach, a_ref, d_ref, second_order, transonic)
        cl0, clp = cl0 + c0, clp + cp
    return cl0, clp


def strip_roll(
    g: VehicleGeometry,
    fin: FinSet,
    mach: Any,
    a_ref: float,
    d_ref: float,
    second_order: bool,
    transonic: str = "bridge",
) -> tuple[Any, Any]:
    """(C_l0, C_lp) of one fin set by strip theory with the three-dimensional slope
    a = C_L_a (``fin_lift_slope``): a strip at radius y sees p y / V, so
    C_lp = -2 N a int c y^2 dy / (A_ref d^2); a cant delta (> 0: positive roll) gives
    C_l0 = N a delta int c y dy / (A_ref d). The steady spin p d/(2V) = -C_l0/C_lp."""
    a = fin_lift_slope(fin, mach, second_order, transonic)
    return _strip_coefficients(fin, a, *fin_span_integrals(g, fin), a_ref, d_ref)


def _strip_coefficients(
    fin: FinSet, a: Any, i1: Any, i2: Any, a_ref: float, d_ref: float
) -> tuple[Any, Any]:
    """(C_l0, C_lp) of strip theory from the strips' slope ``a`` and the span integrals
    i1 = int c y dy, i2 = int c y^2 dy (:func:`strip_roll`)."""
    clp = -2.0 * fin.count * a * i2 / (a_ref * d_ref**2)
    return fin.count * a * math.radians(fin.cant_deg) * i1 / (a_ref * d_ref), clp


def tip_cone_loss(q: np.ndarray) -> np.ndarray:
    """Fraction of a chordwise strip's lift lost to a streamwise tip, q = beta y'/c (y' the
    strip's distance inboard of the tip, c its chord): inside the tip's Mach cone the
    load is (2/pi) asin sqrt(beta y'/x) of the two-dimensional one (x aft of the leading
    edge; Evvard, NACA TR 951, for a supersonic unswept leading edge), so the strip keeps
    1 - lambda, lambda = (2/pi) (acos sqrt q - sqrt(q (1 - q))) for q < 1, 0 beyond.
    Over the span it sums to c^2/(4 beta) per tip, the loss of (4/beta)(1 - 1/(2 beta A))."""
    q = np.clip(q, 0.0, 1.0)
    return (2.0 / math.pi) * (np.arccos(np.sqrt(q)) - np.sqrt(q * (1.0 - q)))


def strip_roll_tip_cone(
    g: VehicleGeometry, fin: FinSet, mach: Any, a_ref: float, d_ref: float, second_order: bool
) -> tuple[Any, Any]:
    """(C_l0, C_lp) of one fin set, supersonic: strip theory with the two-dimensional slope
    (4/beta, times ``busemann_factor`` when ``second_order``) and each strip's own tip loss
    (:func:`tip_cone_loss` at its local chord) in place of the panel's mean
    (1 - 1/(2 beta A)) spread uniformly: the loss sits at the tip, where a roll's moment
    arm y (cant) and incidence p y/V (damping) are largest. For a cant (uniform incidence)
    this is linear theory's load; for roll it omits the tip cone's response to the
    incidence gradient, which linear theory (Evvard) puts at a further 1-6 % of C_lp for
    the Basic Finner's fins at M 1.8-4.3 (tests/unit/design/test_roll_tip_cone.py).
    Integrals as :func:`strip_roll`, the root taken as a wall (no loss)."""
    beta = np.sqrt(np.asarray(mach, dtype=float) ** 2 - 1.0)
    a = 4.0 / beta * (busemann_factor(fin, mach) if second_order else 1.0)
    r = fin_radius(g, fin)
    y = np.linspace(r, r + fin.span_m, 801)
    c = fin.chord_at((y - r) / fin.span_m)[1]
    q = np.multiply.outer(beta, (r + fin.span_m - y) / np.maximum(c, 1e-12))
    keep = c * (1.0 - tip_cone_loss(q))
    i1, i2 = np.trapezoid(keep * y, y, axis=-1), np.trapezoid(keep * y**2, y, axis=-1)
    cl0, clp = _strip_coefficients(fin, a, i1, i2, a_ref, d_ref)
    return cl0[()], clp[()]


def _sonic_bridge_roll(
    g: VehicleGeometry,
    fin: FinSet,
    mach: Any,
    a_ref: float,
    d_ref: float,
    second_order: bool,
    transonic: str = "bridge",
) -> tuple[Any, Any]:
    """``roll_coefficients`` with ``roll = "slender_sonic"`` for one fin set: at M <= 1
    the smaller in magnitude of strip theory and slender-body theory (both are upper
    limits of the lifting-surface value: strip theory for low, slender theory for high
    aspect ratio), componentwise; from ``supersonic_start_mach`` strip theory with each
    strip's own tip-Mach-cone loss (:func:`strip_roll_tip_cone`); between, linear in Mach
    from the M = 1 value."""
    m_sup = supersonic_start_mach(fin)
    mach = np.asarray(mach, dtype=float)
    slender = slender_roll(g, fin, a_ref, d_ref)
    strip = strip_roll(g, fin, np.minimum(mach, 1.0), a_ref, d_ref, second_order, transonic)
    # every Mach number held at m_sup or above, and m_sup itself, in one call
    at = np.append(np.maximum(mach, m_sup), m_sup)
    both = strip_roll_tip_cone(g, fin, at, a_ref, d_ref, second_order)
    full = [v[:-1].reshape(mach.shape) for v in both]
    high = [v[-1] for v in both]
    w = (mach - 1.0) / (m_sup - 1.0)
    out = []
    for a, b, hi, sup in zip(strip, slender, high, full, strict=True):
        low = np.where(np.abs(b) < np.abs(a), b, a)
        bridge = low + w * (hi - low)
        out.append(np.where(mach <= 1.0, low, np.where(mach >= m_sup, sup, bridge))[()])
    return out[0], out[1]


def slender_roll(
    g: VehicleGeometry, fin: FinSet, a_ref: float, d_ref: float
) -> tuple[float, float]:
    """(C_l0, C_lp) of one fin set on the body by slender-body theory (Adams & Dugan,
    NACA TR 1088, 1952; Nielsen, "Missile Aerodynamics", ch. 6): the rolling moment is
    -rho V times the angular impulse of the cross-flow at the fins' trailing edge,
    L = -rho V p I for a roll rate (I the added roll inertia per unit density of the
    section: N fins from the body radius a to the tip radius s) and L = rho V^2 delta J
    for a cant delta. So C_lp = -4 I/(A_ref d^2), C_l0 = 2 J delta/(A_ref d)
    (``slender_roll_integrals``). Mach-independent: the limit of linear theory as
    beta (s - a)/c -> 0, M -> 1."""
    r = fin_radius(g, fin)
    a_te = float(g.radius_at(g.total_length_m - fin.root_le_station_m + fin.root_chord_m)[0])
    i_roll, j_cant = slender_roll_integrals(fin.count, a_te, r + fin.span_m)
    clp = -4.0 * i_roll / (a_ref * d_ref**2)
    return 2.0 * j_cant * math.radians(fin.cant_deg) / (a_ref * d_ref), clp


@functools.lru_cache(maxsize=256)
def slender_roll_integrals(count: int, a: float, s: float, n: int = 1 << 12) -> tuple[float, float]:
    """(I, J) of N = ``count`` thin fins equally spaced from radius a to s on a circular
    body of radius a (m^4, m^3). The flow is N-fold symmetric, so one fin's sector maps by
    v = z^N onto the exterior of the circle |v| = a^N with the slit [a^N, s^N]; then
    v' = v + a^(2N)/v onto the exterior of the slit [-2 a^N, P], P = s^N + a^(2N)/s^N,
    and v' = c + R (tau + 1/tau), c = (P - 2 a^N)/2, R = (P + 2 a^N)/4, onto the exterior
    of the unit circle tau = e^(i theta). A rotation has the boundary stream function
    psi = |z|^2/2 (+ const), a cant of the fins psi = |z| (per unit V delta). With
    psi = sum f_k e^(ik theta) on the circle, W = sum_k 2i conj(f_k) tau^-k (k >= 1), and
    the energy integral over the N sectors is N 4 pi sum_k k f_k conj(g_k): I from the
    rotation with itself, J from the rotation with the cant (Green's reciprocity).
    Checks: a plate (N = 2, a = 0) gives pi s^4/8 (Lamb; C_lp = -pi A/32 of a slender
    delta, Ribner NACA TN 1423), a cruciform 2 s^4/pi (16/pi^2 times the plate's)."""
    if s <= a:
        return 0.0, 0.0
    a_n = a**count
    big_p = s**count + a_n * a_n / s**count
    c, big_r = 0.5 * (big_p - 2.0 * a_n), 0.25 * (big_p + 2.0 * a_n)
    vp = c + 2.0 * big_r * np.cos(2.0 * np.pi * np.arange(n) / n)
    # |v| on the boundary: a^N on the body, the root of v + a^2N / v = v' on the fin
    on_fin = vp > 2.0 * a_n
    mod = np.full(n, a_n)
    mod[on_fin] = 0.5 * (vp[on_fin] + np.sqrt(vp[on_fin] ** 2 - 4.0 * a_n * a_n))
    rz = mod ** (1.0 / count)
    f_rot = np.fft.rfft(0.5 * rz * rz)[1:] / n
    f_cant = np.fft.rfft(rz)[1:] / n
    k = np.arange(1, len(f_rot) + 1)
    scale = count * 4.0 * math.pi
    i_roll = scale * float(np.sum(k * np.abs(f_rot) ** 2))
    j_cant = scale * float(np.sum(k * np.real(f_cant * np.conj(f_rot))))
    return i_roll, j_cant


def cant_for_spin_ratio(g: VehicleGeometry, fin: FinSet, spin_ratio: float, d_ref: float) -> float:
    """Cant (deg) of a single fin set whose steady spin is p d/(2V) = ``spin_ratio``."""
    i1, i2 = fin_span_integrals(g, fin)
    return math.degrees(2.0 * spin_ratio * i2 / (d_ref * i1))


def pitch_damping(nf: NormalForce, x_point: float, d_ref: float) -> float:
    """Quasi-steady C_mq about the point x_point (m from the tip): a pitch rate q puts a
    component at distance l from it at the incidence q l / V, so
    C_mq = -2 sum_i C_N_a,i (l_i / d)^2 (Mandell, Caporaso & Bengen 1973)."""
    return -2.0 * sum(c.cn_alpha * ((c.x_cp - x_point) / d_ref) ** 2 for c in nf.components)


def pitch_rate_normal_force(nf: NormalForce, x_point: float, d_ref: float) -> float:
    """Quasi-steady C_Zq about x_point (m from the tip), per Q d / (2V): the same component
    incidence q l / V as in :func:`pitch_damping` gives each component the normal force
    C_N_a,i q l_i / V, so C_Nq = 2 sum_i C_N_a,i l_i / d and, in body axes (z down),
    C_Zq = -2 sum_i C_N_a,i (x_cp,i - x_point) / d (Mandell, Caporaso & Bengen 1973; the
    fin term is Barrowman's fin-contribution method; DATCOM's CNQ = -C_Zq). Aft fins make
    it negative, a nose ahead of the point adds a smaller positive part. For an
    axisymmetric body C_Yr = -C_Zq (a yaw rate R > 0 swings the fins to -y)."""
    return -2.0 * sum(c.cn_alpha * (c.x_cp - x_point) for c in nf.components) / d_ref


def alpha_dot_damping(g: VehicleGeometry, x_point: float, a_ref: float, d_ref: float) -> float:
    """Slender-body C_m_alpha_dot (per alpha_dot d/(2V)) of the body about x_point: the
    apparent-mass force rho V Vol alpha_dot acts at the volume centroid x_v, so
    C_m_alpha_dot = 4 Vol (x_point - x_v) / (A_ref d^2) (Munk; Nielsen, "Missile
    Aerodynamics", ch. 9). The fins' downwash lag is left out (no lifting surface ahead)."""
    x = np.linspace(0.0, g.total_length_m, 2001)
    area = np.pi * g.radius_at(x) ** 2
    vol = float(np.trapezoid(area, x))
    x_v = float(np.trapezoid(area * x, x)) / vol
    return 4.0 * vol * (x_point - x_v) / (a_ref * d_ref**2)


def body_pitch_rate_terms(
    g: VehicleGeometry, mach: Any, x_point: float, a_ref: float, d_ref: float
) -> tuple[Any, Any]:
    """(C_mq, C_Zq) increments, per q d/(2V), of the body loading a pitch rate adds to the
    component build-up (``pitch_damping``, ``pitch_rate_normal_force``): the incidence
    q (x - x_point)/V grows along the body, which loads even a cylinder. With e(x) the
    slices of ``normal_force.body_pitch_rate_loads`` (per unit q/V; linear supersonic
    theory, M > 1) or its slender limit e dx = 2 A dx / A_ref (M <= 1):
    C_mq += -(2/d^2) sum e (x - x_point), C_Zq += -(2/d) sum e. Slender, the C_mq term is
    -4 Vol (x_v - x_point)/(A_ref d^2), which with the nose's 2 dA/dx loading and the
    alpha-dot term of :func:`alpha_dot_damping` makes the body's sum
    C_mq + C_m_alpha_dot = -4 A_base (l - x_point)^2/(A_ref d^2) (Bryson 1953; Nielsen,
    "Missile Aerodynamics", ch. 9). ``mach`` a float or an array (the slender value
    once for all M <= 1)."""
    mach = np.asarray(mach, dtype=float)

    def terms(xm: np.ndarray, e: np.ndarray) -> tuple[float, float]:
        return -2.0 * float(np.dot(e, xm - x_point)) / d_ref**2, -2.0 * float(e.sum()) / d_ref

    slender = terms(*_slender_pitch_rate_loads(g, a_ref)) if (mach <= 1.0).any() else None
    out = np.array(
        [terms(*body_pitch_rate_loads(g, m, a_ref)) if m > 1.0 else slender for m in mach.flat]
    ).reshape(*mach.shape, 2)
    return out[..., 0][()], out[..., 1][()]


@per_body
def _slender_pitch_rate_loads(g: VehicleGeometry, a_ref: float) -> tuple[np.ndarray, np.ndarray]:
    """(stations m, slices 2 A dx / A_ref) of the slender-body pitch-rate loading."""
    xs = np.linspace(0.0, g.total_length_m, 2001)
    xm = 0.5 * (xs[1:] + xs[:-1])
    return xm, 2.0 * np.pi * g.radius_at(xm) ** 2 * np.diff(xs) / a_ref
