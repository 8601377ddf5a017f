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

The net is compiled (numba, ``core.jit.jit``): points are rows of preallocated arrays, a
folded net returns a status code that ``boattail_cp_characteristics`` raises as
``NetError``; about 0.17 ms per net on the Arcas Robin's boattail (3.2 ms in the pure
Python it replaced, whose values tests/unit/design/test_boattail_net_compiled.py pins to
1e-12; 0.28 ms before each point's Mach number started from its neighbour's,
``_mach_near``, with dM/dnu kept per point). The kernel calls nothing
outside this file, so numba's own per-file cache stamp keeps it honest (the file is not in
``core.jit.COMPILED_FILES``: an edit here does not recompile the flight loop).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from sixdof.core.jit import jit
from sixdof.design import boattail_viscous, drag
from sixdof.design.drag import GAMMA
from sixdof.design.geometry import Transition, VehicleGeometry

_K = 0.5 * (GAMMA - 1.0)
_G = (GAMMA + 1.0) / (GAMMA - 1.0)  # drag.prandtl_meyer's constant

# Status codes of the compiled net (0: it holds), and the NetError each one raises.
_HOLDS, _SONIC, _PARALLEL, _CROSSED, _SHORT = 0, 1, 2, 3, 4
_MESSAGES = {
    _SONIC: "the flow recompresses to sonic speed: a shock forms",
    _PARALLEL: "the characteristics of the net are parallel",
    _CROSSED: "the wall's compression waves crossed: a shock forms",
    _SHORT: "the net did not reach the boattail's end",
}


class NetError(ValueError):
    """The characteristic net folded (a shock would form) or did not reach the end."""


@jit
def _prandtl_meyer(mach: float) -> float:
    """``drag.prandtl_meyer`` compiled (the same closed form and operation order, pinned
    bit for bit to it in the tests): nu(M), rad."""
    b = math.sqrt(mach * mach - 1.0)
    return math.sqrt(_G) * math.atan(b / math.sqrt(_G)) - math.atan(b)


@jit
def _mach_near(nu: float, mach: float, nu_m: float, slope: float) -> float:
    """Mach number of Prandtl-Meyer angle ``nu`` (rad) by Newton's method from a flow state
    near it (``mach``, its nu_m = nu(mach) and slope dM/dnu = M (1 + k M^2)/sqrt(M^2 - 1)).
    The start is the Taylor series of M(nu) to second order from that state, M'' = M'^2
    (1/M + 2 k M/(1 + k M^2) - M/(M^2 - 1)): its error, of order M''' dnu^3 (growing as
    (M^2 - 1)^-2 near M = 1), is below round-off where the step is below 1e-6 min(1, M^2 -
    1) (as in most of the net's corrector passes, whose Mach numbers move by 1e-9 to 1e-5
    from the previous pass's: tests/unit/design/test_boattail_net_compiled.py checks it
    against Newton's own fixed point over M 1.001-50), and Newton's steps follow
    otherwise, to a step below 1e-9 (the error then about (nu''/(2 nu')) 1e-18, below
    1e-15 for M >= 1.001; the net's points have nu > 1e-9)."""
    d, q = nu - nu_m, 1.0 + _K * mach * mach
    curve = slope * slope * (1.0 / mach + 2.0 * _K * mach / q - mach / (mach * mach - 1.0))
    dm = -d * (slope + 0.5 * curve * d)
    m = mach - dm
    if abs(dm) < 1e-6 * min(1.0, mach * mach - 1.0) and m > 1.0:
        return m
    m = 0.5 * (mach + 1.0) if m <= 1.0 else m
    for _ in range(50):
        b = math.sqrt(m * m - 1.0)  # _prandtl_meyer's expression, sharing b with the slope
        f = math.sqrt(_G) * math.atan(b / math.sqrt(_G)) - math.atan(b) - nu
        dm = f * m * (1.0 + _K * m * m) / b
        m_new = m - dm
        m = 0.5 * (m + 1.0) if m_new <= 1.0 else m_new
        if abs(dm) < 1e-9:
            break
    return m


@jit
def _slope(mach: float) -> float:
    """dM/dnu = M (1 + k M^2)/sqrt(M^2 - 1) of the Prandtl-Meyer function."""
    return mach * (1.0 + _K * mach * mach) / math.sqrt(mach * mach - 1.0)


