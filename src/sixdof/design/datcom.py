"""Missile DATCOM ``for006.dat`` -> sixdof aerodynamic tables (issue 10 item 2).

Axes and signs (DATCOM body axes: CN up, CA aft, CY right, CM nose up, CLN nose right,
CLL right wing down; sixdof body axes x forward, y right, z down, README "Frames and sign
conventions"). With s = SREF / A, l = LREF / d, b = LATREF / d (A, d: sixdof's reference
area and diameter), every angle in rad and rate derivatives per rad of the normalised
rate (DATCOM: q LREF / 2V, r LATREF / 2V, p LATREF / 2V; sixdof: q d / 2V):

    cz0 = -s CN(0)                 cz_alpha(|a|) = -s (CN(a) - CN(0)) / a   (a > 0)
    cm0 =  s l CM(0)               cm_alpha(|a|) =  s l (CM(a) - CM(0)) / a
    cx0 = -s CA(0)                 cx_alpha2(|a|) = -s (CA(a) - CA(0)) / a^2
    cy_beta = s CYB    cn_beta = s b CLNB    cy0, cn0, cl0 = s CY, s b CLN, s b CLL
    cmq = s l^2 (CMQ + CMAD)       cnr = s b^2 CLNR + s l^2 CMAD    clp = s b^2 CLLP
    czq = -s l (CNQ + CNAD)        cyr = s b CYR + s l CNAD

At a = 0 the secant slopes are DATCOM's own derivatives CNA(0), CMA(0) (the limit), and
cx_alpha2 holds its first value. sixdof's model (seed 001 eq. 33: C_Z = C_Z0 + C_Za a
with C_Za looked up at |a|) then gives back CN, CM, CA at every tabulated (Mach, a) to
rounding, for a >= 0 and, for a symmetric configuration, a < 0. The moment reference
point is DATCOM's XCG, moved to sixdof's stations: ``reference_point_m`` = base station
- XCG, the base station from the echoed ``$AXIBOD`` card (largest X, else XO + LNOSE +
LCENTR + LAFT). Reasons and limits: docs/datcom.md.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sixdof.design.datcom_parse import Case, Condition, DatcomRun, Message, Table, read_for006
from sixdof.errors import ScenarioError

RAD_PER_DEG = math.pi / 180.0


@dataclass
class Mapping:
    """One line of the import report: sixdof coefficient <- DATCOM column(s)."""

    sixdof: str
    datcom: str
    formula: str
    factor: float


@dataclass
class DatcomImport:
    """Converted tables (``aero``: keys of ``AerodynamicsConfig``), the report's content
    and the DATCOM values used (``datcom``: per Mach x alpha, DATCOM units, per rad)."""

    aero: dict[str, Any]
    source: dict[str, Any]
    mappings: list[Mapping] = field(default_factory=list)
    gaps: list[str] = field(default_factory=list)
    messages: list[Message] = field(default_factory=list)
    datcom: dict[str, np.ndarray] = field(default_factory=dict)


def import_datcom(
    path: str | Path,
    reference_diameter_m: float | None = None,
    reference_area_m2: float | None = None,
    *,
    case: int | None = None,
    altitude_m: float | None = None,
    reference_point_m: float | None = None,
    yaw_alpha_dot: bool = True,
) -> DatcomImport:
    """Read ``path`` (a for006.dat) and convert one case to sixdof's coefficients.

    ``reference_diameter_m`` / ``reference_area_m2``: sixdof's d and A (default DATCOM's
    LREF and SREF, area pi d^2 / 4 when only d is given); ``case``: DATCOM case number
    (default the first with static aerodynamics); ``altitude_m``: keep the flight
    conditions at that altitude (needed when a Mach number repeats);
    ``reference_point_m``: override of the station (m from the base) of DATCOM's XCG;
    ``yaw_alpha_dot``: add CMAD to the yaw damping as its beta-dot counterpart
    (axisymmetric vehicle; DATCOM prints no beta-dot derivative)."""
    run = read_for006(path)
    chosen = _choose_case(run, case)
    if chosen.scale != 1.0:
        raise ScenarioError(
            run.path,
            f"case {chosen.number} SCALE",
            chosen.scale,
            "1 (a scaled-model run; rerun DATCOM at full scale for a flight table)",
        )
    _check_complete(run, chosen)
    conditions = _choose_conditions(run, chosen, altitude_m)
    static_config, damping_config = _configurations(chosen, conditions)
    refs = _references(run, chosen, conditions[0])
    d = reference_diameter_m if reference_diameter_m is not None else refs["lref_m"]
    area = reference_area_m2
    if area is None:
        area = refs["sref_m2"] if reference_diameter_m is None else math.pi * d * d / 4.0
    station = _reference_station(run, chosen, refs, reference_point_m)
    out = DatcomImport(aero={}, source={"file": str(run.path)})
    grid = _grid(run, chosen, conditions, static_config, damping_config, out)
    factors = {
        "s": refs["sref_m2"] / area,
        "l": refs["lref_m"] / d,
        "b": refs["latref_m"] / d,
    }
    _convert(grid, factors, yaw_alpha_dot, out)
    _check_finite(run, chosen, out, grid)
    roll = conditions[0].flight.get("roll_deg", 0.0)
    if roll != 0.0:
        out.gaps.append(f"the case is rolled by {roll:g} deg; sixdof's table has no roll angle")
    out.aero.update(
        {
            "reference_point_m": station["reference_point_m"],
            "mach": [float(m) for m in grid["mach"]],
            "alpha_deg": [float(a) for a in grid["alpha_deg"]],
            "beta_deg": [0.0],
        }
    )
    out.source |= {
        "revision": run.revision,
        "case": chosen.number,
        "caseid": chosen.caseid,
        "configuration": static_config,
        "damping_configuration": damping_config,
        "units": chosen.units,
        "altitude_m": [  # None where the page prints no altitude (REN given)
            c.flight["altitude"] * chosen.metres if "altitude" in c.flight else None
            for c in conditions
        ],
        "reference_diameter_m": d,
        "reference_area_m2": area,
        **refs,
        **station,
        "factors": factors,
    }
    _pairs_note(conditions, chosen, out)
    later = [c.first_line for c in run.cases if c.first_line > chosen.first_line]
    end = min(later, default=math.inf)
    own = [m for m in run.messages if m.kind == "input_error" or chosen.first_line <= m.line < end]
    out.messages = own + chosen.messages + [m for c in conditions for m in c.messages]
    return out


def _check_finite(run: DatcomRun, case: Case, out: DatcomImport, grid: dict[str, Any]) -> None:
    """A coefficient sixdof would fly must have a value at every (Mach, alpha >= 0)."""
    for mapping in out.mappings:
        values = np.asarray(out.aero["coefficients"][mapping.sixdof], dtype=float)
        if not np.isfinite(values).all():
            # name the first missing point: the label alone ("CN, CNA at alpha = 0") read
            # as if alpha = 0 were missing when an alpha = 8 field was
            first = np.argwhere(~np.isfinite(values))[0]
            where = f"mach = {grid['mach'][first[0]]:g}"
            if len(first) > 1:
                where += f", alpha = {grid['alpha_deg'][first[1]]:g} deg"
            raise ScenarioError(
                run.path,
                f"case {case.number} {mapping.datcom}",
                "NaN",
                f"a printed value at every Mach and alpha >= 0 for {mapping.sixdof}; "
                f"{int((~np.isfinite(values)).sum())} missing (blank or unreadable in the "
                f"print), the first at {where}",
            )


def _check_complete(run: DatcomRun, case: Case) -> None:
    """As many flight conditions and alphas as the $FLTCON card asked for (NMACH, NALPHA)."""
    fltcon = case.namelists.get("FLTCON", {})
    printed = [c for c in case.conditions if _static_configs(c)]
    for key, count in (
        ("NMACH", len(printed)),
        ("NALPHA", min((len(t.alpha) for c in printed for t in c.tables.values()), default=0)),
    ):
        asked = fltcon.get(key, [None])[0]
        if isinstance(asked, float) and count != int(asked):
            raise ScenarioError(
                run.path,
                f"case {case.number} {key}",
                int(asked),
                f"as many printed; the file has {count} (case {case.number} incomplete)",
            )


def _choose_case(run: DatcomRun, number: int | None) -> Case:
    if number is not None:
        chosen = run.case(number)
        if not any(_static_configs(c) for c in chosen.conditions):
            raise ScenarioError(
                run.path,
                "case",
                number,
                "has no STATIC AERODYNAMICS table (a trim-only case?); expected a case with "
                f"static aerodynamics, one of {[c.number for c in run.cases if _has_static(c)]}",
            )
        return chosen
    for candidate in run.cases:
        if _has_static(candidate):
            return candidate
    raise ScenarioError(run.path, None, None, "no case has a STATIC AERODYNAMICS table")


def _has_static(case: Case) -> bool:
    return any(_static_configs(c) for c in case.conditions)


def _static_configs(condition: Condition) -> list[str]:
    return [k[0] for k in condition.tables if k[1] == "static"]


def _fin_sets(configuration: str) -> int:
    """Number of fin sets a configuration title names (the most complete is chosen)."""
    many = re.search(r"(\d+) FIN SETS?", configuration)
    if many:
        return int(many.group(1))
    if "SET" in configuration:
        return len(re.findall(r"\d+", configuration.split("SET", 1)[1]))
    return 0


def _choose_conditions(run: DatcomRun, case: Case, altitude_m: float | None) -> list[Condition]:
    conditions = [c for c in case.conditions if _static_configs(c)]
    if altitude_m is not None:
        found = sorted({c.flight.get("altitude", math.nan) * case.metres for c in conditions})
        conditions = [
            c
            for c in conditions
            if abs(c.flight.get("altitude", math.nan) * case.metres - altitude_m)
            <= 0.05 * case.metres
        ]
        if not conditions:
            raise ScenarioError(
                run.path,
                "altitude_m",
                altitude_m,
                f"no flight condition there; case {case.number} has {found} m",
            )
    for condition in conditions:
        sideslip = condition.flight.get("sideslip_deg", 0.0)
        if sideslip != 0.0:
            raise ScenarioError(
                run.path,
                f"line {condition.line} SIDESLIP",
                sideslip,
                "0 deg (sixdof takes the lateral terms from CYB, CLNB at zero sideslip)",
            )
    machs = [c.flight["mach"] for c in conditions]
    repeated = sorted({m for m in machs if machs.count(m) > 1})
    if repeated:
        alts = sorted({c.flight.get("altitude", math.nan) * case.metres for c in conditions})
        raise ScenarioError(
            run.path,
            "altitude_m",
            altitude_m,
            f"Mach {repeated} appear at several altitudes {alts} m in case {case.number}; "
            "give altitude_m to choose one",
        )
    return sorted(conditions, key=lambda c: c.flight["mach"])


def _pairs_note(conditions: list[Condition], case: Case, out: DatcomImport) -> None:
    """Mach-altitude pairs at different altitudes become a table in Mach alone: say so,
    with the altitudes and the Reynolds numbers per unit length they had."""
    altitudes = [c.flight["altitude"] * case.metres for c in conditions if "altitude" in c.flight]
    if len(set(altitudes)) < 2:
        return
    reynolds = [c.flight.get("reynolds", math.nan) for c in conditions]
    out.gaps.append(
        f"flight conditions pair Mach with altitudes from {min(altitudes):g} to "
        f"{max(altitudes):g} m; taken as a table in Mach only (Reynolds number per unit "
        f"length {np.nanmin(reynolds):.4g} to {np.nanmax(reynolds):.4g})"
    )


def _configurations(case: Case, conditions: list[Condition]) -> tuple[str, str | None]:
    static = max(_static_configs(conditions[0]), key=_fin_sets)
    rank = _fin_sets(static)
    damping = [k[0] for k in conditions[0].tables if k[1] == "pitch_damping"]
    same = [c for c in damping if _fin_sets(c) == rank]
    return static, (same[0] if same else None)


def _references(run: DatcomRun, case: Case, condition: Condition) -> dict[str, Any]:
    """SREF, LREF, LATREF, XCG from the echoed $REFQ card, else the page header (where
    DATCOM prints its defaults, with 3 and 2 decimals); in metres."""
    refq = case.namelists.get("REFQ", {})
    header = {"sref": "SREF", "lref": "LREF", "latref": "LATREF", "xcg": "XCG"}
    refs: dict[str, Any] = {}
    unit = case.metres
    for key, card in header.items():
        value = refq.get(card, [None])[0]
        source = "$REFQ card"
        if not isinstance(value, float) or not math.isfinite(value):
            value, source = condition.flight.get(key, math.nan), "page header"
        if key == "latref" and source == "page header" and "LREF" in refq and "LATREF" not in refq:
            value, source = refq["LREF"][0], "LREF ($REFQ card; DATCOM's LATREF default)"
        if not isinstance(value, float) or not math.isfinite(value):
            raise ScenarioError(
                run.path,
                f"case {case.number}",
                card,
                "a reference value in $REFQ or the page header",
            )
        scale = unit * unit if key == "sref" else unit
        name = "sref_m2" if key == "sref" else f"{key}_m"
        refs[name] = value * scale
        refs[f"{key}_datcom"] = value
        refs[f"{key}_from"] = source
    return refs


def _reference_station(
    run: DatcomRun, case: Case, refs: dict[str, Any], given: float | None
) -> dict[str, Any]:
    """Station of XCG measured from the base (m): base X - XCG (both from the X origin)."""
    body = case.namelists.get("AXIBOD", {})
    xs = [x for x in body.get("X", []) if isinstance(x, float) and math.isfinite(x)]
    if xs:
        base, how = max(xs), "largest X of $AXIBOD"
    else:
        parts = [body.get(k, [0.0])[0] for k in ("XO", "LNOSE", "LCENTR", "LAFT")]
        numbers = [p if isinstance(p, float) else 0.0 for p in parts]
        base, how = sum(numbers), "XO + LNOSE + LCENTR + LAFT of $AXIBOD"
        if "LNOSE" not in body:
            base, how = math.nan, "no $AXIBOD body length"
    base_m = base * case.metres
    if given is not None:
        return {
            "base_station_m": base_m,
            "reference_point_m": given,
            "reference_point_from": "given",
        }
    if not math.isfinite(base_m):
        raise ScenarioError(
            run.path,
            f"case {case.number}",
            "AXIBOD",
            "no body length in the echoed $AXIBOD card; give reference_point_m (the station of "
            f"XCG = {refs['xcg_m']} m, measured from the base)",
        )
    return {
        "base_station_m": base_m,
        "reference_point_m": base_m - refs["xcg_m"],
        "reference_point_from": f"base ({how}) - XCG",
    }


#: DATCOM columns read, by table kind.
_COLUMNS = {
    "static": ("CN", "CM", "CA", "CY", "CLN", "CLL"),
    "derivatives": ("CNA", "CMA", "CYB", "CLNB", "CLLB"),
    "pitch_damping": ("CNQ", "CMQ", "CAQ", "CNAD", "CMAD"),
    "yaw_roll_damping": ("CYR", "CLNR", "CLLR", "CYP", "CLNP", "CLLP"),
}


def _grid(
    run: DatcomRun,
    case: Case,
    conditions: list[Condition],
    static: str,
    damping: str | None,
    out: DatcomImport,
) -> dict[str, np.ndarray]:
    """DATCOM columns over (Mach, alpha >= 0), derivatives per rad."""
    first = conditions[0].tables[(static, "static")]
    alpha = first.alpha
    keep = alpha >= 0.0
    if not np.any(alpha == 0.0):
        raise ScenarioError(
            run.path,
            f"case {case.number} ALPHA",
            [float(a) for a in alpha],
            "a row at alpha = 0 (sixdof's tables start at |alpha| = 0, its slopes and cx0 need it)",
        )
    grid: dict[str, np.ndarray] = {
        "mach": np.array([c.flight["mach"] for c in conditions]),
        "alpha_deg": alpha[keep],
    }
    for kind, names in _COLUMNS.items():
        config = static if kind in ("static", "derivatives") else damping
        tables = [c.tables.get((config, kind)) if config else None for c in conditions]
        if any(t is None for t in tables):
            out.gaps.append(
                f"{kind.replace('_', ' ')} ({', '.join(names)}): not printed for this case"
            )
            continue
        for name in names:
            rows = []
            for condition, table in zip(conditions, tables, strict=True):
                assert table is not None
                rows.append(_column(run, case, condition, table, name, alpha))
            grid[name] = np.array(rows)[:, keep]
            if name in ("CN", "CM", "CA", "CY", "CLN", "CLL"):
                _symmetry(grid, name, np.array(rows), alpha, out)
    out.datcom = grid
    return grid


def _column(
    run: DatcomRun, case: Case, condition: Condition, table: Table, name: str, alpha: np.ndarray
) -> np.ndarray:
    if not np.array_equal(table.alpha, alpha):
        raise ScenarioError(
            run.path,
            f"line {table.lines[0]}",
            [float(a) for a in table.alpha],
            f"the alphas of case {case.number}'s first table {[float(a) for a in alpha]}",
        )
    values = table.values[name]
    if table.per_radian is False:
        values = values / RAD_PER_DEG
    return values


def _symmetry(
    grid: dict[str, np.ndarray], name: str, rows: np.ndarray, alpha: np.ndarray, out: DatcomImport
) -> None:
    """sixdof looks tables up at |alpha|: report how far DATCOM's alpha < 0 rows are from
    the mirror of the alpha > 0 rows (odd CN, CM, CY, CLN, CLL; even CA)."""
    negative = [(i, np.flatnonzero(alpha == -a)) for i, a in enumerate(alpha) if a < 0]
    pairs = [(i, j[0]) for i, j in negative if len(j)]
    if not pairs:
        return
    sign = 1.0 if name == "CA" else -1.0
    zero = np.flatnonzero(alpha == 0.0)[0]
    worst = 0.0
    for i, j in pairs:
        mirror = rows[:, zero] + sign * (rows[:, j] - rows[:, zero])
        worst = max(worst, float(np.nanmax(np.abs(rows[:, i] - mirror))))
    unmatched = len(negative) - len(pairs)
    note = f"; {unmatched} negative alphas without a positive mirror" if unmatched else ""
    out.gaps.append(
        f"{name}: alpha < 0 rows dropped (sixdof mirrors |alpha|); their largest difference "
        f"from the mirrored alpha > 0 value is {worst:.4g}{note}"
    )


def _convert(
    grid: dict[str, np.ndarray], f: dict[str, float], yaw_alpha_dot: bool, out: DatcomImport
) -> None:
    a = grid["alpha_deg"] * RAD_PER_DEG
    positive = a > 0.0
    s, l, b = f["s"], f["l"], f["b"]
    coefficients: dict[str, Any] = {}

    def put(name: str, value: np.ndarray, datcom: str, formula: str, factor: float) -> None:
        coefficients[name] = value.tolist()
        out.mappings.append(Mapping(name, datcom, formula, factor))

    def secant(column: str, derivative: str) -> np.ndarray:
        values = grid[column]
        slope = np.empty_like(values)
        slope[:, positive] = (values[:, positive] - values[:, :1]) / a[positive]
        if derivative in grid:  # the limit at alpha = 0: DATCOM's own derivative
            slope[:, ~positive] = grid[derivative][:, ~positive]
        elif positive.any():
            slope[:, ~positive] = slope[:, positive][:, :1]
        else:
            raise ScenarioError(
                out.source.get("file"), column, "alpha = 0 only", f"{derivative} or a second alpha"
            )
        return slope

    for name, column, derivative, factor, sign in (
        ("cz", "CN", "CNA", s, -1.0),
        ("cm", "CM", "CMA", s * l, 1.0),
    ):
        if column not in grid:
            continue
        put(
            f"{name}_alpha",
            sign * factor * secant(column, derivative),
            f"{column}, {derivative} at alpha = 0",
            f"{sign:+.0f} x SREF/A{' x LREF/d' if name == 'cm' else ''} x "
            f"({column}(a) - {column}(0)) / a",
            sign * factor,
        )
        if np.any(grid[column][:, 0] != 0.0):
            put(
                f"{name}0",
                sign * factor * grid[column][:, 0],
                f"{column} at alpha = 0",
                f"{sign:+.0f} x SREF/A{' x LREF/d' if name == 'cm' else ''} x {column}(0)",
                sign * factor,
            )
    if "CA" in grid:
        put("cx0", -s * grid["CA"][:, 0], "CA at alpha = 0", "-SREF/A x CA(0)", -s)
        if positive.any():
            curvature = np.empty_like(grid["CA"])
            curvature[:, positive] = (grid["CA"][:, positive] - grid["CA"][:, :1]) / a[
                positive
            ] ** 2
            curvature[:, ~positive] = curvature[:, positive][:, :1]
            put("cx_alpha2", -s * curvature, "CA", "-SREF/A x (CA(a) - CA(0)) / a^2", -s)
    for name, column, factor, formula in (
        ("cy_beta", "CYB", s, "SREF/A x CYB"),
        ("cn_beta", "CLNB", s * b, "SREF/A x LATREF/d x CLNB"),
        ("cy0", "CY", s, "SREF/A x CY"),
        ("cn0", "CLN", s * b, "SREF/A x LATREF/d x CLN"),
        ("cl0", "CLL", s * b, "SREF/A x LATREF/d x CLL"),
        ("clp", "CLLP", s * b * b, "SREF/A x (LATREF/d)^2 x CLLP"),
    ):
        if column in grid and not (name.endswith("0") and np.all(grid[column] == 0.0)):
            put(name, factor * grid[column], column, formula, factor)
    _damping(grid, s, l, b, yaw_alpha_dot, put, out)
    _gaps(grid, out)
    out.aero["coefficients"] = coefficients


def _damping(
    grid: dict[str, np.ndarray],
    s: float,
    l: float,  # noqa: E741 - LREF / d, as in the module docstring
    b: float,
    yaw_alpha_dot: bool,
    put: Callable[[str, np.ndarray, str, str, float], None],
    out: DatcomImport,
) -> None:
    """cmq = CMQ + CMAD (the pitch-damping sum; sixdof has no alpha-dot term), cnr = CLNR
    (+ CMAD as the beta-dot counterpart, Cn_betadot = -Cm_alphadot for an axisymmetric
    body, with beta-dot = -r at a fixed flight path)."""
    if "CMQ" in grid:
        cmad = np.nan_to_num(grid.get("CMAD", 0.0 * grid["CMQ"]))
        put(
            "cmq",
            s * l * l * (grid["CMQ"] + cmad),
            "CMQ + CMAD",
            "SREF/A x (LREF/d)^2 x (CMQ + CMAD)",
            s * l * l,
        )
        out.gaps.append(
            "CMQ and CMAD are summed into cmq (sixdof has no alpha-dot term); split "
            f"at the first Mach, alpha = 0: CMQ = {grid['CMQ'][0, 0]:.6g}, "
            f"CMAD = {cmad[0, 0]:.6g} per rad"
        )
    if "CLNR" in grid:
        cnr = s * b * b * grid["CLNR"]
        formula = "SREF/A x (LATREF/d)^2 x CLNR"
        if yaw_alpha_dot and "CMAD" in grid:
            cnr = cnr + s * l * l * np.nan_to_num(grid["CMAD"])
            formula += " + SREF/A x (LREF/d)^2 x CMAD (beta-dot counterpart, axisymmetric)"
        put(
            "cnr",
            cnr,
            "CLNR" + (" + CMAD" if yaw_alpha_dot and "CMAD" in grid else ""),
            formula,
            s * b * b,
        )
    _rate_forces(grid, s, l, b, yaw_alpha_dot, put)


def _rate_forces(
    grid: dict[str, np.ndarray],
    s: float,
    l: float,  # noqa: E741 - LREF / d, as in the module docstring
    b: float,
    yaw_alpha_dot: bool,
    put: Callable[[str, np.ndarray, str, str, float], None],
) -> None:
    """czq = -(CNQ + CNAD) (CN is up, -z; the alpha-dot part summed as in cmq), cyr = CYR
    (+ CNAD as the beta-dot counterpart, CY_betadot = -CN_alphadot with beta-dot = -r),
    the force due to pitch and yaw rate; rates per q LREF/2V and r LATREF/2V."""
    with_ad = "CNAD" in grid
    cnad = np.nan_to_num(grid["CNAD"]) if with_ad else 0.0
    if "CNQ" in grid:
        put(
            "czq",
            -s * l * (grid["CNQ"] + cnad),
            "CNQ + CNAD" if with_ad else "CNQ",
            "-SREF/A x LREF/d x " + ("(CNQ + CNAD)" if with_ad else "CNQ"),
            -s * l,
        )
    if "CYR" in grid:
        add_ad = yaw_alpha_dot and with_ad
        put(
            "cyr",
            s * b * grid["CYR"] + (s * l * cnad if add_ad else 0.0),
            "CYR" + (" + CNAD" if add_ad else ""),
            "SREF/A x LATREF/d x CYR"
            + (" + SREF/A x LREF/d x CNAD (beta-dot counterpart, axisymmetric)" if add_ad else ""),
            s * b,
        )


#: DATCOM columns sixdof's model has no term for, with what they are.
_UNUSED = {
    "CAQ": "axial force due to pitch rate",
    "CLLR": "rolling moment due to yaw rate",
    "CYP": "side force due to roll rate",
    "CLNP": "yawing moment due to roll rate",
    "CLLB": "rolling moment due to sideslip",
}


def _gaps(grid: dict[str, np.ndarray], out: DatcomImport) -> None:
    for name, what in _UNUSED.items():
        if name in grid:
            largest = (
                float(np.nanmax(np.abs(grid[name]))) if np.isfinite(grid[name]).any() else math.nan
            )
            out.gaps.append(
                f"{name} ({what}): no sixdof term; largest |value| {largest:.4g} (per rad)"
            )
    for name, values in grid.items():
        if name not in ("mach", "alpha_deg") and np.isnan(values).any():
            count = int(np.isnan(values).sum())
            out.gaps.append(f"{name}: {count} value(s) not computed or unreadable (NaN)")
    out.gaps.append(
        f"Mach outside [{grid['mach'][0]:g}, {grid['mach'][-1]:g}] and |alpha| above "
        f"{grid['alpha_deg'][-1]:g} deg: sixdof holds the end values (slopes, not coefficients)"
    )
    out.gaps.append(
        "CA is DATCOM's power-off axial force (full base drag) in cx0; no power-on split"
    )
