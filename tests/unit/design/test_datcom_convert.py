"""DATCOM -> sixdof conversion (``sixdof.design.datcom``): sixdof's own aerodynamic model
(``sixdof.core.aero`` through ``datcom_report.evaluate``), fed the imported table, gives back
DATCOM's CN, CM, CA, CY, CLN, CLL and damping sums at every tabulated (Mach, alpha) of every
sample; per-degree -> per-radian and reference rescaling term by term; XCG -> stations from
the base; scenario use; named refusals."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from tests.conftest import SHARED

from sixdof.config.load import load_scenario
from sixdof.design.datcom import import_datcom
from sixdof.design.datcom_parse import DatcomWarning
from sixdof.design.datcom_report import (
    evaluate,
    packed_table,
    report_data,
    report_markdown,
    round_trip,
)
from sixdof.errors import ScenarioError

DATCOM = SHARED / "aero" / "datcom"
SHOHEI = DATCOM / "shohei-roll-analysis" / "for006.dat"
SSM = DATCOM / "ssm-gazebo-mm40b3" / "for006.dat"
JAVELIN = DATCOM / "bermejus-javelin" / "for006.dat"
ARCAS = DATCOM / "lkampoli-arcas" / "for006.dat"
DEG = 180.0 / math.pi


def _import(path, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DatcomWarning)
        return import_datcom(path, *args, **kwargs)


CASES = [(SHOHEI, 1), (SSM, 1), (ARCAS, 1)] + [(JAVELIN, k) for k in range(1, 8)]


@pytest.mark.parametrize(("path", "case"), CASES, ids=lambda v: getattr(v, "parent", v))
def test_sixdof_model_gives_back_datcom_at_every_tabulated_point(path, case):
    """The mapping is algebraically exact at the grid points, so the only error is float
    rounding: 1e-9 relative, far inside DATCOM's print rounding (0.5e-3)."""
    imported = _import(path, case=case)
    worst = round_trip(imported)
    grid = imported.datcom
    for name, error in worst.items():
        column = {"CMQ+CMAD": "CMQ", "CLNR": "CLNR", "CLLP": "CLLP"}.get(name, name)
        size = max(1.0, float(np.nanmax(np.abs(grid[column]))))
        assert error <= 1e-9 * size, (name, error)
    assert {"CN", "CM", "CA"} <= set(worst)
    if case == 1:
        assert {"CMQ+CMAD", "CLNR", "CLLP"} <= set(worst)


def test_negative_alpha_rows_of_a_symmetric_configuration_are_reproduced():
    """Javelin case 1 prints alpha -65..30: sixdof's |alpha| tables with the sign carried by
    the model terms give the printed alpha < 0 rows to print rounding (1e-3: both the
    printed mirror value and the printed row are rounded to 3 decimals)."""
    imported = _import(JAVELIN, case=1)
    packed = packed_table(imported)
    from sixdof.design.datcom_parse import read_for006

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DatcomWarning)
        run = read_for006(JAVELIN)
    checked = 0
    for condition in run.cases[0].conditions:
        table = condition.tables[("BODY-FIN SET 1 AND 2", "static")]
        for k, alpha in enumerate(table.alpha):
            if alpha < 0 and -alpha in imported.aero["alpha_deg"]:
                got = evaluate(packed, imported, condition.flight["mach"], float(alpha))
                for name in ("CN", "CM", "CA"):
                    assert abs(got[name] - table.values[name][k]) <= 1.0e-3 + 1e-12, (alpha, name)
                checked += 1
    assert checked == 6 * 6  # -5 .. -30 at 6 Mach numbers


def test_per_degree_to_per_radian_and_feet_to_metres():
    """Shohei (REV 3/99, feet, per degree): cz_alpha(0) = -CNA(0) x 180/pi; cm_alpha(0) =
    CMA(0) x 180/pi; cmq = (CMQ + CMAD) x 180/pi with DATCOM's own references."""
    imported = _import(SHOHEI)
    c = imported.aero["coefficients"]
    assert c["cz_alpha"][0][0] == pytest.approx(-0.2739 * DEG, rel=1e-12)
    assert c["cm_alpha"][0][0] == pytest.approx(-0.3603 * DEG, rel=1e-12)
    assert c["cz_alpha"][0][2] == pytest.approx(-2.427 / (8.0 / DEG), rel=1e-12)  # secant
    assert c["cmq"][0][0] == pytest.approx((-6.584 - 1.652) * DEG, rel=1e-12)
    assert c["clp"][0][1] == pytest.approx(-0.419 * DEG, rel=1e-12)
    assert c["cx0"][0] == pytest.approx(-0.371, rel=1e-12)
    s = imported.source  # header defaults (no SREF/LREF card), feet
    assert (s["sref_from"], s["lref_from"]) == ("page header", "page header")
    assert s["sref_m2"] == pytest.approx(11.045 * 0.3048**2, rel=1e-12)
    assert s["reference_diameter_m"] == pytest.approx(3.75 * 0.3048, rel=1e-12)
    # base = LNOSE + LCENTR = 37.5 ft, XCG = 18.75 ft from the nose
    assert imported.aero["reference_point_m"] == pytest.approx(18.75 * 0.3048, rel=1e-12)


