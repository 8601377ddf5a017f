"""``sixdof aero DESIGN``: the aerodynamic table of a design, its static margin against
Mach number and along the flight, so a user checks the aerodynamics before flying
(docs/aerodynamics.md §7).

A design is a scenario (``[vehicle.geometry]``, a DATCOM ``datcom`` key or coefficient
tables), a Missile DATCOM ``for006.dat`` or an OpenRocket ``.ork``. The static margin
(calibres, positive = stable) comes from the table itself, so it holds for every source:
with ``cm_alpha`` about the reference station s_ref (from the base, toward the nose) and
``cz_alpha = -C_Nalpha``, ``(x_cp - x_ref)/d = cm_alpha/cz_alpha`` and about a CG at
station s_cg ``margin = cm_alpha/cz_alpha + (s_cg - s_ref)/d`` (alpha -> 0).
Along the flight the CG moves with the delivered-impulse fraction as in the engine
(``core.mass``: linear between ignition and burnout, seed 001 eq. 43-46).
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from sixdof.errors import ScenarioError

if TYPE_CHECKING:
    from sixdof.config.models import Scenario


@dataclass
class DesignTable:
    """The table of a design: ``aero`` the ``[vehicle.aerodynamics]`` dict (reference
    point, grids, coefficients), ``diameter_m`` its reference diameter; ``cg_m`` the
    stations (from the base) of the CG at ignition and burnout (one value without a
    motor; empty when unknown); ``scenario`` a flyable scenario when the design has a
    motor; ``notes`` what could not be done and why."""

    source: Path
    kind: str
    aero: dict[str, Any]
    diameter_m: float
    cg_m: tuple[float, ...] = ()
    scenario: Scenario | None = None
    notes: list[str] = field(default_factory=list)


def load_design(path: Path, motors: Path | None = None, config: str | None = None) -> DesignTable:
    """Read DESIGN by its kind: ``.toml`` a scenario, ``.ork`` an OpenRocket design
    (``motors``: the directory of its motor files, ``config`` its motor configuration as
    for ``sixdof ork``), anything else a Missile DATCOM
    output. Bad input raises one-line ScenarioError(s)."""
    if not path.is_file():
        raise ScenarioError(path, None, None, "no such file; expected a scenario .toml, "
                            "a Missile DATCOM for006.dat or an OpenRocket .ork")  # fmt: skip
    suffix = path.suffix.lower()
    if suffix == ".toml":
        return _from_scenario(path)
    if suffix == ".ork":
        return _from_ork(path, motors, config)
    return _from_datcom(path)


def _from_scenario(path: Path, kind: str = "scenario") -> DesignTable:
    from sixdof.config.load import load_scenario

    sc = load_scenario(path)
    v = sc.vehicle
    aero = v.aerodynamics.model_dump()
    if aero["reference_point_m"] is None:  # the engine's default (lower.py)
        aero["reference_point_m"] = v.mass.cg_initial_m
    burnout = v.mass.cg_burnout_m if v.mass.cg_burnout_m is not None else v.mass.cg_initial_m
    table = DesignTable(path, kind, aero, v.reference_diameter_m, (v.mass.cg_initial_m, burnout))
    if v.motor is None:
        table.cg_m = (v.mass.cg_initial_m,)
        table.notes.append("the design has no motor: no static margin along the flight")
    else:
        table.scenario = sc
    return table


def _from_ork(path: Path, motors: Path | None, config: str | None) -> DesignTable:
    from sixdof.config.load import read_toml
    from sixdof.design.openrocket_flight import import_design
    from sixdof.design.predict import lower_geometry

    with tempfile.TemporaryDirectory() as tmp:
        _, notes = import_design(path, motors, Path(tmp), config)
        scenario = Path(tmp) / "scenario.toml"
        if scenario.is_file():
            table = _imported(path, scenario, lambda: _from_scenario(scenario, "ork"))
            table.source = path
            table.notes[:0] = notes
            return table
        stack = read_toml(Path(tmp) / "stack_0.toml")
    dry = stack["airframe_dry_mass"]
    raw = {"vehicle": {"geometry": stack["geometry"], "mass": {"cg_initial_m": dry["cg_m"]}}}
    lower_geometry(raw, path)
    aero = raw["vehicle"]["aerodynamics"]
    from sixdof.design.geometry import validate_geometry

    d = validate_geometry(stack["geometry"], str(path)).max_diameter_m
    notes.append("no motor (give --motors DIR): the static margin is about the dry CG only")
    return DesignTable(path, "ork", aero, d, (float(dry["cg_m"]),), None, notes)


def _imported(design: Path, scenario: Path, read: Callable[[], DesignTable]) -> DesignTable:
    """``read()`` of the scenario imported from ``design`` into a temporary directory, its
    errors naming the design (the temporary file is gone when the user reads them)."""
    from sixdof.errors import ScenarioErrors

    def named(e: ScenarioError) -> ScenarioError:
        if e.file != str(scenario):
            return e
        key = f"(imported scenario) {e.key}" if e.key else "(imported scenario)"
        return ScenarioError(design, key, e.value, e.expected)

    try:
        return read()
    except ScenarioErrors as exc:
        raise ScenarioErrors([named(e) for e in exc.errors]) from None
    except ScenarioError as exc:
        raise named(exc) from None


def _from_datcom(path: Path) -> DesignTable:
    from sixdof.design.datcom import import_datcom

    imported = import_datcom(path, None)
    d = float(imported.source["reference_diameter_m"])
    ref = float(imported.aero["reference_point_m"])
    notes = ["a DATCOM output has no motor or mass: the static margin is about XCG only"]
    return DesignTable(path, "datcom", dict(imported.aero), d, (ref,), None, notes)


def coefficient_cube(aero: dict[str, Any], name: str) -> np.ndarray:
    """Coefficient ``name`` broadcast to [mach][alpha][beta] (as ``lower.aero_table``)."""
    shape = (len(aero["mach"]), len(aero.get("alpha_deg", [0.0])), len(aero.get("beta_deg", [0.0])))
    value = np.asarray(aero["coefficients"].get(name, 0.0), dtype=float)
    return np.broadcast_to(value.reshape(value.shape + (1,) * (3 - value.ndim)), shape)


def margin_about_reference(aero: dict[str, Any]) -> np.ndarray:
    """(x_cp - x_ref)/d per Mach at alpha = beta = 0: cm_alpha/cz_alpha (NaN where the
    table has no normal-force slope)."""
    cz = coefficient_cube(aero, "cz_alpha")[:, 0, 0]
    cm = coefficient_cube(aero, "cm_alpha")[:, 0, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.abs(cz) > 1e-12, cm / np.where(cz == 0.0, 1.0, cz), np.nan)


def margin_vs_mach(table: DesignTable) -> dict[str, list[float]]:
    """Columns ``mach``, ``x_cp_station_m`` and one margin column per known CG
    (``margin_ignition_cal``, ``margin_burnout_cal``, or ``margin_cal``)."""
    aero, d = table.aero, table.diameter_m
    rel = margin_about_reference(aero)
    ref = float(aero["reference_point_m"])
    cols: dict[str, list[float]] = {
        "mach": [float(m) for m in aero["mach"]],
        "x_cp_station_m": [float(v) for v in ref - rel * d],
    }
    names = (
        ("margin_ignition_cal", "margin_burnout_cal") if len(table.cg_m) == 2 else ("margin_cal",)
    )
    for name, cg in zip(names, table.cg_m, strict=False):
        cols[name] = [float(v) for v in rel + (cg - ref) / d]
    return cols


def margin_vs_time(table: DesignTable) -> dict[str, list[float]] | None:
    """Fly the scenario to apogee: columns ``time_s``, ``mach``, ``cg_station_m``,
    ``margin_cal`` (the Mach and the CG of the flight at each output time); None
    without a motor."""
    from sixdof.simulate import fly

    sc = table.scenario
    if sc is None:
        return None
    frame = fly(sc, source=table.source).to_dataframe()
    top = int(np.nanargmax(frame["altitude_m"].to_numpy())) + 1
    frame = frame.iloc[:top]
    m = sc.vehicle.mass
    cg0, cg1 = table.cg_m
    frac = (
        (m.initial_kg - frame["mass_kg"].to_numpy()) / m.propellant_kg if m.propellant_kg else 0.0
    )
    cg = cg0 + np.clip(frac, 0.0, 1.0) * (cg1 - cg0)
    aero, d = table.aero, table.diameter_m
    mach = frame["mach"].to_numpy()
    rel = np.interp(mach, aero["mach"], margin_about_reference(aero))
    margin = rel + (cg - float(aero["reference_point_m"])) / d
    return {
        "time_s": frame["time_s"].tolist(),
        "mach": mach.tolist(),
        "cg_station_m": np.broadcast_to(cg, mach.shape).tolist(),
        "margin_cal": margin.tolist(),
    }


def table_toml(table: DesignTable) -> str:
    """``[vehicle.aerodynamics]`` of the design as TOML (what a scenario pastes or
    includes), with a header naming its source and reference diameter."""
    import tomli_w

    def plain(obj: Any) -> Any:
        if isinstance(obj, dict):
            return {k: plain(v) for k, v in obj.items() if v is not None}
        if isinstance(obj, (list, tuple, np.ndarray)):
            return [plain(v) for v in obj]
        if isinstance(obj, (float, np.floating)) and not math.isfinite(float(obj)):
            raise ValueError(f"non-finite value {obj}")
        return float(obj) if isinstance(obj, (float, np.floating)) else obj

    head = (
        f"# aerodynamic table of {table.source.name} ({table.kind}), written by `sixdof aero`\n"
        f"# reference diameter {table.diameter_m:.6g} m; moments about reference_point_m "
        "(station from the base)\n"
    )
    return head + tomli_w.dumps({"vehicle": {"aerodynamics": plain(table.aero)}})


def csv_text(columns: dict[str, list[float]]) -> str:
    """Columns as CSV text (header, one row per value, 10 significant digits)."""
    names = list(columns)
    rows = zip(*(columns[n] for n in names), strict=True)
    return "\n".join([",".join(names), *(",".join(f"{v:.10g}" for v in r) for r in rows)]) + "\n"
