"""Zero-lift axial force build-up from geometry (docs/aerodynamics.md §3).

All coefficients are positive drag on the reference area A_ref. The terms: turbulent
skin friction with roughness and compressibility, thickness form factors, excrescences;
nose and transition wave drag; fin thickness wave drag, leading-edge and trailing-edge
(base) drag; protuberances; body base drag motor on and off (the jet fills the nozzle
exit area); the incidence factor of the axial force (``incidence_factor``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from sixdof.design import body_supersonic as bs
from sixdof.design.geometry import BodyTube, FinSet, Transition, VehicleGeometry
from sixdof.design.normal_force import (
    Methods,
    body_nodes,
    nose_properties,
    smoothstep,
    supersonic_start_mach,
)

GAMMA = 1.4
R_AIR = 287.053  # J/(kg K)
G0 = 9.80665


def isa_troposphere(h_m: float) -> tuple[float, float, float, float]:
    """(T K, p Pa, rho kg/m^3, mu Pa s) of the ISA troposphere (h < 11 km), viscosity by
    Sutherland's law (mu = 1.458e-6 T^1.5 / (T + 110.4), US Standard Atmosphere 1976)."""
    t = 288.15 - 0.0065 * h_m
    p = 101325.0 * (t / 288.15) ** (G0 / (R_AIR * 0.0065))
    rho = p / (R_AIR * t)
    mu = 1.458e-6 * t**1.5 / (t + 110.4)
    return t, p, rho, mu


def skin_friction_coefficient(reynolds: Any, length: float, roughness: float, mach: Any) -> Any:
    """Mean turbulent flat-plate C_f: max(Prandtl-Schlichting 0.455/(log10 Re)^2.58,
    fully rough (1.89 + 1.62 log10(L/k))^-2.5) (Schlichting; Hoerner ch. 5), compressible
    by the Sommer & Short (NACA TN 3391) reference temperature for an adiabatic wall,
    T'/T = 1 + 0.035 M^2 + 0.45 (T_aw/T - 1), T_aw/T = 1 + 0.89 (g-1)/2 M^2;
    C_f = (T/T') C_f,inc(Re'), Re' = Re (T/T') mu/mu' (``reynolds``, ``mach`` floats or
    arrays, elementwise)."""
    t_aw = 1.0 + 0.89 * 0.5 * (GAMMA - 1.0) * mach**2
    t_ratio = 1.0 + 0.035 * mach**2 + 0.45 * (t_aw - 1.0)
    t_ref = 250.0  # mu'/mu by Sutherland at a 250 K reference (weak dependence)
    mu_ratio = (t_ratio**1.5) * (t_ref + 110.4) / (t_ref * t_ratio + 110.4)
    re_prime = reynolds / (t_ratio * mu_ratio)
    cf_smooth = 0.455 / np.log10(re_prime) ** 2.58
    cf_rough = (1.89 + 1.62 * math.log10(length / roughness)) ** -2.5
    return np.maximum(cf_smooth, cf_rough) / t_ratio


def reynolds_number(g: VehicleGeometry, mach: Any, length: float) -> Any:
    """Re = rho a M L / mu at ``g.reynolds_altitude_m`` (ISA), Mach held >= 0.1, or
    ``g.reynolds_per_m`` L when given (``mach`` a float or an array)."""
    if g.reynolds_per_m is not None:
        return g.reynolds_per_m * length
    t, _, rho, mu = isa_troposphere(g.reynolds_altitude_m)
    a = math.sqrt(GAMMA * R_AIR * t)
    return rho * a * np.maximum(mach, 0.1) * length / mu


def subsonic_weight(mach: Any) -> Any:
    """1 for M <= 0.8, 0 for M >= 1.2, smooth between: form drag is subsonic."""
    return 1.0 - smoothstep((mach - 0.8) / 0.4)


def transonic_rise(mach: Any, m_start: float, m_end: float, value_end: float) -> Any:
    """Cubic rise from 0 (zero slope) at m_start to value_end at m_end (``mach`` a float
    or an array; the smoothstep is 0 up to m_start)."""
    return value_end * smoothstep((np.asarray(mach, dtype=float) - m_start) / (m_end - m_start))


def body_wetted_area(g: VehicleGeometry, a_ref: float, parts: int | None = None) -> float:
    """Nose (integrated contour) plus the cones and cylinders behind it, m^2 (with
    ``parts``, only the first ``parts`` body parts)."""
    s = nose_properties(g, a_ref)["wetted_m2"]
    body = list(zip(g.body, g.sections(), strict=True))
    for p, (x0, x1, d0, d1) in body if parts is None else body[:parts]:
        if isinstance(p, Transition) and p.shape != "conical":
            s += p.wetted_m2()
        else:
            s += math.pi * 0.5 * (d0 + d1) * math.hypot(x1 - x0, 0.5 * (d1 - d0))
    return s


