"""Supersonic boattail suction on the displacement body (docs/aerodynamics.md §3).

The inviscid flow over a boattail sees the body thickened by the boundary layer's
displacement (the displacement body, Lighthill, J. Fluid Mech. 4, 1958; the effective body
of viscous-inviscid boattail analyses, e.g. Chow, Bober & Anderson, AIAA 75-63, 1975).
Behind a long cylinder the turbulent layer is a sizeable fraction of the radius, and as the
boattail converges the same momentum deficit crowds into a smaller circumference, so the
displacement grows from the boattail's start to its end and the effective boattail is
shallower than the wall: its expansion, and the suction on the wall, are smaller.

The model, first order in the layer (one pass, no iteration with the pressure it causes):

* the layer's momentum area at the boattail's start from the body's own friction ahead of
  it (the momentum integral at zero pressure gradient), A_theta = C_F S_wet / 2, with C_F
  ``drag.skin_friction_coefficient`` at the run length's Reynolds number (the friction of
  §3: turbulent from the tip, compressible by the reference temperature);
* the 1/7-power velocity profile u/U = (y/delta)^(1/7) with the adiabatic Crocco-Busemann
  temperature T/T_e = 1 + r (gamma - 1)/2 M^2 (1 - (u/U)^2), r = 0.89 (the friction's
  recovery factor), edge state the free stream's; areas taken exactly on the ring,
  2 pi (r + y) dy, so a layer as thick as the radius is allowed (transverse curvature);
* along the boattail the momentum area is held (its friction over a boattail length is
  neglected beside the run's, and so is the pressure gradient's term): at each station the
  thickness delta solves 2 pi (r th1 delta + th2 delta^2) = A_theta and the displacement
  area is A* = 2 pi (r d1 delta + d2 delta^2) (th1, th2, d1, d2 the profile's moments);
  the effective radius is sqrt(r^2 + A*/pi), at the boattail's two ends, the
  displacement linear in r between them;
* the second-order shock-expansion march (``drag.boattail_recompression``) on the
  effective contour gives the mean C_p, applied to the wall's aft-facing ring.

With no layer (A_theta -> 0) it is ``drag.boattail_recompression`` on the wall exactly.
Left out: the growth of the layer through the corner's expansion and along the boattail
(the momentum integral's pressure-gradient term, -(2 + H - M_e^2) theta dU_e/U_e; the
option ``Methods.boattail_layer_growth``, ``boattail_coupled``, adds it), separation at
the boattail's end, and laminar runs.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import numpy as np

from sixdof.design import drag
from sixdof.design.geometry import Transition, VehicleGeometry

#: 1/7-power turbulent profile (Schlichting, Boundary-Layer Theory, ch. 21) and the
#: recovery factor of the adiabatic wall (the friction's, ``drag.skin_friction_coefficient``).
PROFILE_EXPONENT = 7.0
RECOVERY_FACTOR = 0.89
_U, _W = np.polynomial.legendre.leggauss(48)
_U, _W = 0.5 * (_U + 1.0), 0.5 * _W  # Gauss-Legendre on u/U in [0, 1]


@lru_cache(maxsize=256)  # a pure function of Mach: both ends and every run share it
def profile_moments(mach: float) -> tuple[float, float, float, float]:
    """(d1, d2, th1, th2) of the 1/7-power profile with the adiabatic Crocco-Busemann
    density at edge Mach ``mach``: d1 = int_0^1 (1 - rho u/(rho_e U)) d(eta), d2 the same
    times eta, th1 = int rho u/(rho_e U)(1 - u/U) d(eta), th2 the same times eta, eta =
    y/delta; so delta* = d1 delta, theta = th1 delta on a plate. Integrated in u/U (eta =
    (u/U)^7, d(eta) = 7 (u/U)^6 d(u/U): polynomial times 1/T, Gauss-Legendre, 48 points).
    M -> 0: d1 = 1/8, th1 = 7/72 (H = 9/7)."""
    n = PROFILE_EXPONENT
    u = _U
    t = 1.0 + RECOVERY_FACTOR * 0.5 * (drag.GAMMA - 1.0) * mach * mach * (1.0 - u * u)
    eta, deta = u**n, _W * n * u ** (n - 1.0)
    f_d, f_t = 1.0 - u / t, (u / t) * (1.0 - u)
    return (
        float(np.dot(f_d, deta)),
        float(np.dot(f_d * eta, deta)),
        float(np.dot(f_t, deta)),
        float(np.dot(f_t * eta, deta)),
    )


def displacement_radius(r: float, momentum_area: float, mach: float) -> float:
    """Effective radius (m) of a body of radius ``r`` under a layer of momentum area
    ``momentum_area`` (m^2): delta from 2 pi (r th1 delta + th2 delta^2) = A_theta, then
    sqrt(r^2 + A*/pi), A* = 2 pi (r d1 delta + d2 delta^2) (``profile_moments``). Thin
    layer (delta << r): r + delta*, delta* = (d1/th1) A_theta/(2 pi r)."""
    if momentum_area <= 0.0:
        return r
    d1, d2, th1, th2 = profile_moments(mach)
    b, c = r * th1, momentum_area / (2.0 * math.pi)
    delta = 2.0 * c / (b + math.sqrt(b * b + 4.0 * th2 * c))  # the positive root
    a_star = 2.0 * math.pi * (r * d1 * delta + d2 * delta * delta)
    return math.sqrt(r * r + a_star / math.pi)


def momentum_area_at(g: VehicleGeometry, j: int, mach: Any, a_ref: float) -> Any:
    """Momentum area (m^2) of the body's layer at the start of body part ``j``: the
    momentum integral at zero pressure gradient, A_theta = D_f/(rho U^2) = C_F S_wet/2,
    with S_wet the nose's and parts' ahead of ``j`` and C_F the turbulent flat plate's of
    ``drag.skin_friction_coefficient`` at the run length's Reynolds number (``mach`` a
    float or an array: every Mach number at once, elementwise)."""
    x0 = g.sections()[j][0]
    a = drag.body_wetted_area(g, a_ref, parts=j)
    cf = drag.skin_friction_coefficient(drag.reynolds_number(g, mach, x0), x0, g.roughness_m, mach)
    return 0.5 * cf * a


def displaced_boattail_suction(
    g: VehicleGeometry, j: int, mach: float, ring: float, a_ref: float
) -> float:
    """C_p on A_ref of boattail part ``j``'s aft-facing area ``ring`` (/A_ref), M > 1: the
    mean C_p of ``drag.boattail_recompression`` on the displacement body times ``ring``.
    The displacement r_eff - r is ``displacement_radius``'s at the two ends and linear in
    r between them (a cone's effective body is then the cone through its ends, and a
    curved boattail's 201 profile nodes move alike; the exact map at every node differs
    by 0.3-0.6 % in the Arcas Robin's suction). Equal to ``drag.boattail_suction`` with
    no layer."""
    part = g.body[j]
    assert isinstance(part, Transition)
    a_theta = momentum_area_at(g, j, mach, a_ref)
    r0, r1 = 0.5 * part.fore_diameter_m, 0.5 * part.aft_diameter_m
    if a_theta <= 0.0 or r0 <= r1:
        return drag.boattail_suction(part, mach, ring)
    g0 = displacement_radius(r0, a_theta, mach) - r0
    g1 = displacement_radius(r1, a_theta, mach) - r1
    if part.shape == "conical":
        xs, rs = [0.0, part.length_m], [r0, r1]
    else:
        x, r = part.profile(201)
        xs, rs = x.tolist(), r.tolist()
    r_eff = [r + g0 + (g1 - g0) * (r0 - r) / (r0 - r1) for r in rs]
    return drag.boattail_recompression(mach, xs, r_eff) * ring
