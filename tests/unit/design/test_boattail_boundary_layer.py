"""Supersonic boattail suction on the displacement body (design/boattail_viscous.py,
docs/aerodynamics.md §3): the profile's moments against closed forms and an independent
quadrature, the layer against the 1/7-power flat plate, the thin-layer and no-layer limits,
and the trend with the run ahead of the boattail."""

from __future__ import annotations

import math

import pytest
from scipy.integrate import quad

from sixdof.design import boattail_coupled as bc
from sixdof.design import boattail_viscous as bv
from sixdof.design import memo
from sixdof.design.drag import (
    GAMMA,
    boattail_recompression,
    boattail_suction,
    skin_friction_coefficient,
    transition_drag,
)
from sixdof.design.geometry import VehicleGeometry
from sixdof.design.normal_force import Methods

D = 0.1
A_REF = math.pi * D * D / 4.0


def _rocket(cyl: float, re_per_m: float = 1e7) -> VehicleGeometry:
    """Ogive 3 d, cylinder ``cyl`` d, 15 deg boattail 0.8 d long (the Arcas Robin's)."""
    drop = 0.8 * D * math.tan(math.radians(15.0))
    return VehicleGeometry(
        nose={"shape": "tangent_ogive", "length_m": 3 * D, "diameter_m": D},
        body=[
            {"kind": "tube", "length_m": cyl * D, "diameter_m": D},
            {
                "kind": "transition",
                "length_m": 0.8 * D,
                "fore_diameter_m": D,
                "aft_diameter_m": D - 2 * drop,
            },
        ],
        roughness_m=1e-7,
        reynolds_per_m=re_per_m,
    )


def test_profile_moments_closed_forms_incompressible() -> None:
    """1/7 power, M -> 0: delta*/delta = 1/8, theta/delta = 7/72 (H = 9/7, Schlichting
    ch. 21), and the eta-weighted moments 1/2 - 7/15 = 1/30 and 7/15 - 7/16 = 7/240."""
    d1, d2, th1, th2 = bv.profile_moments(0.0)
    assert d1 == pytest.approx(1 / 8, abs=1e-12)
    assert d2 == pytest.approx(1 / 30, abs=1e-12)
    assert th1 == pytest.approx(7 / 72, abs=1e-12)
    assert th2 == pytest.approx(7 / 240, abs=1e-12)


@pytest.mark.parametrize("mach", [1.0, 2.0, 3.0, 4.63])
def test_profile_moments_against_direct_quadrature(mach: float) -> None:
    """The Gauss-Legendre moments in u/U against adaptive quadrature in eta = y/delta of
    the same definitions (u/U = eta^(1/7), rho_e/rho = 1 + r (g-1)/2 M^2 (1 - (u/U)^2)):
    1e-9. And H = delta*/theta rises with M as the adiabatic wall's heating: within 3 % of
    H_i T_aw/T_e + r (g-1)/2 M^2 (the usual estimate, H_i = 9/7) at M 1-4.63."""
    c = bv.RECOVERY_FACTOR * 0.5 * (GAMMA - 1.0) * mach * mach

    def rho_u(eta: float) -> float:
        u = eta ** (1.0 / 7.0)
        return u / (1.0 + c * (1.0 - u * u))

    def disp(eta: float) -> float:
        return 1.0 - rho_u(eta)

    def mom(eta: float) -> float:
        return rho_u(eta) * (1.0 - eta ** (1.0 / 7.0))

    ref = (
        quad(disp, 0.0, 1.0, epsabs=1e-13)[0],
        quad(lambda e: disp(e) * e, 0.0, 1.0, epsabs=1e-13)[0],
        quad(mom, 0.0, 1.0, epsabs=1e-13)[0],
        quad(lambda e: mom(e) * e, 0.0, 1.0, epsabs=1e-13)[0],
    )
    got = bv.profile_moments(mach)
    for g, r in zip(got, ref, strict=True):
        assert g == pytest.approx(r, abs=1e-9)
    h = got[0] / got[2]
    estimate = 9.0 / 7.0 * (1.0 + c) + c
    assert h == pytest.approx(estimate, rel=0.03)