def friction_drag(g: VehicleGeometry, mach: Any, a_ref: float) -> tuple[Any, Any]:
    """(body, fins) friction times form factor: body 1 + 1.5 (d/l)^1.5 + 7 (d/l)^3, fins
    1 + 2 t/c + 60 (t/c)^4 (Hoerner ch. 6), faded out between M 0.8 and 1.2 (``mach`` a
    float or an array: each term at every Mach number at once)."""
    length, d = g.total_length_m, g.max_diameter_m
    cf_b = skin_friction_coefficient(reynolds_number(g, mach, length), length, g.roughness_m, mach)
    w = subsonic_weight(mach)
    dl = d / length
    ff_b = 1.0 + (1.5 * dl**1.5 + 7.0 * dl**3) * w
    body = cf_b * ff_b * body_wetted_area(g, a_ref) / a_ref
    fins = 0.0
    for fin in g.fins:
        mac = fin.mac_m
        cf_f = skin_friction_coefficient(reynolds_number(g, mach, mac), mac, g.roughness_m, mach)
        tc = fin.thickness_m / mac
        ff_f = 1.0 + (2.0 * tc + 60.0 * tc**4) * w
        fins += cf_f * ff_f * 2.0 * fin.count * fin.area_m2 / a_ref
    return body, fins


def cone_wave_drag(mach: Any, fineness: float) -> Any:
    """Fleeman ("Tactical Missile Design", 2006) forebody wave drag on the forebody's base
    area, M >= 1: (1.59 + 1.83/M^2) atan(0.5/fineness)^1.69 (``mach`` a float or an
    array)."""
    return (1.59 + 1.83 / mach**2) * math.atan(0.5 / fineness) ** 1.69


def nose_wave_drag(g: VehicleGeometry, mach: Any, a_ref: float, m: Methods | None = None) -> Any:
    """Nose wave drag: ``cone_wave_drag`` at the nose fineness, with a cubic rise from the
    drag-divergence Mach number 0.8 (Hoerner ch. 15) to its M = 1 value; with
    ``Methods.nose_drag = "second_order"`` (the default) blended toward the integrated
    surface pressure of the second-order shock-expansion solution where it applies
    (``second_order_forebody_drag``). ``mach`` a float or an array."""
    d = g.nose_diameter_m
    scale = d * d * math.pi / 4.0 / a_ref
    fineness = g.nose.length_m / d
    mach = np.asarray(mach, dtype=float)
    sub = transonic_rise(mach, 0.8, 1.0, cone_wave_drag(1.0, fineness)) * scale
    fleeman = np.where(mach >= 1.0, cone_wave_drag(np.maximum(mach, 1.0), fineness) * scale, sub)
    if (m or Methods()).nose_drag != "second_order":
        return fleeman[()]
    w, nose, _ = second_order_forebody_drag(g, mach, a_ref)
    return np.where(w == 0.0, fleeman, w * nose + (1.0 - w) * fleeman)[()]


#: Mach range over which the nose and shoulder pressure drag turns from Fleeman's cone
#: correlation (below) to the second-order shock-expansion pressure (above), smoothstep.
NOSE_DRAG_BLEND_MACH = (2.0, 2.5)


def second_order_forebody_drag(
    g: VehicleGeometry, mach: Any, a_ref: float
) -> tuple[Any, Any, list[Any]]:
    """(weight, nose, [each body part]) pressure drag on A_ref at alpha = 0 from the
    second-order shock-expansion march of the whole contour (``body_supersonic``, NACA
    TR 1328; the same solution as the body's lift), D/q = int C_p 2 pi r dr over the
    nose and over each part's forward-facing (shoulder) frusta, linear in Mach between
    the solution's grid. The weight is a smoothstep in Mach over
    ``NOSE_DRAG_BLEND_MACH`` times the tip-shock margin of ``body_supersonic``
    (full with the tip at most 80 % of the cone's detachment angle, none from 90 %);
    0 where the march turns subsonic or M is off the grid. ``mach`` a float or an array
    (each value then an array over it)."""
    mach = np.asarray(mach, dtype=float)
    lo, hi = NOSE_DRAG_BLEND_MACH
    on = (mach > lo) & (mach <= bs.MACH_GRID[-1])
    if not on.any():
        zero = np.zeros(mach.shape)[()]
        return zero, zero, [zero] * len(g.body)
    x, r = body_nodes(g)
    tip = math.atan2(r[1] - r[0], x[1] - x[0])
    mach_on = np.where(on, mach, hi)  # off the range: any Mach number the pieces take
    ratio = tip / bs.cone_detachment_angle(mach_on)
    w = smoothstep((mach_on - lo) / (hi - lo)) * smoothstep((0.9 - ratio) / 0.1)
    nose, parts = _forebody_pressure_drag(g, x, r, mach_on.reshape(-1), a_ref)
    ok = (on & (w != 0.0)).reshape(-1) & np.isfinite(nose + sum(parts))
    shape = mach.shape
    nose, parts = np.where(ok, nose, 0.0), [np.where(ok, p, 0.0) for p in parts]
    return (
        np.where(ok.reshape(shape), w, 0.0)[()],
        nose.reshape(shape)[()],
        [p.reshape(shape)[()] for p in parts],
    )


