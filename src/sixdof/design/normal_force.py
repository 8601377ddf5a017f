"""Normal force and centre of pressure from geometry, per component (docs/aerodynamics.md §2).

x is measured aft from the nose tip (m); slopes are per radian on the reference area.

* Body, subsonic and transonic (M <= 1): slender-body theory, dC_N/dx = 2 (dA/dx) / A_ref
  (Munk 1924; Barrowman 1967): the nose carries 2 A_base/A_ref at L_N - V_N/A_base, a
  transition 2 (A_aft - A_fore)/A_ref, a cylinder nothing.
* Body, supersonic (``body = "second_order"``, the default): the second-order shock-
  expansion method of NACA TR 1328 (``design/body_supersonic.py``) from M 3, the hybrid
  linear solution below M 2, blended between (``body_second_order``).
* Body, supersonic (``body = "hybrid_supersonic"``): linearised supersonic
  potential flow about the body at incidence (Tsien 1938; Van Dyke 1951 gives the same
  first-order crossflow problem), solved by marching a line of supersonic doublets
  (``design/doublet_line.py``) for the afterbody, the nose taking the larger of its slender-body and
  linear values (``body_supersonic_hybrid``). It reduces to slender-body theory as
  beta -> 0, so the two join at M = 1, and it gives the afterbody lift that slender-body
  theory misses (NACA TR 1328 data). ``"linear_supersonic"``: the linear solution alone.
* Fins: Diederich's subsonic three-dimensional slope (NACA TN 2335; Barrowman 1967),
  Ackeret with the tip-Mach-cone loss supersonic, a Busemann second-order factor for a
  blunt-trailing-edge wedge, linear in Mach between M = 1 and ``supersonic_start_mach``;
  body interference by Barrowman's K_T(B) = 1 + r/(s + r) or by the factors K_W(B), K_B(W)
  of Pitts, Nielsen & Kaattari (NACA TR 1307, 1957): slender-body theory, and TR 1307's
  supersonic carry-over cut off at the base (``design/interference.py``).
* Non-linear body lift: the viscous crossflow term of Jorgensen (NASA TR R-474, 1977),
  C_N = eta C_dn (A_p/A_ref) sin^2 alpha at the planform centroid (``crossflow_normal_force``).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from sixdof.config.models import StrictModel
from sixdof.design import body_supersonic as bs
from sixdof.design import transonic_body as tb
from sixdof.design.geometry import FinSet, Transition, VehicleGeometry
from sixdof.design.interference import k_wing_body as k_wing_body  # re-exported
from sixdof.design.interference import tr1307_factors
from sixdof.design.memo import per_body, per_shape, register

GAMMA = 1.4


class Methods(StrictModel):
    """Choice of method per term. ``legacy_2026()`` is the method set of
    examples/generic_122mm/derive_aero.py before the library (its table is reproduced
    exactly with it); the defaults are the library's own (docs/aerodynamics.md)."""

    body: Literal["slender", "linear_supersonic", "hybrid_supersonic", "second_order"] = (
        "second_order"
    )
    interference: Literal["barrowman", "tr1307"] = "tr1307"
    fin_second_order: bool = True
    crossflow: bool = True
    fin_edge_drag: bool = True
    base_pressure: Literal["fleeman", "mcdrag"] = "mcdrag"
    #: supersonic boattail pressure: the simple wave, TR 1328's second-order march, or
    #: the method of characteristics on a conical boattail (boattail_characteristics)
    boattail: Literal["simple_wave", "second_order", "characteristics"] = "characteristics"
    body_pitch_rate: bool = (
        True  # the body's own pitch-rate loading (damping.body_pitch_rate_terms)
    )
    nose_drag: Literal["fleeman", "second_order"] = "second_order"
    #: roll damping and forcing (damping.roll_coefficients): strip theory throughout, or
    #: the slender-body value at M <= 1 bridged to strip theory (Adams & Dugan, TR 1088)
    fin_roll: Literal["strip", "slender_sonic"] = "slender_sonic"
    #: the supersonic second-order boattail suction on the displacement body
    #: (drag.transition_drag, boattail_viscous) or on the bare wall
    boattail_boundary_layer: bool = True
    #: the fin slope between M = 1 and beta A = 1.5: the linear bridge, or USAF DATCOM's
    #: transonic method for straight-tapered wings (design/transonic_fin.py; docs §2.4)
    fin_transonic: Literal["bridge", "datcom"] = "datcom"
    #: with it, the layer grown through the boattail by the momentum integral's
    #: pressure-gradient term, coupled to the march (boattail_coupled)
    boattail_layer_growth: bool = False
    #: body lift at M 0.6-1.5: the theory's, or USAF DATCOM's transonic fairing of a
    #: nose-cylinder(-boattail) (``design/transonic_body.py``; docs §2.2)
    body_transonic: Literal["theory", "datcom"] = "datcom"

    @classmethod
    def legacy_2026(cls) -> Methods:
        return cls(
            body="slender",
            interference="barrowman",
            fin_second_order=False,
            crossflow=False,
            fin_edge_drag=False,
            base_pressure="fleeman",
            boattail="simple_wave",
            body_pitch_rate=False,
            nose_drag="fleeman",
            fin_roll="strip",
            boattail_boundary_layer=False,
            fin_transonic="bridge",
            boattail_layer_growth=False,
            body_transonic="theory",
        )


