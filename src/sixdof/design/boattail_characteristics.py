"""Conical boattail pressure by the axisymmetric method of characteristics (docs §6.7).

Inviscid, irrotational, supersonic flow from a uniform stream along a cylinder of radius
r0 that turns at a sharp corner onto a straight converging wall (half angle delta): the
corner's centred Prandtl-Meyer fan (n_fan C+ waves), then the characteristic net marched
downstream, C- lines from the fan's leading Mach line to the wall, each wall point
sending a new C+ line out (the reflected compression that recompresses the boattail).
Compatibility relations of axisymmetric irrotational flow (Zucrow & Hoffman, *Gas
Dynamics*, vol. 2, 1977, ch. 16; Anderson, *Modern Compressible Flow*, §11.11), in arc
length s along each characteristic:

    along C- (dr/dx = tan(theta - mu)):  d(theta + nu) = +sin(theta) sin(mu) ds / r
    along C+ (dr/dx = tan(theta + mu)):  d(theta - nu) = -sin(theta) sin(mu) ds / r

(nu the Prandtl-Meyer angle, mu = asin(1/M)); each unit process takes the coefficients
and directions as the mean of its two ends, one predictor and two corrector passes
(second order in the net's spacing). The pressure is isentropic from the free stream's
total pressure: no shock forms on the boattails checked; where the net folds (the wall's
compression waves cross before the boattail's end, ``NetError``) or the wall turns to
within 5 % of the vacuum limit (``boattail_limits.turn_limit``), the build-up keeps TR
1328's march there (``characteristics_boattail_suction``). With r0 -> infinity the
relations lose their right-hand sides and the wall pressure is the simple wave's,
``drag.expansion_pressure``, exactly.

This is an independent inviscid reference for ``drag.boattail_recompression`` (TR 1328's
second-order shock-expansion march, whose relaxation toward the free stream's pressure is
an assumption for a converging element): checked against Van Dyke's second-order theory
(NACA TN 2972) in tests/unit/design/test_boattail_characteristics.py.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from sixdof.design import boattail_viscous, drag
from sixdof.design.drag import GAMMA, prandtl_meyer
from sixdof.design.geometry import Transition, VehicleGeometry

_K = 0.5 * (GAMMA - 1.0)


class NetError(ValueError):
    """The characteristic net folded (a shock would form) or did not reach the end."""


def mach_from_nu(nu: float, guess: float = 2.0) -> float:
    """Inverse of ``drag.prandtl_meyer`` by Newton's method (dnu/dM = sqrt(M^2 - 1)/(M (1 +
    k M^2))), to 1e-13 rad; ``nu`` below the vacuum limit."""
    m = max(guess, 1.0 + 1e-9)
    for _ in range(50):
        f = prandtl_meyer(m) - nu
        dm = f * m * (1.0 + _K * m * m) / math.sqrt(m * m - 1.0)
        m_new = m - dm
        m = 0.5 * (m + 1.0) if m_new <= 1.0 else m_new
        if abs(f) < 1e-13:
            break
    return m


class _Point:
    __slots__ = ("x", "r", "theta", "nu", "mach", "mu")

    def __init__(self, x: float, r: float, theta: float, nu: float, guess: float) -> None:
        if not nu > 1e-9 or not r > 0.0:  # recompressed to sonic, or at the axis (or nan)
            raise NetError("the flow recompresses to sonic speed: a shock forms")
        self.x, self.r, self.theta, self.nu = x, r, theta, nu
        self.mach = mach_from_nu(nu, guess)
        self.mu = math.asin(1.0 / self.mach)


def _source(p: _Point) -> float:
    """sin(theta) sin(mu) / r at a point (the axisymmetric term per unit arc length)."""
    return math.sin(p.theta) * math.sin(p.mu) / p.r


def _interior(a: _Point, b: _Point) -> _Point:
    """The point where the C- line from ``a`` meets the C+ line from ``b``."""
    ta, tb = a.theta - a.mu, b.theta + b.mu  # directions at the two ends, then means
    sa, sb = _source(a), _source(b)
    p = None
    for _ in range(3):
        ca, cb = math.tan(ta), math.tan(tb)
        if not cb - ca > 1e-12:  # the two characteristics no longer meet downstream
            raise NetError("the characteristics of the net are parallel")
        x = (b.r - a.r + ca * a.x - cb * b.x) / (ca - cb)
        r = a.r + ca * (x - a.x)
        la = math.hypot(x - a.x, r - a.r)
        lb = math.hypot(x - b.x, r - b.r)
        qa, qb = (
            (sa if p is None else 0.5 * (sa + _source(p))),
            (sb if p is None else 0.5 * (sb + _source(p))),
        )
        plus = a.theta + a.nu + qa * la  # theta + nu along C-
        minus = b.theta - b.nu - qb * lb  # theta - nu along C+
        p = _Point(x, r, 0.5 * (plus + minus), 0.5 * (plus - minus), 0.5 * (a.mach + b.mach))
        ta, tb = 0.5 * (a.theta - a.mu + p.theta - p.mu), 0.5 * (b.theta + b.mu + p.theta + p.mu)
    assert p is not None
    return p


def _wall(a: _Point, r0: float, delta: float) -> _Point:
    """The point where the C- line from ``a`` meets the wall r = r0 - x tan(delta)."""
    ta, sa, tw = a.theta - a.mu, _source(a), math.tan(delta)
    p = None
    for _ in range(3):
        ca = math.tan(ta)
        x = (r0 - a.r + ca * a.x) / (ca + tw)
        r = r0 - tw * x
        la = math.hypot(x - a.x, r - a.r)
        q = sa if p is None else 0.5 * (sa + _source(p))
        plus = a.theta + a.nu + q * la
        p = _Point(x, r, -delta, plus + delta, a.mach)
        ta = 0.5 * (a.theta - a.mu + p.theta - p.mu)
    assert p is not None
    return p


@lru_cache(maxsize=4096)  # pure in its floats: a campaign that leaves the body alone pays once
def boattail_cp_characteristics(
    mach: float, r0: float, r1: float, length: float, n_fan: int = 8, n_lines: int = 40
) -> float:
    """Mean C_p over the aft-facing ring of a conical boattail (radius r0 to r1 over
    ``length``, m) behind a cylinder in a uniform stream of Mach ``mach`` > 1, by the
    method of characteristics (module docstring): the wall pressure at each wall point,
    C_p = 2 (p/p_inf - 1)/(gamma M^2), integrated over the ring by the trapezium rule in
    r^2 (the corner's value is the fan's last wave, the simple-wave pressure). ``n_lines``
    C- lines are spaced so that about that many wall points fall on the boattail; the
    default net (8 waves, 40 lines, about 4 ms) is within 6e-4 of a 64 x 320 net on the
    Arcas Robin's boattail at M 1.2-4.63 and on 7-30 deg boattails of 0.8-2.9 calibres."""
    delta = math.atan((r0 - r1) / length)
    nu_inf = prandtl_meyer(mach)
    mu_inf = math.asin(1.0 / mach)
    p0 = (1.0 + _K * mach * mach) ** (GAMMA / (GAMMA - 1.0))

    def cp(p: _Point) -> float:
        ratio = p0 / (1.0 + _K * p.mach * p.mach) ** (GAMMA / (GAMMA - 1.0))
        return 2.0 * (ratio - 1.0) / (GAMMA * mach * mach)

    fan = [
        _Point(0.0, r0, -delta * k / n_fan, nu_inf + delta * k / n_fan, mach)
        for k in range(n_fan + 1)
    ]
    # C- lines start on the fan's leading Mach line, spaced so that the n_lines-th one
    # reaches the wall near the boattail's end (planar estimate of where it lands)
    land = math.cos(mu_inf) * (1.0 + math.tan(mu_inf) / math.tan(mu_inf + delta))
    ds = length / (n_lines * land)
    prev = fan[:]  # the C+ lines' latest points (index k)
    stations = [(r0, cp(fan[-1]))]
    j = 0
    while stations[-1][0] > r1:
        j += 1
        if j > 20 * n_lines:
            raise NetError("the net did not reach the boattail's end")
        s = j * ds
        line = [_Point(s * math.cos(mu_inf), r0 + s * math.sin(mu_inf), 0.0, nu_inf, mach)]
        for k in range(1, len(prev)):
            line.append(_interior(line[-1], prev[k]))
        w = _wall(line[-1], r0, delta)
        if w.x <= line[-1].x or (len(stations) > 1 and w.r >= stations[-1][0]):
            raise NetError("the wall's compression waves crossed: a shock forms")
        line.append(w)
        stations.append((w.r, cp(w)))
        prev = line
    # trapezium in r^2 to the end station r1 (the last interval cut at r1 linearly)
    (ra, ca), (rb, cb) = stations[-2], stations[-1]
    c1 = ca + (cb - ca) * (ra - r1) / (ra - rb)
    stations[-1] = (r1, c1)
    num = sum(
        0.5 * (c_a + c_b) * (r_a * r_a - r_b * r_b)
        for (r_a, c_a), (r_b, c_b) in zip(stations[:-1], stations[1:], strict=True)
    )
    return num / (r0 * r0 - r1 * r1)