def _forebody_pressure_drag(
    g: VehicleGeometry, x: np.ndarray, r: np.ndarray, mach: np.ndarray, a_ref: float
) -> tuple[np.ndarray, list[np.ndarray]]:
    """(nose, [each body part's shoulders]) of ``second_order_forebody_drag`` at each of
    ``mach`` (1-D, within the march's grid), the grid's segment drags linear in Mach."""
    seg = bs.pressure_drag_on_grid(x, r, g.nose.length_m)
    i = np.clip(np.searchsorted(bs.MACH_GRID, mach), 1, len(bs.MACH_GRID) - 1)
    f = ((mach - bs.MACH_GRID[i - 1]) / (bs.MACH_GRID[i] - bs.MACH_GRID[i - 1]))[:, None]
    d = ((1.0 - f) * seg[i - 1] + f * seg[i]) / a_ref
    x0 = x[:-1]
    parts = []
    for x1, x2, d1, d2 in g.sections():
        inside = (x0 >= x1 - 1e-12) & (x0 < x2 - 1e-12) & (np.diff(r) > 0.0)
        parts.append(d[:, inside].sum(axis=1) if d2 > d1 else np.zeros(len(mach)))
    return d[:, x0 < g.nose.length_m - 1e-12].sum(axis=1), parts


def transition_drag(g: VehicleGeometry, mach: Any, a_ref: float, m: Methods | None = None) -> Any:
    """Shoulders (aft diameter larger): ``cone_wave_drag`` on the annulus, fineness
    length/(d_aft - d_fore), with the nose's transonic rise. Boattails: subsonic pressure
    drag by OpenRocket's (Niskanen 2009, eq. 3.88) gamma = length/(d_fore - d_aft):
    C = 0 for gamma > 3, (3 - gamma)/2 * base-drag(M) * (1 - (d_aft/d_fore)^2) for
    1 < gamma < 3 (full base drag for gamma < 1), faded out by M 1.2; supersonic the
    suction of the Prandtl-Meyer expansion through the boattail angle on the aft-facing
    ring, faded in between M 1 and 1.2: ``boattail_suction`` (second-order shock-expansion,
    ``Methods.boattail = "second_order"``; with ``Methods.boattail_boundary_layer`` on
    the displacement body, ``boattail_viscous.displaced_boattail_suction``, and with
    ``Methods.boattail_layer_growth`` the layer grown through the boattail,
    ``boattail_coupled.grown_boattail_suction``) or
    ``boattail_pressure`` (the simple wave, ``"simple_wave"``, the legacy set's).
    ``mach`` a float or an array (the boattails' marches still one Mach number at a time)."""
    m = m or Methods()
    mach = np.asarray(mach, dtype=float)
    w_so, _, shoulders = (
        second_order_forebody_drag(g, mach, a_ref)
        if m.nose_drag == "second_order"
        else (0.0, 0.0, [])
    )
    total = np.zeros(mach.shape)
    for j, (x0, x1, d0, d1) in enumerate(g.sections()):
        if d1 > d0:
            ring = math.pi * (d1 * d1 - d0 * d0) / 4.0 / a_ref
            fin = (x1 - x0) / (d1 - d0)
            sup = cone_wave_drag(np.maximum(mach, 1.0), fin) * ring
            if shoulders:
                sup = np.where(w_so == 0.0, sup, w_so * shoulders[j] + (1 - w_so) * sup)
            sub = transonic_rise(mach, 0.8, 1.0, cone_wave_drag(1.0, fin)) * ring
            total = total + np.where(mach >= 1.0, sup, sub)
        elif d1 < d0:
            gam = (x1 - x0) / (d0 - d1)
            k = 1.0 if gam < 1.0 else max(0.0, (3.0 - gam) / 2.0)
            ring = math.pi * (d0 * d0 - d1 * d1) / 4.0 / a_ref
            total = total + k * base_pressure_drag(mach) * ring * subsonic_weight(mach)
            w_sup = np.asarray(smoothstep((mach - 1.0) / 0.2))
            total = total + -_boattail_suction(g, j, mach, w_sup > 0.0, ring, a_ref, m) * w_sup
    return total[()]


def _boattail_suction(
    g: VehicleGeometry,
    j: int,
    mach: np.ndarray,
    sup: np.ndarray,
    ring: float,
    a_ref: float,
    m: Methods,
) -> np.ndarray:
    """C_p on A_ref of boattail part ``j``'s aft-facing area ``ring`` (/A_ref) at each of
    ``mach`` where ``sup`` (0 elsewhere), by the method set's march, one Mach number at a
    time: ``boattail_suction`` or ``boattail_pressure``, with the boundary layer
    ``boattail_viscous.displaced_boattail_suction`` or
    ``boattail_coupled.grown_boattail_suction``; ``"characteristics"`` (unless the layer
    is grown, which is coupled to the march)
    ``boattail_characteristics.characteristics_boattail_suction``."""
    at = [float(mc) for mc in mach[sup]]
    second_order = m.boattail in ("second_order", "characteristics")
    if m.boattail == "characteristics" and not m.boattail_layer_growth:
        from sixdof.design.boattail_characteristics import characteristics_boattail_suction

        layer_on = m.boattail_boundary_layer
        values = [characteristics_boattail_suction(g, j, mc, ring, a_ref, layer_on) for mc in at]
    elif second_order and m.boattail_boundary_layer:
        from sixdof.design.boattail_coupled import grown_boattail_suction
        from sixdof.design.boattail_viscous import displaced_boattail_suction

        grown = m.boattail_layer_growth
        layer = grown_boattail_suction if grown else displaced_boattail_suction
        values = [layer(g, j, mc, ring, a_ref) for mc in at]
    else:
        suction = boattail_suction if second_order else boattail_pressure
        values = [suction(g.body[j], mc, ring) for mc in at]
    out = np.zeros(mach.shape)
    out[sup] = values
    return out


