"""Dry mass, CG and inertia of a rocket described by components (``[vehicle.geometry]``)
with wall materials and point masses: ``[vehicle.mass.structure]`` (issue 10 item 4).

Each part of the outer geometry becomes a mass item by OpenRocket's definitions
(``design.openrocket_mass``, the same code the ``.ork`` import uses): the nose and the
transitions as shells of revolution of wall ``wall_m`` normal to the surface, the tubes as
hollow cylinders, the fins as flat plates of their planform and thickness; the user's
``[[vehicle.mass.structure.items]]`` (avionics, recovery, the motor case when no BATES
motor holds it) are point masses with optional own inertias. Overrides as OpenRocket's:
``mass_kg`` scales every item to that total (CG unchanged), ``cg_m`` moves the CG there
(inertia about the CG unchanged). The result fills the ``dry_kg``, ``cg_dry_m``,
``inertia_dry_kg_m2`` keys of ``[vehicle.mass]`` (stations from the base).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import Field, model_validator

from sixdof.config.models import FiniteFloat, NonNegativeFloat, PositiveFloat, StrictModel
from sixdof.design.geometry import BodyTube, VehicleGeometry
from sixdof.design.openrocket_mass import MassItem, combine, fins, shell, tube
from sixdof.errors import ScenarioError


class PointMass(StrictModel):
    """A mass at ``station_m`` (from the base) with inertias about its own CG."""

    name: str = "item"
    mass_kg: NonNegativeFloat
    station_m: FiniteFloat
    ixx_kg_m2: NonNegativeFloat = 0.0
    iyy_kg_m2: NonNegativeFloat = 0.0

    @model_validator(mode="after")
    def _sizes(self) -> PointMass:
        from sixdof.config import preflight as pf

        bounds = {"mass_kg": pf.MASS_BOUND, "station_m": pf.STATION_BOUND}
        pf.check_sizes(
            self, {**bounds, "ixx_kg_m2": pf.INERTIA_BOUND, "iyy_kg_m2": pf.INERTIA_BOUND}
        )
        return self


class StructureConfig(StrictModel):
    """Materials of the outer geometry, point masses and overrides (see module doc)."""

    body_density_kg_m3: PositiveFloat
    wall_m: PositiveFloat
    nose_density_kg_m3: PositiveFloat | None = None
    nose_wall_m: PositiveFloat | None = None
    fin_density_kg_m3: PositiveFloat | None = None
    items: Annotated[list[PointMass], Field(max_length=200)] = Field(default_factory=list)
    mass_kg: PositiveFloat | None = None
    cg_m: FiniteFloat | None = None

    @model_validator(mode="after")
    def _sizes(self) -> StructureConfig:
        """Within what a rocket has (``config.preflight``): the parts are weighed before
        the scenario's own check, and a density of 1e308 gave NaN masses (four lines
        naming derived keys instead of the one given)."""
        from sixdof.config import preflight as pf

        wall = (0.5 * pf.MAX_DIAMETER_M, "m (a 15 m body; Saturn V is 10.1 m)")
        pf.check_sizes(
            self,
            {
                "body_density_kg_m3": pf.DENSITY_BOUND,
                "nose_density_kg_m3": pf.DENSITY_BOUND,
                "fin_density_kg_m3": pf.DENSITY_BOUND,
                "wall_m": wall,
                "nose_wall_m": wall,
                "mass_kg": pf.MASS_BOUND,
                "cg_m": pf.STATION_BOUND,
            },
        )
        return self


def _fin_outline(fin: Any, n: int = 33) -> list[tuple[float, float]]:
    """Planform polygon [x aft of the root LE, y out from the root]: LE then TE."""
    eta = np.linspace(0.0, 1.0, n)
    x_le, chord = fin.chord_at(eta)
    y = eta * fin.span_m
    le = list(zip(x_le.tolist(), y.tolist(), strict=True))
    te = list(zip((x_le + chord).tolist(), y.tolist(), strict=True))[::-1]
    return le + te


def structure_items(g: VehicleGeometry, s: StructureConfig) -> list[MassItem]:
    """Mass items of the geometry's parts (positions aft of the nose tip)."""
    length = g.total_length_m
    xn, rn = g.nose.profile(0.5 * g.nose_diameter_m)
    items = [
        shell(
            "nose",
            "nose",
            s.nose_density_kg_m3 or s.body_density_kg_m3,
            xn,
            rn,
            s.nose_wall_m or s.wall_m,
            False,
            0.0,
        )
    ]
    for k, (part, (x0, x1, d0, d1)) in enumerate(zip(g.body, g.sections(), strict=True)):
        if isinstance(part, BodyTube):
            r = 0.5 * d0
            items.append(
                tube(f"body {k}", "tube", s.body_density_kg_m3, r, r - s.wall_m, x1 - x0, x0)
            )
        else:
            xs, rs = np.array([0.0, x1 - x0]), 0.5 * np.array([d0, d1])
            items.append(
                shell(f"body {k}", "transition", s.body_density_kg_m3, xs, rs, s.wall_m, False, x0)
            )
    for k, fin in enumerate(g.fins):
        x_le = length - fin.root_le_station_m
        radius = float(g.radius_at(x_le + 1e-9)[0])
        density = s.fin_density_kg_m3 or s.body_density_kg_m3
        items.append(
            fins(f"fins {k}", density, fin.count, fin.thickness_m, _fin_outline(fin), x_le, radius)
        )
    for p in s.items:
        items.append(
            MassItem(p.name, "item", p.mass_kg, length - p.station_m, p.ixx_kg_m2, p.iyy_kg_m2)
        )
    return items