def _straight(part: Transition) -> bool:
    """Whether a transition's wall is a cone: conical, or a curved shape whose 201-node
    contour lies on its chord within 1e-9 of the radius (a parabola with K = 0)."""
    if part.shape == "conical":
        return True
    x, r = part.profile(201)
    chord = r[0] + (r[-1] - r[0]) * (x - x[0]) / (x[-1] - x[0])
    return bool(np.max(np.abs(r - chord)) <= 1e-9 * max(abs(r[0]), abs(r[-1])))


def characteristics_boattail_suction(
    g: VehicleGeometry, j: int, mach: float, ring: float, a_ref: float, layer: bool
) -> float:
    """C_p on A_ref of boattail part ``j``'s aft-facing area ``ring`` (/A_ref), M > 1:
    the mean C_p of ``boattail_cp_characteristics`` times ``ring``, on the displacement
    body when ``layer`` (the cone through the effective radii of
    ``boattail_viscous.displacement_radius`` at the two ends, the held layer of
    ``boattail_viscous.displaced_boattail_suction``) or on the wall. A curved boattail
    keeps the second-order march (``displaced_boattail_suction`` or
    ``drag.boattail_suction``): the net here has a straight wall (``_straight``); so
    does a cone whose wall turns to within 5 % of the vacuum limit or whose net folds
    (``NetError``)."""
    from sixdof.design.boattail_limits import turn_limit

    part = g.body[j]
    assert isinstance(part, Transition)
    r0, r1 = 0.5 * part.fore_diameter_m, 0.5 * part.aft_diameter_m
    if _straight(part) and r0 > r1:
        if layer:
            a_theta = boattail_viscous.momentum_area_at(g, j, mach, a_ref)
            r0, r1 = (boattail_viscous.displacement_radius(r, a_theta, mach) for r in (r0, r1))
        if math.atan2(r0 - r1, part.length_m) < 0.95 * turn_limit(mach):
            try:
                return boattail_cp_characteristics(mach, r0, r1, part.length_m) * ring
            except NetError:
                pass
    if layer:
        return boattail_viscous.displaced_boattail_suction(g, j, mach, ring, a_ref)
    return drag.boattail_suction(part, mach, ring)