def boattail_suction(part: BodyTube | Transition, mach: float, ring: float) -> float:
    """C_p on A_ref of a boattail's aft-facing area ``ring`` (/A_ref), M > 1, by
    ``boattail_recompression`` along its contour (a cone: its two ends)."""
    assert isinstance(part, Transition)
    if part.shape == "conical":
        r0, r1 = 0.5 * part.fore_diameter_m, 0.5 * part.aft_diameter_m
        return boattail_recompression(mach, (0.0, part.length_m), (r0, r1)) * ring
    x, r = part.profile(201)
    return boattail_recompression(mach, x.tolist(), r.tolist()) * ring


def _omega(mach: float) -> float:
    """TR 1328's Omega(M) = (1/M) ((2/(g+1)) (1 + (g-1)/2 M^2))^((g+1)/(2(g-1)))."""
    k = 0.5 * (GAMMA - 1.0)
    return ((1.0 + k * mach * mach) / (0.5 * (GAMMA + 1.0))) ** (
        0.5 / k * 0.5 * (GAMMA + 1.0)
    ) / mach


def _b_factor(mach: float, p: float) -> float:
    """TR 1328's B = gamma p M^2 / (2 (M^2 - 1)), p on the free stream's."""
    return GAMMA * p * mach * mach / (2.0 * (mach * mach - 1.0))


def boattail_recompression(mach: float, x: Sequence[float], r: Sequence[float]) -> float:
    """Mean C_p over the aft-facing area of a boattail behind a cylinder, M > 1, contour
    (x, r) in m, by the second-order shock-expansion method (Syvertson & Dennis, NACA TR
    1328, 1957), marched element by element: a Prandtl-Meyer turn at each corner (from the
    local Mach number, isentropic), then along each straight element p = p_a - (p_a - p_2)
    exp(-(dp/ds)_2 s/(p_a - p_2)), with TR 1328's corner gradient (delta the inclination,
    negative on a boattail) (dp/ds)_2 = (B_2/r)((Omega_1/Omega_2) sin delta_1 - sin delta_2)
    + (B_2/B_1)(Omega_1/Omega_2)(dp/ds)_1, B = gamma p M^2/(2(M^2 - 1)); the cylinder ahead
    has delta = 0, dp/ds = 0. The axisymmetric flow recompresses the boattail: the simple
    wave of ``boattail_pressure`` holds only as r -> infinity. The asymptotic p_a is taken
    as the free stream's (an assumption: TR 1328 has no cone pressure for a converging
    element). Each element's integral over its ring is exact (r linear in s)."""
    state = (mach, 1.0, 0.0, 0.0)  # local Mach, p, dp/ds, inclination: the cylinder's
    num = den = 0.0
    for i in range(len(x) - 1):
        state, elem = recompression_element(mach, state, x[i], r[i], x[i + 1], r[i + 1], i == 0)
        c, rate, length, sin_t = elem[:4]
        i1, i2 = relaxation_moments(rate, length)
        num -= c * sin_t * (r[i] * i1 - sin_t * i2)
        den += 0.5 * (r[i] ** 2 - r[i + 1] ** 2)
    return 2.0 * num / den / (GAMMA * mach * mach) if den > 0.0 else 0.0


def relaxation_moments(rate: float, length: float) -> tuple[float, float]:
    """(int_0^L e^(-rate s) ds, int_0^L s e^(-rate s) ds) of one element (m, m^2), rate
    >= 0 in 1/m: L (1 - e^(-x))/x and L^2 (1 - e^(-x)(1 + x))/x^2, x = rate L, the first
    by expm1, the second by its series sum_(k>=2) (-1)^k (k-1) x^(k-2)/k! below x = 0.5
    (the closed form loses 2 eps/x of itself there: at x = 1e-10, on the short elements
    of a near-vacuum expansion, it returned 0 or twice the value)."""
    x = rate * length
    if x < 0.5:
        term, g = 0.5, 0.0
        for k in range(2, 20):  # the next term is below 1e-20 of the sum at x = 0.5
            g += term
            term *= -x * k / ((k - 1) * (k + 1))
        i1 = length * (-math.expm1(-x) / x if x > 0.0 else 1.0)
        return i1, length * length * g
    return -math.expm1(-x) / rate, (1.0 - math.exp(-x) * (1.0 + x)) / rate**2


