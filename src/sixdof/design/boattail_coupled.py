"""Supersonic boattail with the boundary layer's growth through it (docs/aerodynamics.md §3).

``boattail_viscous`` holds the layer's momentum area fixed along the boattail. Here it
follows the momentum integral with its pressure-gradient term, coupled to the TR 1328
march on the displacement body, element by element (a direct-inverse, space-marching
viscous-inviscid interaction in the sense of Crocco & Lees, J. Aero. Sci. 19, 1952):

* the von Karman momentum integral of an axisymmetric compressible layer in areas
  (A_theta = int rho u/(rho_e u_e)(1 - u/u_e) 2 pi (r + y) dy, A* the same with
  1 - rho u/(rho_e u_e); White, Viscous Fluid Flow, 3rd ed., eq. 6-21 and its
  axisymmetric form): d(rho_e u_e^2 A_theta)/ds = 2 pi r tau_w - A* dp_e/ds, i.e. with
  dp_e = -rho_e u_e du_e and d rho_e/rho_e = -M_e^2 du_e/u_e,
  dA_theta/ds = pi r c_f - (2 + H_A - M_e^2) A_theta (1/u_e) du_e/ds, H_A = A*/A_theta;
  thin (A_theta = 2 pi r theta) it is dtheta/ds + theta/r dr/ds + (2 + H - M_e^2)
  theta/u_e du_e/ds = c_f/2. Across a Prandtl-Meyer turn (zero length, no friction)
  it is integrated in M_e: d ln u_e = dM/(M (1 + (g-1)/2 M^2));
* H_A of the profile ``boattail_viscous`` uses (1/7 power, adiabatic Crocco-Busemann
  density at the local edge Mach number, areas on the ring), so the layer stays in that
  family and only its thickness and edge Mach change;
* the local c_f = d(C_F x)/dx of the run's mean law (``local_friction``) with the local
  edge Mach number's compressibility, on the local edge dynamic pressure;
* the march (``drag.recompression_element``) on the displacement body, element by
  element: each element's aft effective radius r_eff = sqrt(r_w^2 + A*/pi) is solved
  for so that the pressure it causes thickens the layer to exactly that radius
  (regula falsi, Illinois, to 1e-9 of the radius). Where the layer thickens as the
  flow expands (dA*/dM_e > 0: on the Arcas Robin from about M 1.5) the corner's
  expansion is then spread over a length set by the layer itself, not by the mesh (a
  corner smeared inside the layer, Crocco & Lees's supercritical interaction). Where it
  thins, the interaction reaches upstream of the corner, which a march cannot take:
  there (``thickens_at_corner`` false) ``boattail_viscous``'s held layer is kept, and an
  element that cannot be bracketed holds its displacement area through its pressure
  change;
* the wall's pressure is the displacement body's at the same station (thin-layer:
  no pressure change across it), integrated exactly over the wall's aft-facing ring.

Left out: separation, the pressure change across a thick layer at the corner (its
streamline curvature), upstream influence (a layer that thins as it expands), laminar runs.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import lru_cache, partial

from sixdof.design import drag
from sixdof.design.boattail_viscous import (
    displaced_boattail_suction,
    momentum_area_at,
    profile_moments,
)
from sixdof.design.geometry import Transition, VehicleGeometry
from sixdof.design.memo import per_body

#: Mach grid of the tabulated profile moments (linear interpolation: 7e-6 relative)
MOMENT_STEP = 0.01
MOMENT_MAX = 12.0
#: elements on a boattail (40: the Arcas suction within 0.2 % of 160's)
ELEMENTS = 40
#: the largest compression turn (rad) of the displacement body at a node in the search
MAX_COMPRESSION = 0.1
_K = 0.5 * (drag.GAMMA - 1.0)


@lru_cache(maxsize=1)
def _moment_table() -> tuple[tuple[float, float, float, float], ...]:
    n = int(round(MOMENT_MAX / MOMENT_STEP))
    return tuple(profile_moments(i * MOMENT_STEP) for i in range(n + 1))


def moments_at(mach: float) -> tuple[float, float, float, float]:
    """``profile_moments`` (d1, d2, th1, th2) linearly interpolated on a 0.01 Mach grid
    (the march asks at every station's own edge Mach number)."""
    table = _moment_table()
    u = min(max(mach, 0.0), MOMENT_MAX - MOMENT_STEP) / MOMENT_STEP
    i = int(u)
    w = u - i
    a, b = table[i], table[i + 1]
    return (
        a[0] + w * (b[0] - a[0]),
        a[1] + w * (b[1] - a[1]),
        a[2] + w * (b[2] - a[2]),
        a[3] + w * (b[3] - a[3]),
    )


def layer_areas(r: float, a_theta: float, mach: float) -> tuple[float, float]:
    """(A*, delta) in (m^2, m) of a 1/7-power layer of momentum area ``a_theta`` on a wall
    of radius ``r`` at edge Mach ``mach``: delta from 2 pi (r th1 delta + th2 delta^2) =
    A_theta, A* = 2 pi (r d1 delta + d2 delta^2) (as ``displacement_radius``)."""
    if a_theta <= 0.0:
        return 0.0, 0.0
    d1, d2, th1, th2 = moments_at(mach)
    b, c = r * th1, a_theta / (2.0 * math.pi)
    delta = 2.0 * c / (b + math.sqrt(b * b + 4.0 * th2 * c))
    return 2.0 * math.pi * (r * d1 * delta + d2 * delta * delta), delta


def _dlog_area(a_theta: float, r: float, mach: float) -> float:
    """d ln A_theta / dM_e of the momentum integral without friction:
    -(2 + H_A - M^2) / (M (1 + (g-1)/2 M^2))."""
    h_a = layer_areas(r, a_theta, mach)[0] / a_theta
    return -(2.0 + h_a - mach * mach) / (mach * (1.0 + _K * mach * mach))


def grow_through(a_theta: float, r: float, m_a: float, m_b: float) -> float:
    """Momentum area (m^2) after the edge Mach number goes from ``m_a`` to ``m_b`` at
    radius ``r`` with no friction (a turn, or an element's pressure change): the momentum
    integral's pressure-gradient term integrated in M by the midpoint rule, steps of at
    most 1 % in M (2e-5 relative against a closed form, the tests)."""
    if a_theta <= 0.0 or m_a == m_b:
        return a_theta
    n = max(1, math.ceil(abs(math.log(m_b / m_a)) / 0.01))
    h = (m_b - m_a) / n
    log_a, m = math.log(a_theta), m_a
    for _ in range(n):
        k1 = _dlog_area(math.exp(log_a), r, m)
        log_a += h * _dlog_area(math.exp(log_a + 0.5 * h * k1), r, m + 0.5 * h)
        m += h
    return math.exp(log_a)


def momentum_area_of(r: float, a_star: float, mach: float) -> float:
    """The inverse of ``layer_areas``: the momentum area (m^2) of the layer whose
    displacement area is ``a_star`` (m^2) on radius ``r`` at edge Mach ``mach``."""
    if a_star <= 0.0:
        return 0.0
    d1, d2, th1, th2 = moments_at(mach)
    b, c = r * d1, a_star / (2.0 * math.pi)
    delta = 2.0 * c / (b + math.sqrt(b * b + 4.0 * d2 * c))
    return 2.0 * math.pi * (r * th1 * delta + th2 * delta * delta)


def _element(
    mach: float,
    state: tuple[float, float, float, float],
    a_theta: float,
    wall: tuple[float, float, float, float],
    r_eff: float,
    cf: Callable[[float], float],
    first: bool,
    y: float,
    hold: bool = False,
) -> tuple[float, tuple[float, float, float, float], tuple[float, ...], float]:
    """One element: the march from the displacement body's (xa, ``r_eff``) to (xb, ``y``),
    ``wall`` = (xa, ra, xb, rb) the wall's; the layer through its fore corner's turn, then
    friction and the pressure change along it. Returns (y - the radius the layer reaches,
    the march's state and element answer, the momentum area at xb). ``hold``: the
    displacement area held through the pressure change instead (the direct step's)."""
    xa, ra, xb, rb = wall
    new, elem = drag.recompression_element(mach, state, xa, r_eff, xb, y, first)
    m_turn, m_end = elem[4], new[0]
    a = a_theta if hold else grow_through(a_theta, ra, state[0], m_turn)
    ds = math.hypot(xb - xa, ra - rb)
    friction = math.pi * 0.5 * (ra + rb) * cf(m_turn) * ds if a > 0.0 else 0.0
    if hold:
        a_star0 = layer_areas(ra, a_theta, state[0])[0]
        h_a = a_star0 / a_theta if a_theta > 0.0 else 0.0
        a_star = a_star0 + h_a * friction
        a = momentum_area_of(rb, a_star, m_end)
    else:
        a = grow_through(a + friction, 0.5 * (ra + rb), m_turn, m_end)
        a_star = layer_areas(rb, a, m_end)[0]
    return y - math.sqrt(rb * rb + a_star / math.pi), new, elem, a


def coupled_suction(
    mach: float,
    x: list[float],
    r: list[float],
    a_theta0: float,
    cf: Callable[[float], float],
    iterations: int = 60,
) -> tuple[float, list[float], list[float]]:
    """Mean C_p over the wall's aft-facing area of the boattail (x, r) (m, wall contour,
    behind a cylinder of radius r[0]) at free-stream Mach ``mach`` > 1, with the layer of
    momentum area ``a_theta0`` (m^2) at its start grown through it (module docstring);
    ``cf`` the local skin friction on the edge's dynamic pressure, of the edge Mach. Returns
    (mean C_p, effective radii, momentum areas) at the nodes. No layer: the wall's
    ``drag.boattail_recompression`` (to rounding)."""
    r_eff = [math.sqrt(r[0] ** 2 + layer_areas(r[0], a_theta0, mach)[0] / math.pi)]
    areas = [a_theta0]
    state = (mach, 1.0, 0.0, 0.0)
    num = den = 0.0
    for i in range(len(x) - 1):
        dx = x[i + 1] - x[i]
        wall = (x[i], r[i], x[i + 1], r[i + 1])
        run = partial(_element, mach, state, areas[i], wall, r_eff[i], cf, i == 0)
        # the search stays within a 0.1 rad compression of the element ahead: a stronger
        # one would take the layer back below the Mach number where it thickens as it
        # expands (a second, spurious root)
        top = r_eff[i] - dx * math.tan(state[3] - MAX_COMPRESSION)
        # the displacement body's slope continued (its displacement, on the first)
        guess = 2.0 * r_eff[i] - r_eff[i - 1] if i > 0 else r_eff[0] - r[0] + r[1]
        y, (state, elem, a) = _solve(run, r[i + 1], top, guess, iterations)
        r_eff.append(y)
        areas.append(a)
        c, rate, length = elem[:3]
        tan_w = (r[i] - r[i + 1]) / dx
        j1, j2 = drag.relaxation_moments(rate * length / dx, dx)  # the decay along x
        num -= c * tan_w * (r[i] * j1 - tan_w * j2)
        den += 0.5 * (r[i] ** 2 - r[i + 1] ** 2)
    cp = 2.0 * num / den / (drag.GAMMA * mach * mach) if den > 0.0 else 0.0
    return cp, r_eff, areas


_Run = Callable[..., tuple[float, tuple[float, float, float, float], tuple[float, ...], float]]


def _solve(
    run: _Run, lo: float, hi: float, guess: float, iterations: int
) -> tuple[float, tuple[tuple[float, float, float, float], tuple[float, ...], float]]:
    """Root in [``lo``, ``hi``] of the residual ``run(y)[0]`` = y - r_eff(y) of one
    element, r_eff the radius the layer reaches when the march runs to y. Where the layer
    thickens as the flow expands (dA*/dM_e > 0), r_eff falls as y rises, so from the
    ``guess`` y0, [y0, r_eff(y0)] (or the search's end ``hi`` or ``lo``) brackets the
    root: regula falsi (Illinois) to 1e-9 of the radius. Where it thins no root need
    exist on a fine mesh (the interaction would reach upstream): the element then holds
    the layer's displacement area through its pressure change (``_element``'s ``hold``:
    dA*/dM_e = 0, the neutral layer between the two), a fixed point in y. Returns (y,
    rest of ``run``'s answer at y)."""
    y0 = min(max(guess, lo), hi)
    ans0 = run(y0)
    f0 = ans0[0]
    if f0 == 0.0:  # no layer: the wall
        return y0, ans0[1:]
    y1 = min(max(y0 - f0, lo), hi)
    ans1 = run(y1)
    if (ans1[0] > 0.0) == (f0 > 0.0) and y1 != (end := hi if f0 < 0.0 else lo):
        y1 = end
        ans1 = run(y1)
    if ans1[0] == 0.0 or (ans1[0] > 0.0) == (f0 > 0.0):  # not bracketed: hold the layer
        y = y0
        for _ in range(4):  # the held layer hardly depends on y: a fixed point
            y -= run(y, hold=True)[0]
        return y, run(y, hold=True)[1:]
    (lo, f_lo), (hi, f_hi) = sorted(((y0, f0), (y1, ans1[0])), key=lambda t: t[1])
    side, y, ans = 0, y1, ans1
    for _ in range(iterations):
        y = hi - f_hi * (hi - lo) / (f_hi - f_lo)
        ans = run(y)
        f = ans[0]
        if abs(f) <= 1e-9 * y:
            break
        if f > 0.0:
            hi, f_hi = y, f
            f_lo = 0.5 * f_lo if side == 1 else f_lo
            side = 1
        else:
            lo, f_lo = y, f
            f_hi = 0.5 * f_hi if side == -1 else f_hi
            side = -1
    return y, ans[1:]


def grown_boattail_suction(
    g: VehicleGeometry, j: int, mach: float, ring: float, a_ref: float
) -> float:
    """C_p on A_ref of boattail part ``j``'s aft-facing area ``ring`` (/A_ref), M > 1, with
    the layer grown through it (``coupled_suction`` on ``ELEMENTS`` elements of its
    contour, the momentum area at its start ``boattail_viscous.momentum_area_at``'s).
    Remembered per body, Mach number and friction settings (a campaign that draws on the
    fins solves each Mach number's boattail once)."""
    return _grown(g, j, mach, ring, a_ref, g.roughness_m, g.reynolds_per_m, g.reynolds_altitude_m)


@per_body  # reads the nose, the body stack and (passed by value) the friction settings
def _grown(
    g: VehicleGeometry, j: int, mach: float, ring: float, a_ref: float, *friction: object
) -> float:
    part = g.body[j]
    assert isinstance(part, Transition)
    a_theta = momentum_area_at(g, j, mach, a_ref)
    x0 = g.sections()[j][0]
    cf = partial(local_friction, g, x0, mach)
    x, r = part.profile(ELEMENTS + 1)
    if not thickens_at_corner(mach, float(x[1] - x[0]), float(r[0] - r[1]), float(r[0]), a_theta):
        return displaced_boattail_suction(g, j, mach, ring, a_ref)
    return coupled_suction(mach, x.tolist(), r.tolist(), a_theta, cf)[0] * ring


def local_friction(g: VehicleGeometry, x0: float, mach: float, m_e: float) -> float:
    """Local skin friction at the run length ``x0`` (m) on the edge's dynamic pressure:
    d(C_F x)/dx of ``drag.skin_friction_coefficient`` (the mean law of the momentum area
    ahead, so a boattail of zero angle continues the run exactly), by a central difference
    of 1e-4 x0, with the compressibility of the local edge Mach ``m_e`` at the free
    stream's ``mach`` Reynolds number per length."""
    h = 1e-4 * x0

    def cfx(x: float) -> float:
        re_x = drag.reynolds_number(g, mach, x)
        return drag.skin_friction_coefficient(re_x, x, g.roughness_m, m_e) * x

    return (cfx(x0 + h) - cfx(x0 - h)) / (2.0 * h)


def thickens_at_corner(mach: float, dx: float, dr: float, r: float, a_theta: float) -> bool:
    """Whether the layer (momentum area ``a_theta``, m^2, radius ``r``) leaves the wall's
    corner turn atan(dr/dx) at free-stream Mach ``mach`` with a larger displacement area
    than it met it (the momentum integral through the Prandtl-Meyer turn): where it does
    the coupled march is posed (the corner smeared downstream); where it thins, the
    interaction would reach upstream (``boattail_viscous``'s held layer is used)."""
    m_turn = drag.expanded_mach(mach, math.atan2(dr, dx))
    after = layer_areas(r, grow_through(a_theta, r, mach, m_turn), m_turn)[0]
    return a_theta > 0.0 and after > layer_areas(r, a_theta, mach)[0]
