"""Arcas Robin forebody axial force traced term by term (docs/aerodynamics.md §6.7,
verification/aero/arcas_axial.py): the body friction checked on its own by the two model
lengths, and the supersonic boattail term against an independent published correlation.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "verification" / "aero"))
import arcas_axial  # noqa: E402
import cases  # noqa: E402

from sixdof.design.drag import boattail_recompression, expansion_pressure  # noqa: E402
from sixdof.design.normal_force import Methods  # noqa: E402

needs_data = pytest.mark.skipif(
    not cases.REFERENCE.is_dir(), reason="needs ../shared/aero/reference (the data)"
)


@needs_data
def test_friction_of_the_extra_cylinder_supersonic() -> None:
    """Long minus short forebody C_A (12.55 in more cylinder: its friction, less the
    0.001-0.005 that the longer run's thicker layer takes off the boattail's suction; every
    other predicted term cancels) against TN D-4014, M 2.3-4.63, fins on and off: within
    0.008, the sum of the report's +-0.004 on each C_A. All 8 pass (-0.0006 to +0.0072;
    -0.0022 to +0.0061 with the bare wall's boattail): the compressible turbulent friction
    (Sommer & Short) is right per length, so the fins-off excess (0.006-0.027 there) sits
    at the nose, the boattail or the base, common to both models.
    At M 1.8 and in TN D-4013 (M 0.6-1.2) the measured increment is 0.007-0.10 below the
    friction (reported in docs §6.7, not gated: below M 1 no forebody term of the build-up
    depends on the cylinder's length but friction)."""
    rows = arcas_axial.length_increments()
    sup = [(f, m, p, d) for f, m, p, d in rows if m >= 2.3]
    assert len(sup) == 8
    for fins, mach, pred, meas in sup:
        assert abs(meas - pred) <= 0.008, (fins, mach, pred, meas)
    low = [(f, m, p, d) for f, m, p, d in rows if m < 2.3]
    assert all(d < p for _, _, p, d in low)


@needs_data
def test_measured_forebody_moved_to_the_boattail_end() -> None:
    """The reports take the base pressure off over the whole 1.470 in disc; the lip's
    forward face (1.308 to 1.470 in, 0.0889 A_ref) at that pressure is taken off the
    measured forebody C_A too, by hand: TN D-4014 short fins on, M 2.3, C_A,c 0.0352:
    C_p,b = -1.383 x 0.0352 / 0.42684 = -0.11405, 0.3328 + 0.11405 x 0.088896 = 0.34294;
    TN D-4013 short fins off, M 0.6, base force -0.0294 (the sting's base above free
    stream): C_p,b = +0.06888, 0.2217 - 0.06888 x 0.088896 = 0.21558 (to 1e-4)."""
    rows = {(r["model"], r["mach"]): r for r in cases.read("arcas_robin_summary.csv")}
    assert abs(cases.ARCAS_LIP_AREA - 0.088896) < 1e-6
    got = cases.arcas_measured_forebody(rows[("short", "2.3")], True)
    assert got == pytest.approx(0.34294, abs=1e-4)
    got = cases.arcas_measured_forebody(rows[("short", "0.6")], False)
    assert got == pytest.approx(0.21558, abs=1e-4)
    moved = [
        abs(cases.arcas_measured_forebody(r, fins) - float(r[key]))
        for r in rows.values()
        for fins, key in ((True, "forebody_ca_fins_on"), (False, "forebody_ca_fins_off"))
    ]
    assert len(moved) == 44 and max(moved) < 0.012


def test_boattail_march_agrees_with_mcdrag_in_its_range() -> None:
    """The supersonic boattail term (TR 1328 march, ``boattail_recompression``) against
    McCoy's MC DRAG correlation (BRL-TR-02293, 1981; an empirical fit to projectile range
    data, shallow boattails), 5-9 deg boattails of 0.8-1 calibre, M 1.5-4: within
    15 % (the spread seen is 2-12 %; the bound says the two attached-flow estimates agree,
    against the 35-55 % by which the Arcas fins-off data fall below the term). Both lie
    below the simple Prandtl-Meyer wave (no recompression). At 15 deg (the Arcas Robin),
    MC DRAG's Busemann second-order shoulder pressure is more than 10 % short of the exact
    Prandtl-Meyer value from M 3 (32 % at M 3.96): its lower drag there is the expansion
    series' error outside its range, so it is not used in its place."""
    for deg, length in ((5.0, 1.0), (7.0, 1.0), (9.0, 0.8)):
        tb = math.tan(math.radians(deg))
        r0, r1 = 0.5, 0.5 - tb * length
        ring = 1.0 - (r1 / r0) ** 2
        for mach in (1.5, 2.0, 3.0, 4.0):
            march = -boattail_recompression(mach, (0.0, length), (r0, r1)) * ring
            mcdrag = arcas_axial.mcdrag_boattail(mach, length, tb)
            wave = -expansion_pressure(mach, math.atan(tb)) * ring
            assert abs(march / mcdrag - 1.0) <= 0.15, (deg, mach, march, mcdrag)
            assert max(march, mcdrag) < wave
    tb = math.tan(math.radians(15.0))
    for mach, short_by in ((3.0, 0.10), (3.96, 0.30)):
        z = mach * mach - 1.0
        busemann = 2 * tb / math.sqrt(z) - (2.4 * mach**4 - 4 * z) * tb**2 / (2 * z * z)
        assert busemann < (1.0 - short_by) * -expansion_pressure(mach, math.atan(tb))


@needs_data
def test_layer_grown_through_the_boattail_option() -> None:
    """``Methods.boattail_layer_growth`` (design/boattail_coupled.py, coupled to TR 1328's
    march; docs §6.7): the Arcas forebody C_A gated points, 31 of 44 pass with it against
    the held layer's 29 on the same march (fins off short M 1.8 and 2.3 come in; fins off
    short M 1.5 and long M 1.8 stay out, the layer there barely thickens through the
    expansion); no point drops out, fins on stay within 8 % at M >= 1.5; but the
    long - short increment fins off at M 3.96 then misses the 0.008 gate of
    ``test_friction_of_the_extra_cylinder_supersonic`` (0.0088: the grown layer takes
    0.0026 more off the long model's boattail than the short one's, against 0.0010 with
    the held layer). The default since (the method of characteristics on the held
    layer's displacement body, design/boattail_characteristics.py) brings the same two
    points in, leaves the same two out and keeps that gate."""
    march = Methods(boattail="second_order")
    grown = Methods(boattail_layer_growth=True)

    def forebody(m: Methods) -> list[cases.Check]:
        return [c for c in cases.arcas_checks(m) if c.gated and c.quantity == "forebody CA"]

    ca, base, default = forebody(grown), forebody(march), forebody(Methods())
    counts = (len(ca), sum(c.passes for c in ca), sum(c.passes for c in base))
    assert counts + (sum(c.passes for c in default),) == (44, 31, 29, 31)
    assert all(g.passes and d.passes for g, b, d in zip(ca, base, default, strict=True) if b.passes)
    misses = {("Arcas Robin short, fins off", 1.5), ("Arcas Robin long, fins off", 1.8)}
    for checks in (ca, default):
        assert {(c.case, c.mach) for c in checks if c.mach >= 1.5 and not c.passes} == misses
    on = [c for c in ca if c.mach >= 1.5 and "fins on" in c.case]
    assert len(on) == 11 and max(abs(c.error) for c in on) < 0.08
    worst = max(
        abs(meas - pred) for _, m, pred, meas in arcas_axial.length_increments(grown) if m >= 2.3
    )
    assert 0.008 < worst < 0.009