def test_reference_rescaling_term_by_term():
    """Javelin (per radian, LREF 0.05 m, LATREF 0.268 m): with sixdof's d = 0.1 m and A =
    0.02 m^2 every coefficient is DATCOM's times SREF/A, x LREF/d (pitch moments),
    x LATREF/d (yaw, roll moments), x (L/d)^2 (rate terms): 1e-12 relative."""
    own = _import(JAVELIN)
    other = _import(JAVELIN, 0.1, 0.02)
    sref, lref, latref = 1.266768698e-02, 0.05, 0.268
    assert own.source["sref_m2"] == sref and own.source["latref_m"] == latref
    s, l, b = sref / 0.02, lref / 0.1, latref / 0.1
    factors = {"cz_alpha": s / 1.0, "cx0": s, "cx_alpha2": s, "cy_beta": s,
               "cm_alpha": s * l / (lref / lref), "cn_beta": s * b / (latref / lref),
               "clp": s * b**2 / (latref / lref) ** 2}  # fmt: skip
    for name, factor in factors.items():
        mine = np.asarray(own.aero["coefficients"][name])
        theirs = np.asarray(other.aero["coefficients"][name])
        np.testing.assert_allclose(theirs, factor * mine, rtol=1e-12, atol=1e-300, err_msg=name)
    # own references: d = LREF, so LATREF/d = 5.36 in the yaw and roll terms
    row = own.datcom
    np.testing.assert_allclose(
        own.aero["coefficients"]["cn_beta"], (latref / lref) * row["CLNB"], rtol=1e-12
    )
    np.testing.assert_allclose(
        other.aero["coefficients"]["cmq"], s * l**2 * (row["CMQ"] + row["CMAD"]), rtol=1e-12
    )
    np.testing.assert_allclose(
        other.aero["coefficients"]["cnr"], s * b**2 * row["CLNR"] + s * l**2 * row["CMAD"],
        rtol=1e-12,
    )  # fmt: skip
    # the force due to pitch and yaw rate: CN is up (-z), one length ratio for the rate
    np.testing.assert_allclose(
        other.aero["coefficients"]["czq"], -s * l * (row["CNQ"] + row["CNAD"]), rtol=1e-12
    )
    np.testing.assert_allclose(
        other.aero["coefficients"]["cyr"], s * b * row["CYR"] + s * l * row["CNAD"], rtol=1e-12
    )
    # a different reference changes no load: the round trip holds for either
    assert max(round_trip(other).values()) <= 1e-9 * 2000.0


def test_reference_point_from_the_body_card_and_override():
    arcas = _import(ARCAS)  # X array: base at its largest X, 1.04013 m
    assert arcas.aero["reference_point_m"] == pytest.approx(1.04013 - 0.7286625, rel=1e-12)
    javelin = _import(JAVELIN)  # LNOSE + LCENTR = 1.11 m, XCG 0.446 m
    assert javelin.aero["reference_point_m"] == pytest.approx(1.11 - 0.446, rel=1e-12)
    ssm = _import(SSM)  # 0.37 + 5.58 - 3.243
    assert ssm.aero["reference_point_m"] == pytest.approx(5.95 - 3.243, rel=1e-12)
    given = _import(ARCAS, reference_point_m=0.5)
    assert (
        given.aero["reference_point_m"] == 0.5 and given.source["reference_point_from"] == "given"
    )