def recompression_element(
    mach: float,
    state: tuple[float, float, float, float],
    xa: float,
    ra: float,
    xb: float,
    rb: float,
    first: bool,
) -> tuple[tuple[float, float, float, float], tuple[float, float, float, float, float]]:
    """One straight element (xa, ra)-(xb, rb) (m) of ``boattail_recompression``'s march
    at free-stream Mach ``mach``: from ``state`` = (local Mach, p/p_inf, dp/ds, inclination
    rad) at its fore end, before the corner there, the Prandtl-Meyer turn (always on the
    ``first`` element; ``expanded_mach``) and TR 1328's gradient, then the exponential
    relaxation along it.
    Returns the state at its aft end and (c = p_a - p_2, rate = (dp/ds)_2/c, length,
    sin(inclination), local Mach just behind the turn): p(s) = 1 - c exp(-rate s)."""
    k = 0.5 * (GAMMA - 1.0)
    e = GAMMA / (GAMMA - 1.0)
    p0 = (1.0 + k * mach * mach) ** e  # total pressure on the free stream's (no shocks)
    m_loc, p, grad, theta_prev = state
    dx, dr = xb - xa, ra - rb
    theta = math.atan2(dr, dx)
    length = math.hypot(dx, dr)
    if theta != theta_prev or first:
        m2 = expanded_mach(m_loc, theta - theta_prev)
        p2 = p0 / (1.0 + k * m2 * m2) ** e
        w = _omega(m_loc) / _omega(m2)
        b2 = _b_factor(m2, p2)
        grad = b2 / ra * (math.sin(theta) - w * math.sin(theta_prev)) + (
            b2 / _b_factor(m_loc, p) * w * grad
        )
        p, m_loc = p2, m2
    c = 1.0 - p  # p_a - p_2
    rate = grad / c if c > 0.0 and grad > 0.0 else 0.0
    decay = math.exp(-rate * length)
    p_end = 1.0 - c * decay
    m_end = math.sqrt(((p0 / p_end) ** (1.0 / e) - 1.0) / k)
    return (m_end, p_end, grad * decay, theta), (c, rate, length, math.sin(theta), m_loc)


def boattail_pressure(part: BodyTube | Transition, mach: float, ring: float) -> float:
    """C_p on A_ref of a boattail's aft-facing area ``ring`` (/A_ref), M > 1: the
    Prandtl-Meyer pressure at the cone angle, or for a curved boattail the area-weighted
    sum over its contour's rings at each ring's surface angle."""
    assert isinstance(part, Transition)
    d0, d1 = part.fore_diameter_m, part.aft_diameter_m
    if part.shape == "conical":
        return expansion_pressure(mach, math.atan(0.5 * (d0 - d1) / part.length_m)) * ring
    x, r = part.profile(201)
    theta = np.arctan(np.maximum(-np.diff(r) / np.diff(x), 0.0))
    d_area = (r[:-1] ** 2 - r[1:] ** 2) / (0.25 * (d0 * d0 - d1 * d1))
    cp = [expansion_pressure(mach, float(t)) for t in theta]
    return float(np.dot(cp, d_area)) * ring


def prandtl_meyer(mach: float) -> float:
    """Prandtl-Meyer angle nu(M), rad (Liepmann & Roshko 1957)."""
    g = (GAMMA + 1.0) / (GAMMA - 1.0)
    b = math.sqrt(mach * mach - 1.0)
    return math.sqrt(g) * math.atan(b / math.sqrt(g)) - math.atan(b)


#: The largest Mach number after an expansion (``expanded_mach``): p/p_inf < 1e-6 there.
MACH_EXPANDED_MAX = 50.0
EPS = float(np.finfo(float).eps)
#: Hall's closed-form inverse of nu (gamma = 1.4): M = (1 + A y + B y^2 + C y^3) /
#: (1 + D y + E y^2), y = (nu/nu_max)^(2/3) (I. M. Hall, "Inversion of the Prandtl-Meyer
#: relation", Aeronautical Journal 79, 1975, p. 417): within 0.06 % of M over M 1-50.
_HALL = (1.3604, 0.0962, -0.5127, -0.6722, -0.3278)


def expanded_mach(mach: float, theta: float) -> float:
    """Mach number after a Prandtl-Meyer turn through theta (rad; < 0 an isentropic
    compression): the root of nu(M2) = nu(M) + theta in [M, 50] (an expansion) or
    [1, M] (a compression), or its end where it has none (50 at the vacuum limit, 1 where
    a compression turns the flow sonic). Newton's method on nu from Hall's closed form
    (``_HALL``), dnu/dM = beta/(M (1 + (g-1)/2 M^2)), kept inside the bracket of the root
    that each residual narrows (a step leaving it bisects instead), to full double
    precision: until a step is below 4 units in the last place (2-4 steps)."""
    nu = prandtl_meyer(mach) + theta
    lo, hi = (mach, MACH_EXPANDED_MAX) if theta >= 0.0 else (1.0, mach)
    if nu >= prandtl_meyer(hi):
        return hi
    if nu <= prandtl_meyer(lo):
        return lo
    a, b, c, d, e = _HALL
    y = (nu / bs.NU_MAX) ** (2.0 / 3.0)
    m = (1.0 + y * (a + y * (b + y * c))) / (1.0 + y * (d + y * e))
    m = m if lo < m < hi else 0.5 * (lo + hi)
    k = 0.5 * (GAMMA - 1.0)
    for _ in range(200):  # a bisection where Newton leaves the bracket: ends by 2^-200
        f = prandtl_meyer(m) - nu
        if f == 0.0:
            return m
        lo, hi = (m, hi) if f < 0.0 else (lo, m)
        step = m - f * m * (1.0 + k * m * m) / math.sqrt(m * m - 1.0)
        new = step if lo < step < hi else 0.5 * (lo + hi)
        if abs(new - m) <= 4.0 * EPS * m:
            return new
        m = new
    return m


