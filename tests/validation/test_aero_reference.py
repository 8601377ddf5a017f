"""sixdof.design against published aerodynamic data (docs/aerodynamics.md §6).

Tolerances are the data's own uncertainty plus the method class's expected error, as
../shared/aero/reference/README.md gives them (never widened here). Comparisons the
library misses are listed in ``KNOWN_MISSES`` with the reason (docs/aerodynamics.md
§6.7): the test asserts the tolerance at every other gated point and that the set of
misses is exactly the documented one, so a regression fails and a fix is noticed.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "verification" / "aero"))
import cases  # noqa: E402

from sixdof.design.normal_force import Methods  # noqa: E402

pytestmark = pytest.mark.skipif(
    not cases.REFERENCE.is_dir(), reason="needs ../shared/aero/reference (the data)"
)


def _misses(checks: list[cases.Check]) -> set[tuple[str, str, float]]:
    return {
        (c.case, c.quantity.split(" at ")[0], c.mach) for c in checks if c.gated and not c.passes
    }


def test_barrowman_worked_examples_to_one_percent() -> None:
    """Barrowman's printed CN_alpha and CP (NARAM-8, TIR-33): 1 %, boattail CP 10 %."""
    checks = cases.barrowman_checks()
    assert len(checks) == 20
    bad = [(c.case, c.quantity, round(c.error, 4)) for c in checks if not c.passes]
    assert not bad


def test_basic_finner_above_mach_1_8() -> None:
    """Army-Navy Basic Finner, DREV-TM-9703 Table IX, M >= 1.8: CN_alpha 10 %, XCP
    0.25 cal (both at the group's rms yaw, as the table's linear fit saw them),
    Cmq + Cm_alpha_dot 20 %, Clp 15 %, CX0 10 %; misses listed below."""
    checks = [c for c in cases.basic_finner_checks() if c.mach >= 1.8 and c.gated]
    assert len(checks) == 30
    for c in checks:
        if (c.quantity, c.mach) in BASIC_FINNER_MISSES:
            assert not c.passes, f"{c.quantity} at M {c.mach} now passes: update the docs"
            continue
        assert c.passes, (c.quantity, c.mach, c.predicted, c.measured, c.error)


def test_basic_finner_below_mach_1_8() -> None:
    """M 1.08-1.29: CN_alpha 15 %, XCP 0.25 cal and CX0 15 % gated; all pass (CX0 -8.8 %
    and -3.1 % with the fins' two-dimensional trailing-edge base and blunted leading
    edges; -26 % and -18 % without)."""
    checks = [c for c in cases.basic_finner_checks() if c.mach < 1.8 and c.gated]
    assert len(checks) == 6
    assert {(c.quantity, c.mach) for c in checks if not c.passes} == set()


#: (quantity, Mach) of the Basic Finner misses, measured error in the comment (docs §6.7).
#: With the second-order body (TR 1328) and TR 1307's carry-over for fins flush with the
#: base, CX0 and XCP pass everywhere; with the body's own pitch-rate loading (linear
#: theory, docs §4) Cmq + Cm_alpha_dot passes at all six points. C_N_alpha compared at
#: the flown rms yaw (Table IX fits C_N linear in yaw). M 2.375 (-12.7 %) passes since
#: Busemann's C2 has its 2 (not 4) in the denominator (-9.5 %; the wedge fins' lift
#: +4.6 % to +9.3 %, tests/unit/design/test_busemann.py); C_lp stays within 15 % with each
#: strip's own tip-cone loss (test_roll_tip_cone.py): no miss is left.
BASIC_FINNER_MISSES: set[tuple[str, float]] = set()