def test_report_lists_mappings_gaps_and_datcom_warnings():
    imported = _import(SHOHEI)
    data = report_data(imported)
    assert {m["sixdof"] for m in data["mappings"]} >= {
        "cz_alpha", "cm_alpha", "cx0", "cx_alpha2", "cy_beta", "cn_beta", "clp", "cmq", "cnr",
    }  # fmt: skip
    assert {"czq", "cyr"} <= {m["sixdof"] for m in data["mappings"]}  # CNQ, CYR: flown
    assert not any(g.startswith(("CNQ ", "CYR ", "CNAD ")) for g in data["gaps"])
    assert any(g.startswith("CAQ (axial force due to pitch rate)") for g in data["gaps"])
    kinds = {(m["kind"], m["line"]) for m in data["datcom_messages"]}
    assert ("extrapolation", 246) in kinds and ("nan", 870) not in kinds  # 870: case 2
    text = report_markdown(imported, round_trip(imported))
    assert "| `cmq` | CMQ + CMAD |" in text and "ANGLE OF ATTACK GREATER THAN 8.0" in text
    javelin = report_data(_import(JAVELIN, case=2))  # deflected: no damping printed
    assert any(g.startswith("pitch damping (CNQ, CMQ") for g in javelin["gaps"])
    assert any(g.startswith("CM: alpha < 0 rows dropped") for g in javelin["gaps"])


def test_bad_selections_are_one_line_errors(tmp_path):
    with pytest.raises(
        ScenarioError, match=r"for006\.dat: case = 9: no such case; the file has \[1, 2\]$"
    ):
        _import(SHOHEI, case=9)
    with pytest.raises(ScenarioError, match=r"case = 2: has no STATIC AERODYNAMICS table"):
        _import(SHOHEI, case=2)
    with pytest.raises(ScenarioError, match=r"altitude_m = 500.0: no flight condition there"):
        _import(ARCAS, altitude_m=500.0)
    text = SHOHEI.read_text()
    shifted = tmp_path / "for006.dat"  # every alpha = 0 row moved to alpha = 2
    shifted.write_text("\n".join(
        line.replace("     0.00 ", "     2.00 ", 1) if line.startswith("          0.00 ") else line
        for line in text.split("\n")
    ))  # fmt: skip
    with pytest.raises(ScenarioError) as err:
        _import(shifted)
    assert str(err.value).startswith(f"{shifted}: case 1 ALPHA = [2.0, 4.0, 8.0")
    assert "a row at alpha = 0" in str(err.value) and "\n" not in str(err.value)


def _scenario(tmp_path, aero: str) -> object:
    path = tmp_path / "scenario.toml"
    path.write_text(
        f"""
[launch]
elevation_deg = 60.0
speed_m_s = 60.0
[vehicle]
reference_diameter_m = 0.127
[vehicle.mass]
initial_kg = 11.8
cg_initial_m = 0.66
inertia_initial_kg_m2 = {{ xx = 0.03, yy = 1.4, zz = 1.4 }}
[vehicle.aerodynamics]
{aero}
"""
    )
    return load_scenario(path)


def test_scenario_datcom_key_gives_the_same_table(tmp_path):
    scenario = _scenario(tmp_path, f'datcom = "{JAVELIN}"\ncase = 1')
    expected = _import(JAVELIN, 0.127)
    aero = scenario.vehicle.aerodynamics
    assert aero.mach == expected.aero["mach"] and aero.alpha_deg == expected.aero["alpha_deg"]
    assert aero.reference_point_m == pytest.approx(1.11 - 0.446, rel=1e-12)
    for name, table in expected.aero["coefficients"].items():
        np.testing.assert_array_equal(np.asarray(aero.coefficients[name]), np.asarray(table))
    moved = _scenario(tmp_path, f'datcom = "{JAVELIN}"\nreference_point_m = 0.7')
    assert moved.vehicle.aerodynamics.reference_point_m == 0.7


@pytest.mark.parametrize(
    ("lines", "message"),
    [
        ('datcom = "missing.dat"', r"vehicle\.aerodynamics\.datcom = 'missing\.dat': no such file"),
        (
            f'datcom = "{JAVELIN}"\ncase = "1"',
            r"vehicle\.aerodynamics\.case = '1': expected an integer",
        ),
        (f'datcom = "{JAVELIN}"\ncase = 8', r"case = 8: no such case"),
        (
            f'datcom = "{JAVELIN}"\nmach = [0.1]',
            r"the file gives \['mach'\]; do not also give them",
        ),
        (
            f'datcom = "{DATCOM / "openpost-digital-datcom" / "for006.dat"}"',
            "this is Digital DATCOM",
        ),
    ],
)
def test_scenario_datcom_errors_are_one_line(tmp_path, lines, message):
    with pytest.raises(ScenarioError, match=message) as err:
        _scenario(tmp_path, lines)
    assert "\n" not in str(err.value)