def expansion_pressure(mach: float, theta: float) -> float:
    """C_p after a Prandtl-Meyer expansion of the free stream through theta (rad), M > 1:
    nu(M2) = nu(M) + theta, p2/p = ((1 + (g-1)/2 M^2)/(1 + (g-1)/2 M2^2))^(g/(g-1)),
    C_p = 2 (p2/p - 1)/(g M^2): the pressure on a boattail (shock-expansion theory)."""
    m2 = expanded_mach(mach, theta)
    k = 0.5 * (GAMMA - 1.0)
    ratio = ((1.0 + k * mach * mach) / (1.0 + k * m2 * m2)) ** (GAMMA / (GAMMA - 1.0))
    return 2.0 * (ratio - 1.0) / (GAMMA * mach * mach)


def fin_wave_drag(fin: FinSet, mach: Any, a_ref: float) -> Any:
    """Ackeret thickness drag of ``count`` fins, c_d = (t/c)^2 (1/a + 1/b)/beta for bevels
    of a and b chord fractions (double wedge a = b = 1/2; a wedge: a = 1, no b term),
    unswept (conservative); with a leading-edge radius r the front bevel's term takes
    (t - 2r)/c (its faces are tangent to the edge); cubic rise from M 0.85 to
    ``supersonic_start_mach``; ``mach`` a float or an array."""
    tc = fin.thickness_m / fin.mac_m
    # the front faces run tangent to a blunted leading edge: they rise by t/2 - r only
    tc_le = (fin.thickness_m - 2.0 * fin.leading_edge_radius_m) / fin.mac_m
    a, b = fin.le_bevel_fraction, fin.te_bevel_fraction
    if fin.section in ("double_wedge",):
        a = b = 0.5
    if fin.section == "wedge":
        k = tc_le**2 / 1.0
    elif fin.section in ("square", "rounded"):
        k = 0.0  # flat faces: the edges carry the pressure drag (fin_edge_drag)
    elif fin.section == "airfoil":
        k = tc**2 * 4.0  # smooth section, close to the double wedge (Liepmann & Roshko)
    else:
        k = tc_le**2 / a + tc**2 / b
    scale = fin.count * fin.area_m2 / a_ref
    m_sup = supersonic_start_mach(fin)
    mach = np.asarray(mach, dtype=float)
    sup = k / np.sqrt(np.maximum(mach, m_sup) ** 2 - 1.0) * scale
    rise = transonic_rise(mach, 0.85, m_sup, k / math.sqrt(m_sup**2 - 1.0) * scale)
    return np.where(mach >= m_sup, sup, rise)[()]


def leading_edge_pressure(mach: Any) -> Any:
    """Stagnation-pressure drag of a blunt (cylindrical) leading edge on its frontal area,
    OpenRocket's fit (Niskanen 2009, eq. 3.89 with the cylinder-in-crossflow data):
    (1 - M^2)^-0.417 - 1 (M < 0.9), 1 - 1.785 (M - 0.9) (0.9-1), 1.214 - 0.502/M^2
    + 0.1095/M^4 (M > 1); ``mach`` a float or an array."""
    mach = np.asarray(mach, dtype=float)
    low, high = np.minimum(mach, 0.9), np.maximum(mach, 1.0)  # each piece on its own range
    sub = (1.0 - low * low) ** -0.417 - 1.0
    sup = 1.214 - 0.502 / high**2 + 0.1095 / high**4
    return np.where(mach < 0.9, sub, np.where(mach < 1.0, 1.0 - 1.785 * (mach - 0.9), sup))[()]


def fin_edge_drag(fin: FinSet, mach: Any, a_ref: float, base: Any = None) -> Any:
    """Leading and trailing edges of ``count`` fins on the edge frontal area (t or 2r)
    times the span (OpenRocket, Niskanen 2009, eq. 3.89-3.92): a square or rounded LE has
    the stagnation term ``leading_edge_pressure`` on t * span, a sharp section blunted to
    ``leading_edge_radius_m`` r the same term on 2r * span (``fin_le_bluntness_drag``);
    a blunt trailing edge (square or wedge) has the base drag ``base`` (default the body's
    ``base_pressure_drag``; ``axial_force`` passes ``fin_base_pressure``), rounded half of
    it, tapered none. Unswept values (no cos^2 of the sweep). ``mach`` (and ``base``) a
    float or an array."""
    frontal = fin.count * fin.thickness_m * fin.span_m / a_ref
    le = leading_edge_pressure(mach) if fin.section in ("square", "rounded") else 0.0
    te_factor = {"square": 1.0, "wedge": 1.0, "rounded": 0.5}.get(fin.section, 0.0)
    te = frontal * te_factor * (base_pressure_drag(mach) if base is None else base)
    return frontal * le + te + fin_le_bluntness_drag(fin, mach, a_ref)


