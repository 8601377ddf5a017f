"""Bad design input (issue 10 item 7): each case below is one line
``error: FILE: KEY = VALUE: expected ...`` and exit status 2, with nothing written. Every
case failed before its fix: a traceback (OverflowError, zlib.error), several lines naming
derived keys instead of the key given, a lookup error hiding why a motor file was
skipped, or an .ork imported with a geometry no scenario could load."""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest
from tests.unit.cli.test_cli_aero import GEOMETRY
from typer.testing import CliRunner

from sixdof.cli import app
from sixdof.errors import ScenarioError, ScenarioErrors

REPO = Path(__file__).resolve().parents[3]
MOTORS = REPO / "tests" / "data" / "motors"
SIMPLE = REPO.parent / "shared" / "designs" / "openrocket" / "A simple model rocket.ork"
runner = CliRunner()

#: A geometry scenario with a BATES motor and the dry mass from its parts
#: (docs/scenario.md "BATES motor", "Dry mass from the components").
DESIGN = (
    """
[launch]
elevation_deg = 85.0
rail_length_m = 3.0
[vehicle]
reference_diameter_m = 0.1
[vehicle.mass.structure]
body_density_kg_m3 = 1800.0
wall_m = 0.002
items = [{ name = "payload", mass_kg = 2.0, station_m = 1.6 }]
[vehicle.mass.bates]
count = 4
density_kg_m3 = 1750.0
outer_radius_m = 0.045
core_radius_m = 0.015
height_m = 0.15
aft_station_m = 0.05
case_kg = 1.5
[vehicle.motor]
time_s = [0.0, 0.05, 2.5, 2.7]
thrust_n = [0.0, 2500.0, 2300.0, 0.0]
[vehicle.aerodynamics]
reference_point_m = 1.0
"""
    + GEOMETRY
)  # the geometry of test_cli_aero's rocket


def _one_error_line(args: list[str], out: Path) -> str:
    r = runner.invoke(app, [*args, "--out", str(out)])
    lines = [ln for ln in r.output.strip().splitlines() if not ln.startswith("warning:")]
    assert r.exit_code == 2, r.output
    assert len(lines) == 1 and lines[0].startswith("error: "), r.output
    assert not out.exists() or not any(out.iterdir())  # nothing written
    return lines[0]


def test_the_design_itself_predicts(tmp_path: Path) -> None:
    """The base of the cases below is a good design (so each edit is what is refused)."""
    design = tmp_path / "rocket.toml"
    design.write_text(DESIGN)
    assert runner.invoke(app, ["check", str(design)]).exit_code == 0


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        # OverflowError in the fin's aspect ratio (a traceback)
        (
            "span_m = 0.1",
            "span_m = 1e308",
            "vehicle.geometry.fins[0].span_m = 1e+308: expected at most 200 m",
        ),
        # accepted: four 80 mm fins round a 100 mm body
        (
            "thickness_m = 0.004",
            "thickness_m = 0.08",
            "vehicle.geometry.fins[0].thickness_m = 0.08: 4 fin roots of that thickness do not "
            "fit around the body (circumference 0.314159 m at the root)",
        ),
        # OverflowError in the grain volume (a traceback)
        (
            "outer_radius_m = 0.045",
            "outer_radius_m = 1e300",
            "vehicle.mass.bates.outer_radius_m = 1e+300: expected at most 7.5 m",
        ),
        # four lines naming cg_dry_m and inertia_dry_kg_m2 = np.float64(nan)
        (
            "body_density_kg_m3 = 1800.0",
            "body_density_kg_m3 = 1e308",
            "vehicle.mass.structure.body_density_kg_m3 = 1e+308: expected at most 30000 kg/m^3",
        ),
        (
            "mass_kg = 2.0",
            "mass_kg = 1e308",
            "vehicle.mass.structure.items[0].mass_kg = 1e+308: expected at most 1e+07 kg",
        ),
        # four lines naming the NaN / infinite damping tables built about it
        (
            "reference_point_m = 1.0",
            "reference_point_m = nan",
            "vehicle.aerodynamics.reference_point_m = nan: expected a station within +-200 m",
        ),
        (
            "reference_point_m = 1.0",
            "reference_point_m = 1e308",
            "vehicle.aerodynamics.reference_point_m = 1e+308: expected a station within +-200 m",
        ),
        # a BATES motor computes the ignition CG only later: the error says what to give
        (
            "reference_point_m = 1.0",
            "",
            "vehicle.aerodynamics.reference_point_m = None: expected a number: the station the "
            "predicted moments are about",
        ),
    ],
)
def test_bad_design_toml(tmp_path: Path, old: str, new: str, message: str) -> None:
    design = tmp_path / "rocket.toml"
    assert old in DESIGN
    design.write_text(DESIGN.replace(old, new, 1))
    line = _one_error_line(["aero", str(design)], tmp_path / "out")
    assert line.startswith(f"error: {design}: {message}"), line


def _ork(tmp_path: Path, old: str, new: str) -> Path:
    """The simple model rocket with one edit of its XML, zipped again."""
    with zipfile.ZipFile(SIMPLE) as z:
        xml = z.read("rocket.ork").decode()
    assert old in xml
    path = tmp_path / "edited.ork"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("rocket.ork", xml.replace(old, new, 1))
    return path