def test_basic_finner_single_shots_reported() -> None:
    """DREV Table VII single shots, M >= 1.8, DBSQ >= 0.5 deg^2 (reported, docs §6.7):
    against the secant at each shot's rms yaw, 11 of 13 within 10 % (10 before Busemann's
    C2 was corrected: M 4.42 at 45 deg^2 -11 %, now -7.7 %); the two outside are the
    scatter the reference README names (M 1.85, 2.97)."""
    checks = cases.basic_finner_shot_checks()
    assert len(checks) == 13
    assert not any(c.gated for c in checks)
    outside = {round(c.mach, 3) for c in checks if not c.passes}
    assert outside == {1.85, 2.97}


def test_tr1328_bodies_alone() -> None:
    """NACA TR 1328 cone- and ogive-cylinders, M 3.00 and 4.24: CN_alpha 10 %, XCP
    0.3 cal: all pass with the second-order shock-expansion body (72 with the linear
    one); the count is pinned."""
    checks = cases.tr1328_checks()
    assert len(checks) == 120
    passed = sum(c.passes for c in checks)
    assert passed == TR1328_PASSED, (
        f"{passed} of 120 pass; docs/aerodynamics.md says {TR1328_PASSED}"
    )
    short = [c for c in checks if c.case.startswith("TR1328 cone") and c.case.endswith("+ 2 cal")]
    assert all(c.passes for c in short if c.quantity == "XCP")


TR1328_PASSED = 120


def test_arcas_robin_by_regime() -> None:
    """NASA TN D-4013/4014 Arcas Robin: CN at 4 deg, CP and forebody CA by regime with
    the reference README's tolerances; the number passing is pinned (docs §6.6)."""
    checks = [c for c in cases.arcas_checks() if c.gated]
    passed = sum(c.passes for c in checks)
    assert (len(checks), passed) == (ARCAS_GATED, ARCAS_PASSED)


ARCAS_GATED, ARCAS_PASSED = 106, 82


def test_arcas_robin_forebody_axial_force() -> None:
    """Forebody C_A (friction + wave + fin pressure, TN D-4013/4014), measured to the
    boattail's end (the lip's face at the base pressure taken off, ``cases.
    arcas_measured_forebody``): 31 of 44 gated points pass (29 with TR 1328's march for
    the boattail instead of the method of characteristics; 24 with the march on the bare
    wall instead of the displacement body; 20 with the lip's face left in; 13 with
    Fleeman's cone correlation on the nose); the supersonic fins-off points stay 3-17 %
    high (docs §6.7, verification/aero/arcas_axial.py)."""
    checks = [c for c in cases.arcas_checks() if c.gated and c.quantity == "forebody CA"]
    assert (len(checks), sum(c.passes for c in checks)) == (44, ARCAS_CA_PASSED)


ARCAS_CA_PASSED = 31


def test_arcas_robin_body_alone_supersonic() -> None:
    """Fins-off CN at 4 deg, M >= 1.5 (the body alone): 9 of 11 pass with the second-
    order body (5 with the linear one); the misses are the short model at M 4.63
    (-0.084) and the long one at M 3.96 (-0.052), docs §6.7."""
    checks = [
        c
        for c in cases.arcas_checks()
        if c.gated and c.mach >= 1.5 and "fins off" in c.case and c.quantity.startswith("CN")
    ]
    assert (len(checks), sum(c.passes for c in checks)) == (11, ARCAS_BODY_PASSED)


ARCAS_BODY_PASSED = 9


def test_arcas_robin_body_alone_transonic() -> None:
    """Fins-off CN at 4 deg, M 0.6-1.2 (the body alone): 9 of 11 pass with USAF DATCOM's
    transonic fairing (design/transonic_body.py; 6 with the theory alone, body_transonic =
    "theory"): short M 1.0 and 1.2 and long M 0.9 come in; short M 0.9 and 0.95 stay low
    (-0.071, -0.105), docs §6.7."""
    for m, expected in ((Methods(), ARCAS_BODY_TRANSONIC_PASSED), (THEORY, 6)):
        checks = [
            c
            for c in cases.arcas_checks(m)
            if c.gated and c.mach < 1.5 and "fins off" in c.case and c.quantity.startswith("CN")
        ]
        assert (len(checks), sum(c.passes for c in checks)) == (11, expected)