def fin_le_bluntness_drag(fin: FinSet, mach: Any, a_ref: float) -> Any:
    """Pressure drag on A_ref of the blunted leading edges of ``count`` sharp-section fins
    (``wedge``, ``double_wedge``, ``hexagonal``, ``airfoil``): a half cylinder of radius r
    = ``leading_edge_radius_m`` along the span, C_D = ``leading_edge_pressure``(M) on its
    frontal area 2 r * span, the term OpenRocket gives a rounded edge (eq. 3.89); at
    M >= 2 it is within 2 % of the modified-Newtonian cylinder, C_D = (2/3) C_p,max;
    ``mach`` a float or an array."""
    if fin.section in ("square", "rounded") or fin.leading_edge_radius_m <= 0.0:
        return 0.0
    frontal = fin.count * 2.0 * fin.leading_edge_radius_m * fin.span_m / a_ref
    return frontal * leading_edge_pressure(mach)


def protuberance_drag(g: VehicleGeometry, mach: Any, a_ref: float) -> Any:
    """Launch lugs and rail buttons: frontal area (length... height x height for a button,
    height x 2 height for a lug's tube) times the stagnation term of ``leading_edge_pressure``
    + 0.8 (subsonic bluff-body value, Hoerner ch. 3), plus friction on 2 x length x height;
    ``mach`` a float or an array."""
    total = 0.0
    for p in g.protuberances:
        width = p.height_m if p.kind == "rail_button" else 2.0 * p.height_m
        frontal = p.count * p.height_m * width / a_ref
        total += frontal * (0.8 + leading_edge_pressure(mach))
    return total


def base_pressure_drag(mach: Any) -> Any:
    """Base drag of a blunt base on the base area, motor off (Fleeman 2006; OpenRocket
    eq. 3.94): 0.12 + 0.13 M^2 (M < 1), 0.25/M (M >= 1); ``mach`` a float or an array."""
    mach = np.asarray(mach, dtype=float)
    return np.where(mach < 1.0, 0.12 + 0.13 * mach**2, 0.25 / np.maximum(mach, 1.0))[()]


def mcdrag_base_pressure(mach: Any, nose_cal: float, length_cal: float, base_cal: float) -> Any:
    """Base drag on the base area, M >= 1, of McCoy's MC DRAG (BRL-TR-02293, 1981, for
    turbulent bodies of revolution, M 0.5-5): -C_pb = 2/(gamma M^2) (1 - p_b/p) with
    p_b/p = P2 P4, P2 = 1/(1 + 0.2477 M^2 + 0.0345 M^4), P4 = (1 + 0.09 M^2
    (1 - exp(L_N - L))) (1 + 0.25 M^2 (1 - d_b)); L_N, L the nose and body lengths and
    d_b the base diameter in calibres (the boattail and boundary-layer corrections);
    ``mach`` a float or an array."""
    m2 = mach * mach
    p2 = 1.0 / (1.0 + 0.2477 * m2 + 0.0345 * m2 * m2)
    p4 = (1.0 + 0.09 * m2 * (1.0 - math.exp(nose_cal - length_cal))) * (
        1.0 + 0.25 * m2 * (1.0 - base_cal)
    )
    return np.maximum(2.0 / (GAMMA * m2) * (1.0 - p2 * p4), 0.0)


def base_pressure(g: VehicleGeometry, mach: Any, m: Methods, base_cal: float | None = None) -> Any:
    """Base drag on the base area of ``g`` by the method set: ``base_pressure_drag``
    (Fleeman) below Mach 1 and for ``fleeman``; ``mcdrag_base_pressure`` from Mach 1
    for ``mcdrag`` (``base_cal`` default: the body's base over its largest diameter);
    ``mach`` a float or an array."""
    fleeman = base_pressure_drag(mach)
    if m.base_pressure == "fleeman":
        return fleeman
    mach = np.asarray(mach, dtype=float)
    d = g.max_diameter_m
    b = g.base_diameter_m / d if base_cal is None else base_cal
    sup = mcdrag_base_pressure(np.maximum(mach, 1.0), g.nose.length_m / d, g.total_length_m / d, b)
    return np.where(mach < 1.0, fleeman, sup)[()]


#: Base pressure of unswept blunt trailing edges with thin turbulent layers, (M', p_b/p'):
#: Chapman's compilation of five facilities, Langley PARD free flight included (NACA RM
#: A51J25, 1951, fig. 7's faired curve, as read from the figure to about +-0.01 in p_b/p').
CHAPMAN_2D_BASE = (
    (1.17, 0.588), (1.29, 0.545), (1.40, 0.517), (1.50, 0.474), (1.60, 0.446),
    (1.70, 0.420), (1.83, 0.399), (2.00, 0.359), (2.10, 0.337), (2.25, 0.311),
    (2.50, 0.275), (2.75, 0.249), (2.90, 0.236), (3.00, 0.228), (3.10, 0.220),
    (3.25, 0.214), (3.50, 0.206), (4.00, 0.199),
)  # fmt: skip
_CHAPMAN_M = np.array([p[0] for p in CHAPMAN_2D_BASE])
_CHAPMAN_P = np.array([p[1] for p in CHAPMAN_2D_BASE])