FIN = "rocket/stage[0]'Sustainer'/bodytube[1]'Body tube'/trapezoidfinset[4]'Trapezoidal fin set'"


@pytest.mark.parametrize("command", ["ork", "aero"])
@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        # OverflowError in the tube's mass (a traceback)
        (
            "<length>0.3</length>",
            "<length>1e308</length>",
            "rocket/stage[0]'Sustainer'/bodytube[1]'Body tube'/length = '1e308': expected at "
            "most 200 m",
        ),
        # ValueError: non-finite value nan, writing the scenario (a traceback)
        ("<height>0.03</height>", "<height>1e308</height>", f"{FIN}/height = '1e308'"),
        # `ork` wrote a scenario that could not be loaded; `aero` named a temporary file
        (
            "<thickness>0.002</thickness>\n                <crosssection>",
            "<thickness>0.05</thickness>\n                <crosssection>",
            "geometry.fins[0].thickness_m = 0.05: 3 fin roots of that thickness do not fit",
        ),
    ],
)
def test_bad_ork(tmp_path: Path, command: str, old: str, new: str, message: str) -> None:
    design = _ork(tmp_path, old, new)
    args = [command, str(design), "--motors", str(MOTORS), "--config", "B4"]
    line = _one_error_line(args, tmp_path / "out")
    assert line.startswith(f"error: {design}: {message}"), line


def test_truncated_and_damaged_ork(tmp_path: Path) -> None:
    data = SIMPLE.read_bytes()
    truncated = tmp_path / "truncated.ork"
    truncated.write_bytes(data[: len(data) // 2])
    line = _one_error_line(["ork", str(truncated)], tmp_path / "out1")
    # was "neither a zip archive nor XML"
    assert line == (
        f"error: {truncated}: a damaged or truncated zip archive (no central directory); "
        "expected an OpenRocket .ork design (a zip archive holding rocket.ork, or its XML)"
    )
    damaged = tmp_path / "damaged.ork"
    flipped = bytearray(data)
    for i in range(200, 260):  # inside the deflated rocket.ork, the directory intact
        flipped[i] ^= 0x55
    damaged.write_bytes(bytes(flipped))
    line = _one_error_line(["ork", str(damaged)], tmp_path / "out2")  # was zlib.error
    assert line.startswith(f"error: {damaged}: the archive's rocket.ork is damaged ("), line


def test_a_motor_file_that_cannot_be_read_is_named(tmp_path: Path) -> None:
    motors = tmp_path / "motors"
    motors.mkdir()
    text = (MOTORS / "Estes_B4.eng").read_text().replace("\n0.105 9.304", "\n0.105 -9.304")
    (motors / "Estes_B4.eng").write_text(text)
    args = ["ork", str(SIMPLE), "--motors", str(motors), "--config", "B4"]
    line = _one_error_line(args, tmp_path / "out")
    # was only "(searched 0 .eng/.rse files ...)": the cause was lost
    assert (
        f"1 file(s) could not be read, first: {motors / 'Estes_B4.eng'}: line 14 "
        "thrust_n = -9.304: a thrust >= 0)"
    ) in line, line


def test_errors_of_an_imported_scenario_name_the_design(tmp_path: Path) -> None:
    """``sixdof aero design.ork`` loads the scenario it imports into a temporary
    directory; an error there names the design, not the file already deleted."""
    from sixdof.design.overview import _imported

    design, scenario = tmp_path / "d.ork", tmp_path / "gone" / "scenario.toml"

    def one() -> None:
        raise ScenarioError(scenario, "vehicle.mass.initial_kg", -1.0, "Input should be > 0")

    def several() -> None:
        raise ScenarioErrors(
            [ScenarioError(scenario, "a", 1, "x"), ScenarioError(None, "b", 2, "y")]
        )

    with pytest.raises(ScenarioError) as err:
        _imported(design, scenario, one)  # type: ignore[arg-type]
    assert str(err.value) == (
        f"{design}: (imported scenario) vehicle.mass.initial_kg = -1.0: Input should be > 0"
    )
    with pytest.raises(ScenarioErrors) as errs:
        _imported(design, scenario, several)  # type: ignore[arg-type]
    assert str(errs.value).splitlines() == [
        f"{design}: (imported scenario) a = 1: x",
        "<scenario>: b = 2: y",
    ]


@pytest.mark.parametrize("root", [0.0859, 0.03, 0.06, 0.07])
def test_fins_ending_at_the_base_fit(root: float) -> None:
    """The fin-root check reads the body radius inside the root: fins whose root ends at
    the base (stations summed to an ulp past it) read radius 0 there and were refused
    ("circumference 0 m"), e.g. the transonic-fin test's 57 mm bodies."""
    from sixdof.design.geometry import VehicleGeometry

    d = 0.057
    fin = {"count": 4, "root_chord_m": root, "tip_chord_m": 0.03, "span_m": 0.05}
    g = VehicleGeometry(
        nose={"shape": "tangent_ogive", "length_m": 3 * d, "diameter_m": d},
        body=[{"kind": "tube", "length_m": 12 * d, "diameter_m": d}],
        fins=[fin | {"root_le_station_m": root, "thickness_m": 0.004}],
    )
    assert g.fins[0].root_le_station_m == root