def _edited(tmp_path, old: str, new: str, count: int = -1):
    """A copy of the Shohei sample with ``old`` replaced (the sample stays in place)."""
    path = tmp_path / "for006.dat"
    path.write_text(SHOHEI.read_text().replace(old, new, count))
    return path


def test_a_case_at_nonzero_sideslip_is_refused(tmp_path):
    path = _edited(tmp_path, "SIDESLIP =       0.00 DEG", "SIDESLIP =       4.00 DEG")
    with pytest.raises(ScenarioError) as err:
        _import(path)
    assert str(err.value).startswith(f"{path}: line ")
    assert "SIDESLIP = 4.0: 0 deg (sixdof takes the lateral terms from CYB, CLNB" in str(err.value)


def test_a_coefficient_with_an_unreadable_value_is_refused_by_name(tmp_path):
    # the static table's alpha = 8 CN field (line 702) overflowed
    path = _edited(tmp_path, "8.00     2.427    -2.967", "8.00   *******    -2.967", 1)
    with pytest.warns(DatcomWarning) as caught, pytest.raises(ScenarioError) as err:
        import_datcom(path)
    assert f"{path}:702: CN = ******* (overflow in the print); read as NaN" in [
        str(w.message) for w in caught
    ]
    assert str(err.value) == (
        f"{path}: case 1 CN, CNA at alpha = 0 = 'NaN': a printed value at every Mach and "
        "alpha >= 0 for cz_alpha; 1 missing (blank or unreadable in the print), the first "
        "at mach = 2.36, alpha = 8 deg"
    )


def test_scaled_model_runs_and_unknown_units_are_refused(tmp_path):
    path = _edited(tmp_path, "THE SCALE FACTOR IS   1.0000", "THE SCALE FACTOR IS   0.5000")
    with pytest.raises(ScenarioError, match=r"case 1 SCALE = 0\.5: 1 \(a scaled-model run"):
        _import(path)
    path = _edited(tmp_path, "UNITS ARE IN FEET", "UNITS ARE IN FURLONGS")
    with pytest.raises(ScenarioError, match=r"line 68 units = 'FURLONGS': one of \['FEET'"):
        _import(path)


def test_truncated_and_resealed_copies_never_raise_anything_but_one_line(tmp_path):
    """Every sample cut every 97 lines, with and without an END OF JOB line appended: the
    import either succeeds or raises a one-line ScenarioError (no other exception)."""
    path = tmp_path / "for006.dat"
    outcomes = {"ok": 0, "refused": 0}
    for sample in (SHOHEI, SSM, JAVELIN, ARCAS):
        lines = sample.read_text().split("\n")
        for cut in range(1, len(lines), 97):
            for tail in ([], ["    *** END OF JOB ***"]):
                path.write_text("\n".join(lines[:cut] + tail))
                try:
                    _import(path)
                    outcomes["ok"] += 1
                except ScenarioError as exc:
                    assert "\n" not in str(exc) and str(exc).startswith(str(path))
                    outcomes["refused"] += 1
    assert outcomes["refused"] > 0 and outcomes["ok"] > 0


def test_a_case_with_fewer_conditions_than_its_card_is_refused(tmp_path):
    """Cut at line 2000 (Mach 0.5, before its static table), resealed with END OF JOB:
    $FLTCON asked for 8 Mach numbers, 2 are complete."""
    path = tmp_path / "for006.dat"
    lines = SSM.read_text().split("\n")
    path.write_text("\n".join(lines[:2000] + ["    *** END OF JOB ***"]))
    with pytest.raises(ScenarioError) as err:
        _import(path)
    assert str(err.value) == (
        f"{path}: case 1 NMACH = 8: as many printed; the file has 2 (case 1 incomplete)"
    )


def test_scenario_load_is_quiet_about_nan_fields_the_table_does_not_use(tmp_path):
    """Arcas' overflowed dynamic pressures (lines 577...) are not in the table: loading
    the scenario raises no warning (the command and the report still list them)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        scenario = _scenario(tmp_path, f'datcom = "{ARCAS}"')
    assert scenario.vehicle.aerodynamics.mach == [0.6, 1.0, 1.5, 2.3, 4.63]