def two_d_base_pressure(mach: Any) -> Any:
    """-C_pb of a two-dimensional blunt trailing edge, M >= 1, on the free-stream state:
    -C_pb = 2 (1 - p_b/p)/(gamma M^2) with p_b/p from ``CHAPMAN_2D_BASE`` taken at M' = M
    (flat-sided sections; the X-15 fin in flight, NASA TN D-1056, fits it so within
    -7/+20 % at M 1.5-3.2), linear in M; p_b/p held at its M 1.17 value down to M 1
    (-C_pb 0.59 at M 1, between the X-15's -0.41 at M 1.09 and Nash's about -0.7 near
    M 1, ARC R&M 3323) and at its M 4 value above 4 (never beyond vacuum, 2/(gamma M^2));
    ``mach`` a float or an array."""
    m = np.maximum(mach, 1.0)
    ratio = np.interp(m, _CHAPMAN_M, _CHAPMAN_P)
    return 2.0 * (1.0 - ratio) / (GAMMA * m * m)


def fin_base_pressure(g: VehicleGeometry, mach: Any, m: Methods) -> Any:
    """Base drag on its area of a fin's blunt trailing edge: the body's ``base_pressure``
    (axisymmetric, d_b = 1) to M 0.8, the two-dimensional ``two_d_base_pressure`` from
    M 1, smoothstep between. The fins' edges are two-dimensional bases, whose pressure
    is lower than an axisymmetric base's (-C_pb 0.26 against McCoy's 0.18 at M 1.83);
    taken on edges in the body's base plane too (an analogy: no source measures that).
    ``mach`` a float or an array."""
    mach = np.asarray(mach, dtype=float)
    body = base_pressure(g, mach, m, 1.0)
    w = smoothstep((mach - 0.8) / 0.2)
    blend = (1.0 - w) * np.where(w < 1.0, body, 0.0) + w * two_d_base_pressure(mach)
    return np.where(mach <= 0.8, body, blend)[()]


def base_drag(
    g: VehicleGeometry, mach: Any, a_ref: float, motor_on: bool, m: Methods | None = None
) -> Any:
    """Body base drag on A_ref: ``base_pressure`` on the base area, times
    (1 - A_exit/A_base) while the motor burns (the jet fills the exit; seed 001 §2.1.6);
    ``mach`` a float or an array."""
    d_b = g.base_diameter_m
    cd = base_pressure(g, mach, m or Methods()) * d_b * d_b * math.pi / 4.0 / a_ref
    if motor_on:
        cd = cd * (1.0 - (g.nozzle_exit_diameter_m / d_b) ** 2)
    return cd


def axial_force(g: VehicleGeometry, mach: Any, a_ref: float, m: Methods) -> dict[str, Any]:
    """Zero-lift drag build-up (positive = drag), motor on and off, by term; ``mach`` a
    float or an array (each term then an array over it, every term evaluated for all Mach
    numbers at once)."""
    mach = np.asarray(mach, dtype=float)
    fb, ff = friction_drag(g, mach, a_ref)
    excr = g.excrescence_factor * (fb + ff)
    nose = nose_wave_drag(g, mach, a_ref, m)
    trans = transition_drag(g, mach, a_ref, m)
    finw = sum(fin_wave_drag(f, mach, a_ref) for f in g.fins)
    fin_base = fin_base_pressure(g, mach, m)
    edges = sum(fin_edge_drag(f, mach, a_ref, fin_base) for f in g.fins) if m.fin_edge_drag else 0.0
    prot = protuberance_drag(g, mach, a_ref)
    b_on = base_drag(g, mach, a_ref, motor_on=True, m=m)
    b_off = base_drag(g, mach, a_ref, motor_on=False, m=m)
    common = fb + ff + excr + nose + trans + finw + edges + prot
    terms = {
        "friction_body": fb,
        "friction_fins": ff,
        "excrescence": excr,
        "nose_wave": nose,
        "transitions": trans,
        "fin_wave": finw,
        "fin_edges": edges,
        "protuberances": prot,
        "base_on": b_on,
        "base_off": b_off,
        "cd0_on": common + b_on,
        "cd0_off": common + b_off,
    }
    return {k: np.full(mach.shape, v)[()] for k, v in terms.items()}  # constants too


def incidence_factor(alpha: float) -> float:
    """Body-axis axial force at incidence over its zero-incidence value: 1 at 0, 1.3 at
    17 deg, 0 at 90 deg, two cubics with zero slope at the ends (OpenRocket, Niskanen
    2009 §3.4.6, from Hoerner's data)."""
    a = abs(math.degrees(alpha))
    if a <= 17.0:
        return 1.0 + 0.3 * smoothstep(a / 17.0)
    return 1.3 * (1.0 - smoothstep((a - 17.0) / 73.0))