@dataclass(frozen=True)
class Component:
    """One lifting part: normal-force slope (per rad, on A_ref) and CP (m from the tip)."""

    name: str
    cn_alpha: float
    x_cp: float


def smoothstep(u: Any) -> Any:
    """3 u^2 - 2 u^3 of u clipped to [0, 1]; a float or an array (elementwise)."""
    u = np.clip(u, 0.0, 1.0) if isinstance(u, np.ndarray) else min(max(u, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


# ----------------------------------------------------------------------------- body
_NOSES: dict[tuple[object, ...], dict[str, float]] = register({})


def nose_properties(g: VehicleGeometry, a_ref: float) -> dict[str, float]:
    """Volume, wetted area, tip half-angle, slender-body C_N_alpha = 2 A_base/A_ref and
    its CP x_N = L_N - V_N/A_base from the tip (Barrowman 1967); computed once per nose
    (a table asks for them at every Mach number; callers get a copy)."""
    n = g.nose
    table = tuple(map(tuple, n.profile_m)) if n.profile_m else None
    key = (n.shape, n.length_m, n.shape_parameter, table, g.nose_diameter_m, a_ref)
    if key not in _NOSES:
        if len(_NOSES) >= 256:
            _NOSES.pop(next(iter(_NOSES)))
        _NOSES[key] = _nose_properties(g, a_ref)
    return dict(_NOSES[key])


def _nose_properties(g: VehicleGeometry, a_ref: float) -> dict[str, float]:
    radius = 0.5 * g.nose_diameter_m
    x, r = g.nose.profile(radius)
    area = np.pi * r**2
    volume = float(np.trapezoid(area, x))
    drdx = np.gradient(r, x)
    wetted = float(np.trapezoid(2.0 * np.pi * r * np.sqrt(1.0 + drdx**2), x))
    a_base = math.pi * radius**2
    return {
        "volume_m3": volume,
        "wetted_m2": wetted,
        "tip_half_angle_deg": math.degrees(math.atan(float(drdx[0]))),
        "cn_alpha": 2.0 * a_base / a_ref,
        "xcp_from_tip_m": g.nose.length_m - volume / a_base,
    }


@per_shape  # the same at every Mach number of a table
def body_slender(g: VehicleGeometry, a_ref: float) -> list[Component]:
    """Slender-body components: nose and each transition. A part from x1 to x2 carries
    2 (A2 - A1)/A_ref at x = (x2 A2 - x1 A1 - V)/(A2 - A1) (the moment of dA/dx; for a
    conical transition this is Barrowman's formula)."""
    nose = nose_properties(g, a_ref)
    out = [Component("nose", nose["cn_alpha"], nose["xcp_from_tip_m"])]
    for i, (part, (x1, x2, d1, d2)) in enumerate(zip(g.body, g.sections(), strict=True)):
        if d1 == d2 or not isinstance(part, Transition):
            continue
        a1, a2 = math.pi * d1 * d1 / 4.0, math.pi * d2 * d2 / 4.0
        vol = (
            math.pi * (x2 - x1) * (d1 * d1 + d1 * d2 + d2 * d2) / 12.0
            if part.shape == "conical"
            else part.volume_m3()
        )
        out.append(
            Component(
                f"transition[{i}]", 2.0 * (a2 - a1) / a_ref, (x2 * a2 - x1 * a1 - vol) / (a2 - a1)
            )
        )
    return out


def body_linear_supersonic(
    g: VehicleGeometry, mach: float, a_ref: float, n: int = 100
) -> tuple[Component, float]:
    """(whole-body component, clipped radius fraction): ``body_linear_supersonic_loads``
    integrated."""
    comp, clipped, _, _ = body_linear_supersonic_loads(g, mach, a_ref, n)
    return comp, clipped


@per_body  # the same for every run of a campaign that leaves the body alone
def body_linear_supersonic_loads(
    g: VehicleGeometry, mach: float, a_ref: float, n: int = 100
) -> tuple[Component, float, np.ndarray, np.ndarray]:
    """(body component, clipped radius fraction) of linearised supersonic theory for the
    whole body (nose, transitions, cylinders), M > 1. Loads: C_p = -2 u/V, so
    dC_N/dx = 2 pi R dPhi_1/dx / A_ref, dPhi_1/dx = beta sum_j c_j [sinh u_j - sinh u_j+1]
    (slender limit: 2 dA/dx / A_ref). Where beta dR/dx >= 1 (a tip or flare steeper than
    the Mach cone) the theory does not hold: the radius is cut back there, and the
    largest cut (fraction of the largest radius) is returned for ``predict`` to warn.
    Also returns the load stations (m from the tip) and the C_N_alpha of each slice."""
    xm, (dcn, _), clipped = _linear_solution(g, mach, a_ref, n)
    cna = float(dcn.sum())
    return Component("body", cna, float((dcn * xm).sum() / cna)), clipped, xm, dcn


@per_body
def body_pitch_rate_loads(
    g: VehicleGeometry, mach: float, a_ref: float, n: int = 100
) -> tuple[np.ndarray, np.ndarray]:
    """(stations m from the tip, e_i): the body's normal-force slices per unit q/V
    (q the pitch rate, V the speed) beyond those of its alpha-loading at the local
    incidence x q/V: e = dC_N[incidence x] - x dC_N[incidence 1], both from the linear
    solution of ``body_linear_supersonic_loads`` (M > 1). About any point x_0 the
    loading of a pitch rate is dC_N[incidence (x - x_0)] = x_0-independent e plus the
    alpha-loading times (x - x_0), which the component build-up already carries.
    Slender limit (beta -> 0): e dx = 2 A(x) dx / A_ref, the rho V A q per unit length of
    a body whose incidence grows along it (Munk; Nielsen, "Missile Aerodynamics", ch. 9)."""
    xm, (dcn_1, dcn_x), _ = _linear_solution(g, mach, a_ref, n)
    return xm, dcn_x - xm * dcn_1


@per_body  # one solve serves the lift and the pitch-rate loading of the same body
def _linear_solution(
    g: VehicleGeometry, mach: float, a_ref: float, n: int
) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray], float]:
    """(slice mid-stations m, (slice C_N per unit incidence for the incidence 1 and x (m)),
    clipped radius fraction) of the linear body solution: ``n`` doublet segments whose
    slopes c_j follow from tangency at ``n`` control points (a lower-triangular system),
    loads at 3 n slices (equations in ``design/doublet_line.py``, a compiled kernel that
    builds each matrix row once for both incidences and stops it at the Mach cone)."""
    from sixdof.design.doublet_line import linear_solution  # loads numba

    xs, rs = _body_stations(g, n)
    beta = math.sqrt(mach * mach - 1.0)
    xm, loads, clipped = linear_solution(xs, rs, beta, n, g.total_length_m, a_ref)
    return xm, (loads[0], loads[1]), float(clipped)