@pytest.mark.parametrize("re_x", [1e6, 3e6, 1e7])
def test_layer_thickness_matches_the_one_seventh_flat_plate(re_x: float) -> None:
    """On a cylinder of radius 1000 x (a plate), the thickness from the momentum area of
    the library's friction, C_F x 2 pi r / 2, against Schlichting's 1/7-power plate,
    delta = 0.37 x Re^-1/5: within 6 % (the Prandtl-Schlichting C_F against 0.074 Re^-1/5:
    +5 % at 1e7, -2 % at 1e6)."""
    x, r = 1.0, 1000.0
    cf = skin_friction_coefficient(re_x, x, 1e-12, 0.0)
    a_theta = 0.5 * cf * 2.0 * math.pi * r * x
    r_eff = bv.displacement_radius(r, a_theta, 0.0)
    delta = (r_eff - r) * 8.0  # delta* = delta / 8 at M 0
    assert delta == pytest.approx(0.37 * x * re_x**-0.2, rel=0.06)


def test_thin_and_no_layer_limits() -> None:
    """No layer: the wall's radius exactly. A thin layer (delta/r -> 0): r + delta*,
    delta* = (d1/th1) A_theta/(2 pi r) (to 1e-4 relative of delta* at delta/r ~ 1e-4).
    A layer as thick as the radius: the exact ring areas give less than r + delta*
    (the same deficit spread over the larger outer circumference)."""
    assert bv.displacement_radius(0.05, 0.0, 2.0) == 0.05
    d1, _, th1, _ = bv.profile_moments(2.0)
    r, a_theta = 1.0, 2.0 * math.pi * 1.0 * 1e-5
    thin = (d1 / th1) * a_theta / (2.0 * math.pi * r)
    assert bv.displacement_radius(r, a_theta, 2.0) - r == pytest.approx(thin, rel=1e-4)
    r, a_theta = 0.01, 2.0 * math.pi * 0.01 * 0.002  # theta ~ 0.2 r: delta ~ r
    assert bv.displacement_radius(r, a_theta, 2.0) - r < (d1 / th1) * 0.002


@pytest.mark.parametrize("mach", [1.5, 3.0])
def test_no_layer_is_the_bare_wall_march(mach: float, monkeypatch: pytest.MonkeyPatch) -> None:
    """With the momentum area at zero the displaced suction is ``boattail_suction`` (the
    TR 1328 march on the wall) exactly; the legacy switch, Methods(boattail_boundary_layer
    = False), gives the bare wall's transition drag (to rounding: its ring is summed in
    another order). On the march (``boattail = "second_order"``; the default's method of
    characteristics has its own no-layer check, test_boattail_characteristics.py)."""
    g = _rocket(20.0)
    part, ring = g.body[1], 1.0 - (g.body[1].aft_diameter_m / D) ** 2
    monkeypatch.setattr(bv, "momentum_area_at", lambda *a: 0.0)
    assert bv.displaced_boattail_suction(g, 1, mach, ring, A_REF) == boattail_suction(
        part, mach, ring
    )
    monkeypatch.undo()
    march = Methods(boattail="second_order")
    bare_march = Methods(boattail="second_order", boattail_boundary_layer=False)
    bare = transition_drag(g, mach, A_REF, bare_march)
    assert bare == pytest.approx(-boattail_suction(part, mach, ring), rel=1e-14)
    assert transition_drag(g, mach, A_REF, march) < bare