def mach_from_nu(nu: float, guess: float = 2.0) -> float:
    """Inverse of ``drag.prandtl_meyer`` by Newton's method (``_mach_near``) from ``guess``
    (> 1); ``nu`` below the vacuum limit."""
    g = max(float(guess), 1.0 + 1e-9)
    return float(_mach_near(float(nu), g, _prandtl_meyer(g), _slope(g)))


@jit
def _point(
    net: np.ndarray, i: int, x: float, r: float, theta: float, nu: float, near: np.ndarray
) -> int:
    """Fill row ``i`` of ``net`` (columns x, r, theta, nu, M, mu, sin(theta) sin(mu) / r,
    dM/dnu: m, m, rad, rad, -, rad, 1/m, 1/rad) with a point of the flow, its Mach number
    by Newton from the point ``near`` (a row in these columns; may be row ``i`` itself);
    status ``_SONIC`` where the flow has recompressed to sonic speed or the point is at
    the axis (or nan)."""
    if not nu > 1e-9 or not r > 0.0:
        return _SONIC
    mach = _mach_near(nu, near[4], near[3], near[7])
    net[i, 0], net[i, 1], net[i, 2], net[i, 3], net[i, 4] = x, r, theta, nu, mach
    net[i, 5] = math.asin(1.0 / mach)
    net[i, 6] = math.sin(theta) / (mach * r)  # the axisymmetric term per unit arc, sin(mu) = 1/M
    net[i, 7] = _slope(mach)
    return _HOLDS


@jit
def _interior(a: np.ndarray, b: np.ndarray, net: np.ndarray, i: int) -> int:
    """Row ``i`` of ``net``: the point where the C- line from point ``a`` meets the C+ line
    from point ``b`` (rows in ``_point``'s columns); status ``_PARALLEL`` where the two no
    longer meet downstream."""
    ta, tb = a[2] - a[5], b[2] + b[5]  # directions at the two ends, then means
    sa, sb = a[6], b[6]
    qa, qb = sa, sb
    for it in range(3):
        ca, cb = math.tan(ta), math.tan(tb)
        if not cb - ca > 1e-12:
            return _PARALLEL
        x = (b[1] - a[1] + ca * a[0] - cb * b[0]) / (ca - cb)
        r = a[1] + ca * (x - a[0])
        la = math.sqrt((x - a[0]) ** 2 + (r - a[1]) ** 2)  # hypot: slower, the same to an ulp
        lb = math.sqrt((x - b[0]) ** 2 + (r - b[1]) ** 2)
        if it > 0:
            qa, qb = 0.5 * (sa + net[i, 6]), 0.5 * (sb + net[i, 6])
        plus = a[2] + a[3] + qa * la  # theta + nu along C-
        minus = b[2] - b[3] - qb * lb  # theta - nu along C+
        nu = 0.5 * (plus - minus)
        near = net[i] if it > 0 else (a if abs(nu - a[3]) <= abs(nu - b[3]) else b)
        status = _point(net, i, x, r, 0.5 * (plus + minus), nu, near)
        if status != _HOLDS:
            return status
        p = net[i]
        ta, tb = 0.5 * (a[2] - a[5] + p[2] - p[5]), 0.5 * (b[2] + b[5] + p[2] + p[5])
    return _HOLDS


@jit
def _wall(a: np.ndarray, r0: float, delta: float, net: np.ndarray, i: int) -> int:
    """Row ``i`` of ``net``: the point where the C- line from point ``a`` meets the wall
    r = r0 - x tan(delta)."""
    ta, sa, tw = a[2] - a[5], a[6], math.tan(delta)
    q = sa
    for it in range(3):
        ca = math.tan(ta)
        x = (r0 - a[1] + ca * a[0]) / (ca + tw)
        r = r0 - tw * x
        la = math.sqrt((x - a[0]) ** 2 + (r - a[1]) ** 2)  # hypot: slower, the same to an ulp
        if it > 0:
            q = 0.5 * (sa + net[i, 6])
        plus = a[2] + a[3] + q * la
        status = _point(net, i, x, r, -delta, plus + delta, net[i] if it > 0 else a)
        if status != _HOLDS:
            return status
        ta = 0.5 * (a[2] - a[5] + net[i, 2] - net[i, 5])
    return _HOLDS


