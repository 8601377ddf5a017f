"""Where the supersonic boattail pressure (``drag.boattail_recompression``, TR 1328's
march, and the simple wave ``drag.boattail_pressure``) stops holding.

A supersonic stream of Mach M can turn away from itself through at most
nu_max - nu(M), nu the Prandtl-Meyer angle and nu_max = (pi/2)(sqrt((g+1)/(g-1)) - 1)
its value at M -> infinity (130.45 deg for g = 1.4; Liepmann & Roshko 1957, sec. 4.13):
there the expansion reaches vacuum. A boattail whose wall turns further from the body
ahead leaves the attached flow both assume behind: the inviscid flow separates
from the wall at the limiting turn and the wall beyond sees vacuum, so the march's C_p
there (``expanded_mach`` stops at M 50, p/p_inf below 1e-6) is the largest suction the
free stream allows, -2/(g M^2), not that of the attached flow the method assumes; a real
flow separates before. ``notes`` names each such boattail, its wall angle, the Mach
numbers and the limit, for ``predict`` to issue as warnings.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from sixdof.design.drag import GAMMA, prandtl_meyer
from sixdof.design.geometry import Transition, VehicleGeometry

#: nu_max, rad: the Prandtl-Meyer angle of an expansion to vacuum (M -> infinity).
NU_VACUUM = 0.5 * math.pi * (math.sqrt((GAMMA + 1.0) / (GAMMA - 1.0)) - 1.0)


def turn_limit(mach: float) -> float:
    """nu_max - nu(M), rad: the largest turn a stream of Mach ``mach`` > 1 can expand
    through (to vacuum)."""
    return NU_VACUUM - prandtl_meyer(mach)


def wall_angle(part: Transition) -> float:
    """Largest inclination of a boattail's wall to the axis, rad (its cone angle when
    conical; else over the 201-node contour ``drag.boattail_suction`` marches)."""
    if part.shape == "conical":
        return math.atan2(0.5 * (part.fore_diameter_m - part.aft_diameter_m), part.length_m)
    x, r = part.profile(201)
    return float(np.max(np.arctan2(-np.diff(r), np.diff(x))))


def notes(g: VehicleGeometry, mach: Sequence[float]) -> list[str]:
    """One line per boattail of ``g`` whose wall turns past ``turn_limit`` at any
    supersonic Mach number of ``mach``: the part, its angle, those Mach numbers and the
    limit there (deg)."""
    out: list[str] = []
    supersonic = [m for m in mach if m > 1.0]
    if not supersonic:
        return out
    loosest = turn_limit(max(supersonic))  # the limit falls with Mach
    for j, part in enumerate(g.body):
        if not isinstance(part, Transition) or part.aft_diameter_m >= part.fore_diameter_m:
            continue
        angle = wall_angle(part)
        if angle <= loosest:
            continue
        past = [m for m in supersonic if angle > turn_limit(m)]
        limits = sorted(math.degrees(turn_limit(m)) for m in (past[0], past[-1]))
        span = f"{limits[0]:.1f}" if len(past) == 1 else f"{limits[0]:.1f}-{limits[1]:.1f}"
        out.append(
            f"body[{j}] (boattail): wall angle = {math.degrees(angle):.1f} deg at mach = "
            f"{past}: past the largest turn of a supersonic expansion, nu_max - nu(M) = "
            f"{span} deg (vacuum); the attached-flow boattail pressure does not hold, its "
            "supersonic C_p is the vacuum limit -2/(gamma M^2) where the wall turns further "
            "(a real flow separates earlier)"
        )
    return out


def closing_notes(g: VehicleGeometry, mach: Sequence[float], a_ref: float) -> list[str]:
    """One line per boattail of ``g`` that closes almost to a point: its aft radius r_1
    smaller than the displacement thickness of the body's boundary layer there,
    r_eff - r_1 (``boattail_viscous.displacement_radius`` of the momentum area the body
    ahead carries into the boattail, ``momentum_area_at``) at every Mach number of
    ``mach`` (the test is against the thinnest of them: the most lenient).

    The boattail and base methods assume attached flow to the boattail's end and a base
    there: the subsonic boattail and base drag put the base pressure (Fleeman, McCoy's
    MC DRAG) on the wall's base area pi r_1^2, which vanishes with r_1, and the TR 1328
    march follows the wall to r_1 (its corner gradient grows as 1/r). A tail closing
    inside its own boundary layer has no such flow: the flow leaves it ahead of the end
    and the wake behind is at least the displacement body's base pi r_eff^2 (twice the
    wall's diameter or more), not the vanishing base the table has. The table is still
    given (it stays finite and continuous as r_1 -> 0); the line says it is outside the
    methods. A motor's exit needs a base (``nozzle_exit_diameter_m`` <= the base is
    checked when the geometry is read), so this is a glider's or a model's tail."""
    from sixdof.design.boattail_viscous import displacement_radius, momentum_area_at

    out: list[str] = []
    for j, part in enumerate(g.body):
        if not isinstance(part, Transition) or part.aft_diameter_m >= part.fore_diameter_m:
            continue
        r1 = 0.5 * part.aft_diameter_m
        areas = momentum_area_at(g, j, np.asarray(mach, dtype=float), a_ref)  # at once
        thickness = {
            mc: displacement_radius(r1, float(a), mc) - r1
            for mc, a in zip(mach, areas, strict=True)
        }
        top = min(thickness, key=thickness.__getitem__, default=None)
        if top is not None and r1 < (displacement := thickness[top]):
            out.append(
                f"body[{j}] (boattail): aft_diameter_m = {part.aft_diameter_m:g}: the "
                f"boattail closes almost to a point, its end radius {r1:.3g} m inside the "
                f"boundary layer's displacement thickness there ({displacement:.3g} m at "
                f"mach = {top:g}); the boattail and base drag methods assume attached flow "
                "to a base (the base pressure on its vanishing area, the TR 1328 march to "
                "the tip), so the tail's pressure and wake drag are outside them (a real "
                "flow separates ahead of the end)"
            )
    return out