@per_body  # the same at every supersonic Mach number of a table
def _body_stations(g: VehicleGeometry, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(3 n + 1 stations m from the tip, the radius there, 0 at the tip) of the linear
    body solution."""
    xs = np.linspace(0.0, g.total_length_m, 3 * n + 1)
    rs = g.radius_at(xs)
    rs[0] = 0.0
    return xs, rs


def body_supersonic_hybrid(
    g: VehicleGeometry, mach: float, a_ref: float
) -> tuple[list[Component], float]:
    """([nose, afterbody] components, clipped radius fraction), M > 1.

    The marching solution is causal, so its loads on the nose are those of the nose
    alone and the rest is the afterbody's (cylinders, transitions). For the nose, first-
    order theory loses lift where the surface is steep: on a cone by the factor
    1/(1 + s^2 (ln(2/s) - 1/2) + ...), s = beta tan(delta) (docs/aerodynamics.md §2.2),
    while slender-body theory misses the extra lift of a curved (ogive) nose that the
    linear solution has; the nose takes the larger of the two, at its own CP."""
    _, clipped, x, dcn = body_linear_supersonic_loads(g, mach, a_ref)
    fore = x <= g.nose.length_m
    nose_lin = float(dcn[fore].sum())
    nose = body_slender(g, a_ref)[0]
    if nose_lin > nose.cn_alpha:
        nose = Component("nose", nose_lin, float((dcn[fore] * x[fore]).sum()) / nose_lin)
    aft = ~fore
    cna = float(dcn[aft].sum())
    if abs(cna) < 1e-9:
        return [nose, Component("afterbody", 0.0, g.nose.length_m)], clipped
    return [nose, Component("afterbody", cna, float((dcn[aft] * x[aft]).sum()) / cna)], clipped


_NODES: dict[tuple[object, ...], tuple[np.ndarray, np.ndarray]] = register({})


def body_nodes(g: VehicleGeometry) -> tuple[np.ndarray, np.ndarray]:
    """Contour as conical frusta for the shock-expansion march (m from the tip): a cone
    nose in one piece, a tabulated one at its points, other noses in 40; tubes and conical
    transitions in pieces of at most half a diameter, curved transitions in 20. Computed
    once per contour (a table asks at every Mach number)."""
    n = g.nose
    table = tuple(map(tuple, n.profile_m)) if n.profile_m else None
    shapes = tuple(
        (p.shape, p.shape_parameter) if isinstance(p, Transition) else None for p in g.body
    )
    sections = tuple(g.sections())
    key = (n.shape, n.length_m, n.shape_parameter, table, g.nose_diameter_m, sections, shapes)
    if key not in _NODES:
        if len(_NODES) >= 256:
            _NODES.pop(next(iter(_NODES)))
        _NODES[key] = _body_nodes(g)
    return _NODES[key]


def _body_nodes(g: VehicleGeometry) -> tuple[np.ndarray, np.ndarray]:
    n = g.nose
    if n.shape == "conical":
        xn = np.array([0.0, n.length_m])
    elif n.shape == "tabulated" and n.profile_m:
        xn = np.array([p[0] for p in n.profile_m])
    else:
        xn = np.linspace(0.0, n.length_m, 41)
    xs = [xn]
    for part, (x1, x2, _, _) in zip(g.body, g.sections(), strict=True):
        curved = isinstance(part, Transition) and part.shape != "conical"
        k = 20 if curved else max(1, math.ceil((x2 - x1) / (0.5 * g.max_diameter_m)))
        xs.append(np.linspace(x1, x2, k + 1)[1:])
    x = np.concatenate(xs)
    r = g.radius_at(x)
    r[0] = 0.0
    return x, r


def body_second_order(
    g: VehicleGeometry, mach: float, a_ref: float
) -> tuple[list[Component], float]:
    """([nose, afterbody] components, clipped radius fraction), M > 1: the second-order
    shock-expansion solution (``design.body_supersonic``, NACA TR 1328) where it applies,
    ``body_supersonic_hybrid`` where it does not, blended by ``blend_weight`` (so the
    table is continuous in Mach); the clipped fraction is the linear solution's."""
    if mach <= bs.BLEND_MACH[0]:
        return body_supersonic_hybrid(g, mach, a_ref)
    x, r = body_nodes(g)
    rows, tip = bs.solution_on_grid(x, r, g.nose.length_m)
    w = bs.blend_weight(mach, tip) if mach <= bs.MACH_GRID[-1] else 0.0
    vals = [float(np.interp(mach, bs.MACH_GRID, row)) / a_ref for row in rows]
    if not all(math.isfinite(v) for v in vals):
        w = 0.0  # subsonic somewhere on the body (a tip near detachment, a flare)
    clipped = 0.0
    if w < 1.0:
        (nose, aft), clipped = body_supersonic_hybrid(g, mach, a_ref)
        lin = [nose.cn_alpha, nose.cn_alpha * nose.x_cp, aft.cn_alpha, aft.cn_alpha * aft.x_cp]
        vals = lin if w == 0.0 else [w * a + (1 - w) * b for a, b in zip(vals, lin, strict=True)]
    nose_cn, nose_m, aft_cn, aft_m = vals
    aft_x = aft_m / aft_cn if abs(aft_cn) > 1e-9 else g.nose.length_m
    return [
        Component("nose", nose_cn, nose_m / nose_cn),
        Component("afterbody", aft_cn, aft_x),
    ], clipped


# ----------------------------------------------------------------------------- fins
def fin_radius(g: VehicleGeometry, fin: FinSet) -> float:
    """Body radius at the fin's root leading edge (m)."""
    return float(g.radius_at(g.total_length_m - fin.root_le_station_m)[0])


def fin_lift_slope_subsonic(fin: FinSet, mach: Any) -> Any:
    """Two-fin wing slope on its own area, Diederich (NACA TN 2335) as Barrowman (1967):
    C_L_a = 2 pi A / (2 + sqrt(4 + (beta A / cos Gamma_c)^2)), beta = sqrt(1 - M^2)
    (``mach`` a float or an array)."""
    ar = fin.aspect_ratio
    beta = np.sqrt(np.maximum(1.0 - mach**2, 0.0))
    cosg = math.cos(fin.midchord_sweep_rad)
    return 2.0 * math.pi * ar / (2.0 + np.sqrt(4.0 + (beta * ar / cosg) ** 2))


def busemann_c2(mach: Any) -> Any:
    """Busemann's second-order coefficient of C_p = C1 theta + C2 theta^2 for a turn of
    theta (rad, + compression), C1 = 2/beta: C2 = ((g+1) M^4 - 4 beta^2) / (2 beta^4)
    (Busemann 1935; Liepmann & Roshko, Elements of Gasdynamics, §4.18). Tends to
    (g+1)/2 as M -> inf; checked against the exact oblique shock
    (tests/unit/design/test_busemann.py). ``mach`` a float or an array."""
    b2 = mach * mach - 1.0
    return ((GAMMA + 1.0) * mach**4 - 4.0 * b2) / (2.0 * b2 * b2)


def busemann_factor(fin: FinSet, mach: Any) -> Any:
    """Second-order (Busemann) thickness effect on the lift slope. Each face at
    theta = eps -+ alpha (eps its slope) carries C_p = C1 theta + C2 theta^2
    (``busemann_c2``), so dC_N/dalpha = 2 C1 (1 + 2 C2 eps / C1) = (4/beta)(1 + C2 beta eps);
    the faces' slopes cancel for sections with both bevels; a wedge with a blunt trailing
    edge (eps = t/(2c) over the chord) keeps 1 + C2 beta (t/c)/2."""
    if fin.section != "wedge":
        return 1.0
    beta = np.sqrt(mach * mach - 1.0)
    return 1.0 + busemann_c2(mach) * beta * (fin.thickness_m / fin.mac_m) / 2.0


def fin_lift_slope_supersonic(fin: FinSet, mach: Any, second_order: bool) -> Any:
    """Ackeret slope with the tip-Mach-cone loss (exact for a rectangle, beta A >= 1;
    Bonney 1950): C_L_a = (4/beta)(1 - 1/(2 beta A)), times ``busemann_factor``."""
    beta = np.sqrt(mach**2 - 1.0)
    cla = (4.0 / beta) * (1.0 - 1.0 / (2.0 * beta * fin.aspect_ratio))
    return cla * (busemann_factor(fin, mach) if second_order else 1.0)


def supersonic_start_mach(fin: FinSet) -> float:
    """beta A = 1.5 (tip Mach cones well inside the panel), not below M = 1.1."""
    return max(1.1, math.sqrt(1.0 + (1.5 / fin.aspect_ratio) ** 2))


def fin_lift_slope(
    fin: FinSet, mach: Any, second_order: bool = False, transonic: str = "bridge"
) -> Any:
    """Subsonic formula to M = 1, supersonic from ``supersonic_start_mach``, linear in
    Mach between (the documented transonic bridge); ``transonic = "datcom"``: DATCOM's
    transonic fairing instead (``transonic_fin.fin_lift_slope_datcom``). ``mach`` a float
    or an array."""
    if transonic == "datcom":
        from sixdof.design.transonic_fin import fin_lift_slope_datcom

        return fin_lift_slope_datcom(fin, mach, second_order)
    m_sup = supersonic_start_mach(fin)
    mach = np.asarray(mach, dtype=float)
    a = fin_lift_slope_subsonic(fin, 1.0)
    b = fin_lift_slope_supersonic(fin, m_sup, second_order)
    sub = fin_lift_slope_subsonic(fin, np.minimum(mach, 1.0))
    sup = fin_lift_slope_supersonic(fin, np.maximum(mach, m_sup), second_order)
    bridge = a + (b - a) * (mach - 1.0) / (m_sup - 1.0)
    return np.where(mach <= 1.0, sub, np.where(mach >= m_sup, sup, bridge))[()]


def fin_cp_from_root_le(fin: FinSet, mach: Any) -> Any:
    """Fin CP aft of the root LE (m): Barrowman's subsonic formula (NARAM-8; for a
    non-trapezoidal fin the quarter-chord of the strips, chord^2-weighted) blended between
    M 0.9 and 1.5 into the supersonic mid-chord of the strips, chord-weighted (Ackeret);
    ``mach`` a float or an array."""
    sub, sup = _fin_cp_limits(fin)
    w = smoothstep((mach - 0.9) / (1.5 - 0.9))
    return (1.0 - w) * sub + w * sup


@per_shape  # the same at every Mach number of a table
def _fin_cp_limits(fin: FinSet) -> tuple[float, float]:
    """(subsonic, supersonic) fin CP aft of the root LE, m (``fin_cp_from_root_le``)."""
    cr, ct, xt = fin.root_chord_m, fin.tip_chord_m, fin.sweep_m
    eta = np.linspace(0.0, 1.0, 401)
    le, c = fin.chord_at(eta)
    if fin.planform == "trapezoidal":
        sub = xt * (cr + 2.0 * ct) / (3.0 * (cr + ct)) + (cr + ct - cr * ct / (cr + ct)) / 6.0
    else:
        sub = float(np.trapezoid(c * c * (le + 0.25 * c), eta) / np.trapezoid(c * c, eta))
    sup = float(np.trapezoid(c * (le + 0.5 * c), eta) / np.trapezoid(c, eta))
    return sub, sup


def fin_components(
    g: VehicleGeometry, fin: FinSet, i: int, mach: float, a_ref: float, m: Methods
) -> list[Component]:
    """``fin_loads`` at one Mach number, as components."""
    loads = fin_loads(g, fin, i, np.array([mach]), a_ref, m)
    return [Component(name, float(cna[0]), float(x[0])) for name, cna, x in loads]


def fin_loads(
    g: VehicleGeometry, fin: FinSet, i: int, mach: np.ndarray, a_ref: float, m: Methods
) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(name, C_N_alpha, CP m from the tip) of the fin set's components at each Mach number
    of ``mach``: (N/2) C_L_a A_fin/A_ref times the interference factor(s), at the fin CP;
    supersonic, the carried-over part of TR 1307's planar model sits at that model's
    centroid (``interference.tr1307_factors``). For N = 3 or 4 the set carries N/2 times
    one two-fin wing's load at any roll angle (Barrowman 1967)."""
    cla = fin_lift_slope(fin, mach, m.fin_second_order, m.fin_transonic)
    alone = 0.5 * fin.count * cla * fin.area_m2 / a_ref
    x_le = g.total_length_m - fin.root_le_station_m
    x = x_le + fin_cp_from_root_le(fin, mach)
    if m.interference == "barrowman":
        r = fin_radius(g, fin)
        return [(f"fins[{i}]", (1.0 + r / (fin.span_m + r)) * alone, x)]
    kwb, kbw, x_bw = tr1307_factors(
        g,
        fin,
        mach,
        fin_lift_slope(fin, mach, False, m.fin_transonic),
        supersonic_start_mach(fin),
        x - x_le,
    )
    return [(f"fins[{i}]", kwb * alone, x), (f"body_by_fins[{i}]", kbw * alone, x_le + x_bw)]


# ----------------------------------------------------------------------- build-up
@dataclass(frozen=True)
class NormalForce:
    """C_N_alpha (per rad, A_ref) and CP (m from the tip) with the components; ``slope``
    is the largest radius change, as a fraction of the largest radius, made to keep the
    supersonic body solution inside the Mach cone (> 0.02: warned by ``predict``)."""

    cn_alpha: float
    x_cp: float
    components: tuple[Component, ...]
    slope: float = 0.0

    def part(self, prefix: str) -> float:
        return sum(c.cn_alpha for c in self.components if c.name.startswith(prefix))


def normal_force(g: VehicleGeometry, mach: float, a_ref: float, m: Methods) -> NormalForce:
    """Linear (alpha -> 0) normal-force slope and CP, component build-up
    (``normal_forces`` at one Mach number)."""
    return normal_forces(g, (mach,), a_ref, m)[0]


def normal_forces(
    g: VehicleGeometry, mach: tuple[float, ...], a_ref: float, m: Methods
) -> list[NormalForce]:
    """``NormalForce`` at each Mach number of ``mach``: the body's components per Mach
    number (``body_components``), the fins' over all of them at once (``fin_loads``)."""
    fins = [
        part for i, f in enumerate(g.fins) for part in fin_loads(g, f, i, np.array(mach), a_ref, m)
    ]
    out = []
    for j, (body, slope) in enumerate(body_components(g, mach, a_ref, m)):
        parts = [*body, *(Component(name, float(c[j]), float(x[j])) for name, c, x in fins)]
        cna = sum(c.cn_alpha for c in parts)
        x_cp = sum(c.cn_alpha * c.x_cp for c in parts) / cna
        out.append(NormalForce(cna, x_cp, tuple(parts), slope))
    return out


def body_components(
    g: VehicleGeometry, mach: tuple[float, ...], a_ref: float, m: Methods
) -> list[tuple[list[Component], float]]:
    """(the body's components, clipped radius fraction) at each Mach number of ``mach`` by
    the method set; with ``body_transonic = "datcom"`` blended with DATCOM's transonic
    fairing (``with_transonic_body``; the fairing at all Mach numbers at once)."""
    fair = tb.faired_body(g, np.array(mach)) if m.body_transonic == "datcom" else None
    out = []
    for j, mc in enumerate(mach):
        body, slope = _theory_body(g, mc, a_ref, m)
        if fair is not None:
            w, cyl, bt = (float(v[j]) for v in fair)
            body = with_transonic_body(g, body, w, cyl, bt, a_ref)
        out.append((body, slope))
    return out


def _theory_body(
    g: VehicleGeometry, mach: float, a_ref: float, m: Methods
) -> tuple[list[Component], float]:
    if m.body == "second_order" and mach > 1.0:
        return body_second_order(g, mach, a_ref)
    if m.body == "hybrid_supersonic" and mach > 1.0:
        return body_supersonic_hybrid(g, mach, a_ref)  # the afterbody holds transitions
    if m.body == "linear_supersonic" and mach > 1.0:
        whole, slope = body_linear_supersonic(g, mach, a_ref)
        return [whole], slope
    return body_slender(g, a_ref), 0.0


def with_transonic_body(
    g: VehicleGeometry, body: list[Component], w: float, cyl: float, bt: float, a_ref: float
) -> list[Component]:
    """(1 - w) ``body`` + w (DATCOM's faired nose-cylinder-boattail of weight ``w``,
    cylinder and boattail C_N_a ``cyl``, ``bt`` per rad on the nose's base area, from
    ``transonic_body.faired_body``): the nose's slender 2 A_N/A_ref at its slender CP, the
    cylinder's faired lift at the cylinder's mid-length, the boattail's at its slender CP;
    ``body`` unchanged where the fairing does not apply (w = 0)."""
    if w == 0.0:
        return body
    p = tb.chart_body(g)
    assert p is not None  # faired_body checked it
    ratio = math.pi * g.nose_diameter_m**2 / 4.0 / a_ref
    nose = body_slender(g, a_ref)[0]
    out = [Component(c.name, (1.0 - w) * c.cn_alpha, c.x_cp) for c in body if w < 1.0]
    out.append(Component("nose_transonic", w * nose.cn_alpha, nose.x_cp))
    out.append(Component("cylinder_transonic", w * ratio * cyl, p["x_cyl_mid_m"]))
    if p["fb"] > 0.0:
        out.append(Component("boattail_transonic", w * ratio * bt, p["x_boattail_m"]))
    return out


# ------------------------------------------------------------------ crossflow lift
#: Allen & Perkins (NACA TR 1048, 1951) ratio eta of the drag of a finite cylinder to an
#: infinite one, vs length/diameter, as used by Jorgensen (NASA TR R-474).
_ETA_LD = (
    (0.0, 0.55),
    (4.0, 0.60),
    (8.0, 0.64),
    (12.0, 0.67),
    (20.0, 0.72),
    (28.0, 0.75),
    (40.0, 0.80),
)
#: Crossflow drag coefficient of a circular cylinder vs crossflow Mach M sin(alpha)
#: (Jorgensen NASA TR R-474 Fig. 3, read approximately: 1.2 subcritical, peak near M_c 1).
_CDN_MC = (
    (0.0, 1.2),
    (0.4, 1.2),
    (0.6, 1.35),
    (0.8, 1.6),
    (1.0, 1.7),
    (1.5, 1.45),
    (2.0, 1.35),
    (3.0, 1.3),
)


@functools.lru_cache(maxsize=1024)  # a table asks for one L/d at every Mach and alpha
def _table(points: tuple[tuple[float, float], ...], x: float) -> float:
    xs, ys = _columns(points)
    return float(np.interp(x, xs, ys))


@functools.cache
def _columns(points: tuple[tuple[float, float], ...]) -> tuple[np.ndarray, np.ndarray]:
    """The x and y columns of a constant table, as arrays (made once per table)."""
    xs, ys = zip(*points, strict=True)
    return np.array(xs, dtype=float), np.array(ys, dtype=float)


def planform(g: VehicleGeometry) -> tuple[float, float]:
    """(planform area 2 int R dx in m^2, its centroid in m from the tip) of the body."""
    x = np.linspace(0.0, g.total_length_m, 2001)
    w = 2.0 * g.radius_at(x)
    area = float(np.trapezoid(w, x))
    return area, float(np.trapezoid(w * x, x) / area)


def crossflow_normal_force(
    g: VehicleGeometry,
    mach: float | np.ndarray,
    alpha: float | np.ndarray,
    a_ref: float,
    plan: tuple[float, float] | None = None,
) -> tuple[float | np.ndarray, float]:
    """(C_N, CP m from the tip) of the viscous crossflow of the body at incidence alpha
    (rad): eta C_dn(M sin alpha) (A_p/A_ref) sin^2 alpha (Jorgensen 1977); ``mach`` and
    ``alpha`` may be arrays (broadcast together); ``plan`` is ``planform(g)`` when the
    caller has it."""
    ap, xp = plan or planform(g)
    eta = _table(_ETA_LD, g.total_length_m / g.max_diameter_m)
    s = np.sin(alpha)
    cdn = np.interp(mach * np.abs(s), *_columns(_CDN_MC))
    return eta * cdn * ap / a_ref * s**2, xp