@jit
def _cp(net: np.ndarray, i: int, mach: float, p0: float) -> float:
    """C_p = 2 (p/p_inf - 1)/(gamma M^2) at row ``i``, isentropic from the total pressure
    p0/p_inf = (1 + k M^2)^(gamma/(gamma - 1))."""
    m = net[i, 4]
    ratio = p0 / (1.0 + _K * m * m) ** (GAMMA / (GAMMA - 1.0))
    return 2.0 * (ratio - 1.0) / (GAMMA * mach * mach)


@jit
def _march(
    mach: float, r0: float, r1: float, length: float, n_fan: int, n_lines: int
) -> tuple[int, float]:
    """(status, mean C_p) of ``boattail_cp_characteristics``: the fan, the C- lines one by
    one (each overwriting the previous line's buffer but the one it reads), the wall
    stations and their trapezium in r^2."""
    delta = math.atan((r0 - r1) / length)
    nu_inf = _prandtl_meyer(mach)
    mu_inf = math.asin(1.0 / mach)
    p0 = (1.0 + _K * mach * mach) ** (GAMMA / (GAMMA - 1.0))
    rows = n_fan + 2 + 20 * n_lines  # the longest line: fan, one point per line, the wall
    prev, line = np.empty((rows, 8)), np.empty((rows, 8))
    free = np.zeros(8)  # the free stream: where the fan's Newton starts
    free[3], free[4], free[7] = nu_inf, mach, _slope(mach)
    for k in range(n_fan + 1):
        near = prev[k - 1] if k > 0 else free
        status = _point(prev, k, 0.0, r0, -delta * k / n_fan, nu_inf + delta * k / n_fan, near)
        if status != _HOLDS:
            return status, math.nan
    st_r, st_c = np.empty(20 * n_lines + 1), np.empty(20 * n_lines + 1)
    st_r[0], st_c[0] = r0, _cp(prev, n_fan, mach, p0)
    # C- lines start on the fan's leading Mach line, spaced so that the n_lines-th one
    # reaches the wall near the boattail's end (planar estimate of where it lands)
    land = math.cos(mu_inf) * (1.0 + math.tan(mu_inf) / math.tan(mu_inf + delta))
    ds = length / (n_lines * land)
    n = n_fan + 1  # points on the previous line
    j = 0
    while st_r[j] > r1:
        j += 1
        if j > 20 * n_lines:
            return _SHORT, math.nan
        s = j * ds
        status = _point(line, 0, s * math.cos(mu_inf), r0 + s * math.sin(mu_inf), 0.0, nu_inf, free)
        for k in range(1, n):
            if status != _HOLDS:
                return status, math.nan
            status = _interior(line[k - 1], prev[k], line, k)
        if status == _HOLDS:
            status = _wall(line[n - 1], r0, delta, line, n)
        if status != _HOLDS:
            return status, math.nan
        if line[n, 0] <= line[n - 1, 0] or (j > 1 and line[n, 1] >= st_r[j - 1]):
            return _CROSSED, math.nan
        st_r[j], st_c[j] = line[n, 1], _cp(line, n, mach, p0)
        prev, line = line, prev
        n += 1
    # trapezium in r^2 to the end station r1 (the last interval cut at r1 linearly)
    ra, ca, rb, cb = st_r[j - 1], st_c[j - 1], st_r[j], st_c[j]
    st_r[j], st_c[j] = r1, ca + (cb - ca) * (ra - r1) / (ra - rb)
    num = 0.0
    for i in range(j):
        num += 0.5 * (st_c[i] + st_c[i + 1]) * (st_r[i] * st_r[i] - st_r[i + 1] * st_r[i + 1])
    return _HOLDS, num / (r0 * r0 - r1 * r1)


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
    default net (8 waves, 40 lines) is within 6e-4 of a 64 x 320 net on the Arcas
    Robin's boattail at M 1.2-4.63 and on 7-30 deg boattails of 0.8-2.9 calibres.
    Compiled (``_march``); ``NetError`` where the net folds or does not reach the end."""
    if not (mach > 1.0 and r0 > r1 and length > 0.0 and n_fan >= 1 and n_lines >= 1):
        raise ValueError(
            f"boattail_cp_characteristics: mach = {mach}, r0 = {r0}, r1 = {r1}, "
            f"length = {length}: expected M > 1, r0 > r1, length > 0, n_fan, n_lines >= 1"
        )
    status, cp = _march(float(mach), float(r0), float(r1), float(length), int(n_fan), int(n_lines))
    if status != _HOLDS:
        raise NetError(_MESSAGES[status])
    return float(cp)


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