def test_suction_falls_as_the_layer_thickens() -> None:
    """The longer the run ahead of the boattail (thicker layer), the smaller the suction;
    its displacement grows along the converging boattail (the deficit crowds into a smaller
    circumference), so the effective boattail is shallower than the wall. Sizes at M 2.96:
    the Arcas Robin's run (about 17 d) takes 10 % off; 40 d, more; 2 d of cylinder, less."""
    mach = 2.96
    bare = -boattail_suction(_rocket(5.0).body[1], mach, 1.0)
    cds = [transition_drag(_rocket(c), mach, A_REF, Methods()) for c in (2.0, 14.0, 40.0)]
    ring = 1.0 - (_rocket(5.0).body[1].aft_diameter_m / D) ** 2
    shares = [1.0 - cd / (bare * ring) for cd in cds]
    assert 0.0 < shares[0] < shares[1] < shares[2] < 0.3
    assert 0.07 < shares[1] < 0.13
    g = _rocket(14.0)
    a = bv.momentum_area_at(g, 1, mach, A_REF)
    r0, r1 = 0.5 * D, 0.5 * g.body[1].aft_diameter_m
    grow0 = bv.displacement_radius(r0, a, mach) - r0
    grow1 = bv.displacement_radius(r1, a, mach) - r1
    assert grow1 > grow0 > 0.0
    x = [0.0, g.body[1].length_m]
    eff = [bv.displacement_radius(r0, a, mach), bv.displacement_radius(r1, a, mach)]
    assert boattail_recompression(mach, x, eff) > boattail_recompression(mach, x, [r0, r1])


# --------------------------------------------------- the layer grown through the boattail
# (design/boattail_coupled.py, Methods.boattail_layer_growth)


def test_march_element_by_element_and_without_a_layer() -> None:
    """The TR 1328 march is the same cut into 40 elements as in one (no turn at the inner
    nodes: the relaxation continues, 1e-12), and the coupled march with no layer is it on
    the wall (1e-12): delta* -> 0 gives the inviscid march."""
    x1, r0, r1 = 0.08, 0.05, 0.05 - 0.08 * math.tan(math.radians(15.0))
    xs = [x1 * i / 40 for i in range(41)]
    rs = [r0 + (r1 - r0) * x / x1 for x in xs]
    for mach in (1.5, 2.96, 4.63):
        one = boattail_recompression(mach, (0.0, x1), (r0, r1))
        assert boattail_recompression(mach, xs, rs) == pytest.approx(one, rel=1e-12)
        cp, r_eff, areas = bc.coupled_suction(mach, xs, rs, 0.0, lambda m: 0.003)
        assert cp == pytest.approx(one, rel=1e-12)
        assert r_eff == rs and areas == [0.0] * 41


def test_tabulated_moments() -> None:
    """The moments on the 0.01 Mach grid against ``profile_moments`` between the nodes,
    M 0-8: 1e-5 (linear interpolation's h^2/8 times the moments' curvature); the layer's
    areas invert (``momentum_area_of``, 1e-12) and give ``displacement_radius`` (1e-5).
    (The march's turns are ``drag.expanded_mach``'s, tested against a bracketing root
    finder in test_expanded_mach.py.)"""
    for mach in [0.005 + 0.0137 * i for i in range(584)]:
        for got, want in zip(bc.moments_at(mach), bv.profile_moments(mach), strict=True):
            assert got == pytest.approx(want, rel=1e-5)
    r, a_theta = 0.02, 2e-5
    for mach in (1.5, 2.96):
        a_star, _ = bc.layer_areas(r, a_theta, mach)
        assert bc.momentum_area_of(r, a_star, mach) == pytest.approx(a_theta, rel=1e-12)
        r_eff = math.sqrt(r * r + a_star / math.pi)
        assert r_eff - r == pytest.approx(bv.displacement_radius(r, a_theta, mach) - r, rel=1e-5)