def dry_properties(g: VehicleGeometry, s: StructureConfig) -> tuple[float, float, dict[str, float]]:
    """(mass kg, CG station from the base m, inertia keys about the CG) with overrides."""
    items = structure_items(g, s)
    total = combine(items)
    if s.mass_kg is not None:
        total = combine([i.scaled(s.mass_kg / total.mass_kg) for i in items])
    cg = g.total_length_m - total.x_m
    if s.cg_m is not None:
        cg = s.cg_m
    return total.mass_kg, cg, {"xx": total.ixx, "yy": total.iyy, "zz": total.iyy}


def lower_structure(raw: dict[str, Any], path: str | Path | None) -> None:
    """Scenario inline step, before the geometry is lowered to aerodynamics: a
    ``[vehicle.mass.structure]`` table with a ``[vehicle.geometry]`` becomes the
    ``dry_kg``/``cg_dry_m``/``inertia_dry_kg_m2`` keys (in place)."""
    from sixdof.design.geometry import validate_geometry

    vehicle = raw["vehicle"]
    mass = vehicle.get("mass")
    if not isinstance(mass, dict) or "structure" not in mass:
        return
    where = "vehicle.mass.structure"
    if "geometry" not in vehicle:
        raise ScenarioError(
            path, where, "{...}", "needs a [vehicle.geometry] to take the parts from"
        )
    given = sorted(k for k in ("dry_kg", "cg_dry_m", "inertia_dry_kg_m2") if k in mass)
    if given:
        raise ScenarioError(
            path,
            f"vehicle.mass.{given[0]}",
            mass[given[0]],
            f"is computed from [{where}]; leave it out",
        )
    structure = _validated(mass.pop("structure"), path, where)
    g = validate_geometry(vehicle["geometry"], str(path) if path is not None else None)
    dry_kg, cg, inertia = dry_properties(g, structure)
    if dry_kg <= 0.0:
        raise ScenarioError(
            path, where, "{...}", "the parts weigh nothing; give densities and walls"
        )
    mass.update(dry_kg=dry_kg, cg_dry_m=cg, inertia_dry_kg_m2=inertia)


def _validated(table: Any, path: str | Path | None, where: str) -> StructureConfig:
    """StructureConfig; errors read ``FILE: vehicle.mass.structure.KEY = VALUE: ...``."""
    from sixdof.config.load import validate_model
    from sixdof.errors import ScenarioErrors

    if not isinstance(table, dict):
        raise ScenarioError(path, where, table, "expected a table")
    try:
        return validate_model(StructureConfig, table, path)
    except ScenarioErrors as exc:
        errors = [
            ScenarioError(path, f"{where}.{e.key}" if e.key else where, e.value, e.expected)
            for e in exc.errors
        ]
        raise ScenarioErrors(errors) from None