ARCAS_BODY_TRANSONIC_PASSED = 9
THEORY = Methods(body_transonic="theory")


def test_arcas_fin_increment_supersonic() -> None:
    """Fin increment (fins on minus off) of the Arcas Robin's secant C_N_alpha, M >= 1.5,
    within 15 % (reference README §2): the fins and TR 1307's carry-over onto the body
    for fins ending 0.27 in ahead of the base, partly on the boattail (the full
    slender-body carry-over was 19-43 % high at all 11 points)."""
    checks = [c for c in cases.arcas_increment_checks() if c.gated]
    assert len(checks) == 11
    assert all(c.passes for c in checks), [(c.case, c.mach, round(c.error, 3)) for c in checks]


def _load_script(path: Path):
    spec = importlib.util.spec_from_file_location("derive_aero_122_test", path)
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look the module up by name
    spec.loader.exec_module(module)
    return module


def test_122mm_table_reproduced_exactly() -> None:
    """examples/generic_122mm/derive_aero.py is a call into the library; with
    Methods.legacy_2026 it writes the committed aero_table.toml byte for byte."""
    here = REPO / "examples" / "generic_122mm"
    da = _load_script(here / "derive_aero.py")
    g = da.generic_122mm_geometry()
    table = da.build_table(
        g, cg_damping_station=da.CG_INITIAL_M, reference_point_m=da.REFERENCE_POINT_M
    )
    committed = (here / "aero_table.toml").read_text()
    header = committed.split("[vehicle.aerodynamics]")[0]
    assert da.toml_fragment(table, header) == committed
    scenario = (here / "scenario.toml").read_text()
    assert committed in scenario


def test_basic_finner_roll_forcing_supersonic() -> None:
    """DREV Table X, fins canted 2 and 4 deg, M >= 1.38: Cl_delta within 40 % (the table's
    own scatter); positive cant gives positive roll forcing."""
    checks = [c for c in cases.basic_finner_cant_checks() if c.mach >= 1.3]
    assert len(checks) == 13
    assert all(c.predicted > 0 for c in checks)
    assert all(c.passes for c in checks), [(c.mach, round(c.error, 3)) for c in checks]


@pytest.mark.xfail(
    strict=True,
    reason="transonic roll forcing (not gated by the issue): +34 %, +69 %, +99 % at "
    "M 1.058, 1.116, 1.254 with the slender-body sonic value (+104 %, +120 %, +100 % with "
    "strip theory); the data stay near the sonic value 8.5 to M 1.25, the bridge to strip "
    "theory at beta A = 1.5 rises too early (docs/aerodynamics.md §6.7)",
)
def test_basic_finner_roll_forcing_transonic() -> None:
    checks = [c for c in cases.basic_finner_cant_checks() if c.mach < 1.3]
    assert all(c.passes for c in checks)


def test_basic_finner_roll_sonic_limit() -> None:
    """Below M 1.3 (not gated by the README): with slender-body roll at M = 1 (Adams &
    Dugan, NACA TR 1088; docs §4) Cl_delta at M 1.058 is within the 40 % of Table X
    (+34 %; +104 % with strip theory) and C_lp at M 1.077 +29 % (+104 %); the sonic
    values themselves, C_lp -16.8 and Cl_delta 8.47, are within 8 % and 3 % of the data
    at M 1.077 and 1.058 (-18.16, 8.24). The set passing is pinned."""
    cant = [c for c in cases.basic_finner_cant_checks() if c.mach < 1.3]
    assert {c.mach for c in cant if c.passes} == {1.058}
    clp = [c for c in cases.basic_finner_checks() if c.quantity == "Clp" and c.mach < 1.3]
    assert [round(c.error, 2) for c in clp] == [0.29, 0.52]