@pytest.mark.parametrize(("m_a", "m_b"), [(0.01, 0.02), (1.5, 2.5), (3.0, 4.2), (2.5, 1.8)])
def test_pressure_gradient_term_closed_form(
    m_a: float, m_b: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The momentum integral without friction on a thin layer of constant H, integrated
    in closed form (d ln u = dM/(M (1 + (g-1)/2 M^2)), int M^2 d ln u = ln(1 +
    (g-1)/2 M^2)/(g-1)): theta rho_e u_e^(2 + H) is constant, theta_b/theta_a =
    (u_a/u_b)^(2 + H) ((1 + k M_b^2)/(1 + k M_a^2))^(1/(2k)), k = (g-1)/2. With the
    1/7 profile's M -> 0 moments held (H = 9/7) on a wall of radius 1000 m (theta 1 um):
    5e-5 (the midpoint rule's h^2 error at steps of 1 % in M: 2e-5 seen); a compression
    undoes an expansion."""
    monkeypatch.setattr(bc, "moments_at", lambda m: bv.profile_moments(0.0))
    k, h = 0.5 * (GAMMA - 1.0), 9.0 / 7.0

    def u(m: float) -> float:
        return m / math.sqrt(1.0 + k * m * m)

    want = (u(m_a) / u(m_b)) ** (2.0 + h) * ((1.0 + k * m_b**2) / (1.0 + k * m_a**2)) ** (0.5 / k)
    r, a_theta = 1000.0, 2.0 * math.pi * 1000.0 * 1e-6  # theta 1 um: delta/r 1e-8
    got = bc.grow_through(a_theta, r, m_a, m_b) / a_theta
    assert got == pytest.approx(want, rel=5e-5)
    back = bc.grow_through(bc.grow_through(a_theta, r, m_a, m_b), r, m_b, m_a)
    assert back == pytest.approx(a_theta, rel=5e-5)


def test_pressure_gradient_term_against_an_ode_solver() -> None:
    """With the compressible profile's own H(M) on a thin layer: ``grow_through``
    against scipy's solve_ivp (RK45, rtol 1e-10) of d ln A/dM = -(2 + H(M) - M^2)/(M (1 +
    (g-1)/2 M^2)), H = d1/th1 of ``profile_moments`` exactly: 1e-4 (the moments' table and
    the midpoint rule), M 1.5 -> 2.4 and 2.96 -> 4.3 (the Arcas corner's turns). The
    first thins the momentum area (by 26 %: 2 + H > M^2 over most of it), the second
    thickens it (58 %); the displacement area grows through both (H rises with M_e)."""
    from scipy.integrate import solve_ivp

    k = 0.5 * (GAMMA - 1.0)

    def rhs(m: float, y: list[float]) -> list[float]:
        d1, _, th1, _ = bv.profile_moments(float(m))
        return [-(2.0 + d1 / th1 - m * m) / (m * (1.0 + k * m * m))]

    for m_a, m_b in ((1.5, 2.4), (2.96, 4.3)):
        ref = solve_ivp(rhs, (m_a, m_b), [0.0], rtol=1e-10, atol=1e-12).y[0, -1]
        r, a_theta = 1000.0, 2.0 * math.pi * 1000.0 * 1e-6
        grown = bc.grow_through(a_theta, r, m_a, m_b)
        assert math.log(grown / a_theta) == pytest.approx(ref, rel=1e-4)
        assert (grown < a_theta) == (m_a < 2.0)
        assert bc.layer_areas(r, grown, m_b)[0] > bc.layer_areas(r, a_theta, m_a)[0]


def test_flat_plate_limit_continues_the_run() -> None:
    """Zero pressure gradient: one element of a cylinder 0.08 m long with the displacement
    body held parallel to it (no turn: the march stays at the free stream's pressure) grows
    the layer by friction only, to the momentum area of the longer run, C_F(x0 + L) 2 pi r
    (x0 + L)/2, from C_F(x0) 2 pi r x0/2 at its start (a cylinder from the tip): 2e-4 (the
    local c_f is taken at x0 over the element: its 0.35 % change along it times the
    growth's 4 %). Coupled, the layer's own growth displaces the flow outward, a small
    compression that thickens it a little more (3 % of the growth seen: the weak
    self-induced interaction, absent from the zero-gradient result): above it, within 5 %
    of the growth."""
    g = _rocket(14.0)
    x0, r, length, mach = 1.7, 0.05, 0.08, 2.0
    re = g.reynolds_per_m

    def area(x: float) -> float:
        return 0.5 * skin_friction_coefficient(re * x, x, g.roughness_m, mach) * 2 * math.pi * r * x

    cf = lambda m_e: bc.local_friction(g, x0, mach, m_e)  # noqa: E731
    a0, a1 = area(x0), area(x0 + length)
    r_eff0 = math.sqrt(r * r + bc.layer_areas(r, a0, mach)[0] / math.pi)
    state = (mach, 1.0, 0.0, 0.0)
    _, new, _, a = bc._element(mach, state, a0, (0.0, r, length, r), r_eff0, cf, True, r_eff0)
    assert new[1] == pytest.approx(1.0, abs=1e-14)
    assert a == pytest.approx(a1, rel=2e-4)
    cp, r_eff, areas = bc.coupled_suction(mach, [0.0, length], [r, r], a0, cf)
    assert cp == 0.0 and r_eff[-1] > r_eff[0]
    assert a1 < areas[-1] < a1 + 0.05 * (a1 - a0)


def _arcas_like(mach: float, elements: int, monkeypatch: pytest.MonkeyPatch) -> float:
    monkeypatch.setattr(bc, "ELEMENTS", elements)
    memo.clear()  # the suction is remembered per body and Mach number
    g = _rocket(14.0)
    return bc.grown_boattail_suction(g, 1, mach, 1.0, A_REF)


@pytest.mark.parametrize("mach", [1.8, 2.96, 4.63])
def test_coupled_march_converges_with_the_mesh(
    mach: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The coupled march on 40 elements (the default) against 160: within 1 % (0.1-0.9 %
    seen), and 80 lies between: the corner's smearing is the layer's own length, not the
    mesh's (each element's effective radius is solved to 1e-9 of the radius)."""
    c40, c80, c160 = (_arcas_like(mach, n, monkeypatch) for n in (40, 80, 160))
    assert c40 != c160
    assert c40 == pytest.approx(c160, rel=0.01)
    assert min(c40, c160) <= c80 <= max(c40, c160)


def test_corner_smeared_inside_the_layer() -> None:
    """At M 2.96 the layer thickens through the expansion (its displacement area grows
    with M_e), so the displacement body turns through much less than the wall's 15 deg at
    the corner (under 5 deg) and steepens downstream toward it; the momentum area grows
    along the boattail. At M 1.2 it would thin: the held layer of ``boattail_viscous``
    is kept (``thickens_at_corner`` false), and by M 1.5, next to the switch, the two
    agree within 1 %."""
    g = _rocket(14.0)
    part = g.body[1]
    a0 = bv.momentum_area_at(g, 1, 2.96, A_REF)
    x, r = part.profile(41)
    cf = lambda m_e: bc.local_friction(g, g.sections()[1][0], 2.96, m_e)  # noqa: E731
    _, r_eff, areas = bc.coupled_suction(2.96, x.tolist(), r.tolist(), a0, cf)
    angles = [
        math.degrees(math.atan((r_eff[i] - r_eff[i + 1]) / (x[i + 1] - x[i]))) for i in range(40)
    ]
    assert angles[0] < 5.0 < angles[10] < 15.0
    assert areas[-1] > areas[0]
    dx, dr = float(x[1] - x[0]), float(r[0] - r[1])
    assert bc.thickens_at_corner(2.96, dx, dr, 0.05, a0)
    assert not bc.thickens_at_corner(1.2, dx, dr, 0.05, bv.momentum_area_at(g, 1, 1.2, A_REF))
    held = bv.displaced_boattail_suction(g, 1, 1.5, 1.0, A_REF)
    assert bc.grown_boattail_suction(g, 1, 1.5, 1.0, A_REF) == pytest.approx(held, rel=0.01)


def test_layer_growth_option() -> None:
    """``Methods.boattail_layer_growth`` (off by default and in the legacy set): on, the
    suction at M 2.96 falls below the held layer's, more for a longer run ahead (2, 14, 40
    d of cylinder); off, the held layer's transition drag exactly."""
    assert not Methods().boattail_layer_growth
    assert not Methods.legacy_2026().boattail_layer_growth
    on = Methods(boattail_layer_growth=True)
    mach, cds = 2.96, []
    for cyl in (2.0, 14.0, 40.0):
        g = _rocket(cyl)
        held = transition_drag(g, mach, A_REF, Methods())
        grown = transition_drag(g, mach, A_REF, on)
        assert 0.0 < grown < held
        cds.append(grown / held)
    assert cds[0] > cds[1] > cds[2]
