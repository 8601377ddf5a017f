"""Typed, immutable scenario models (SI units; degrees only where a key says ``_deg``).

A scenario file is TOML with the tables ``[earth]``, ``[atmosphere]``, ``[wind]``,
``[launch]``, ``[vehicle]`` (with ``[vehicle.mass]``, ``[vehicle.aerodynamics]`` and
optionally ``[vehicle.motor]``) and ``[simulation]``. The reference is ``docs/scenario.md``.

Vehicle stations (``*_m`` positions along the body axis) are measured from the rocket's
base, positive towards the nose, as in seed 001 §2.1.6 and §2.1.10 (r_wC, r_we).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from functools import lru_cache
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    ValidatorFunctionWrapHandler,
    WrapValidator,
    field_validator,
    model_validator,
)

from sixdof.config.onboard import (
    GnssConfig,
    GuidanceConfig,
    ImuConfig,
    NavigationConfig,
    ThrustersConfig,
    onboard_problems,
)
from sixdof.config.recovery import RecoveryConfig
from sixdof.errors import FieldProblem

# Every model is strict (``StrictModel``): a float key takes a TOML integer or float but
# not a boolean or a string, an integer key only an integer, a boolean key only true or
# false, a string key only a string. TOML arrays are lists, so tuple-typed keys convert a
# list first (``as_tuple``).
PositiveFloat = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]


def describe(value: Any) -> str:
    """What ``value`` is, in TOML words, for "expected ..., got ..." messages."""
    if isinstance(value, bool | np.bool_):
        return f"the boolean {str(bool(value)).lower()}"
    if isinstance(value, str):
        text = repr(value)
        return f"the string {text if len(text) <= 60 else text[:57] + '...'}"
    if isinstance(value, numbers.Integral):
        text = str(value)
        return f"the integer {text}" if len(text) <= 30 else f"an integer of {len(text)} digits"
    if isinstance(value, numbers.Real):
        return f"the number {float(value)!r}"
    if isinstance(value, list | tuple):
        return f"a list of {len(value)} item{'' if len(value) == 1 else 's'}"
    if isinstance(value, dict):
        return "a table"
    if value is None:
        return "nothing"
    return f"a {type(value).__name__}"


def _finite_number(value: Any, minimum: float | None, where: str) -> float:
    """``value`` as a float if it is a finite number (not a boolean) >= ``minimum``."""
    at = f" at {where}" if where else ""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
        raise ValueError(f"expected a number{at}, got {describe(value)}")
    try:
        number = float(value)
    except OverflowError:
        raise ValueError(f"expected a number{at}, got {describe(value)} (too large)") from None
    if not math.isfinite(number):
        raise ValueError(f"expected a finite number{at}, got {number}")
    if minimum is not None and number < minimum:
        raise ValueError(f"expected a number >= {minimum:g}{at}, got {number!r}")
    return number


def number_or_lists(depth: int, minimum: float | None = None) -> WrapValidator:
    """Validator of a finite number or lists of them nested up to ``depth`` deep, around
    the union of those types: the union validates (fast, in pydantic-core); when it fails,
    this walk gives one message for the key and the position (the union would give one
    per alternative), or takes what the union's strict lists refuse (Python tuples)."""
    nested = f"a list (or nested lists, up to {depth} deep) of them" if depth > 1 else ""
    kinds = f"a finite number or {nested or 'a list of them'}"

    def walk(value: Any, level: int, where: str) -> float | list[Any]:
        if isinstance(value, list | tuple):
            if level == depth:
                raise ValueError(f"expected {kinds}, got a list nested too deep at {where}")
            return [walk(v, level + 1, f"{where}[{i}]") for i, v in enumerate(value)]
        if level == 0 and not isinstance(value, numbers.Real | np.bool_ | bool):
            raise ValueError(f"expected {kinds}, got {describe(value)}")
        return _finite_number(value, minimum, where)

    def validate(value: Any, handler: ValidatorFunctionWrapHandler) -> Any:
        try:
            return handler(value)
        except ValidationError:
            return walk(value, 0, "")

    return WrapValidator(validate)


def as_tuple(length: int) -> BeforeValidator:
    """Before-validator of a fixed-length tuple key: takes a list (a TOML array) of
    ``length`` items; the items are then validated by the tuple's item type."""

    def convert(value: Any) -> Any:
        if not isinstance(value, list | tuple):
            raise ValueError(f"expected a list of {length} numbers, got {describe(value)}")
        if len(value) != length:
            raise ValueError(f"expected a list of {length} numbers, got {len(value)} items")
        return tuple(value)

    return BeforeValidator(convert)


def _tuple_as_list(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


#: A list of numbers (a Python tuple is taken as well).
FiniteList = Annotated[list[FiniteFloat], BeforeValidator(_tuple_as_list)]
NonNegativeList = Annotated[list[NonNegativeFloat], BeforeValidator(_tuple_as_list)]
Vector3 = Annotated[tuple[FiniteFloat, FiniteFloat, FiniteFloat], as_tuple(3)]
#: A wind value: one number or a list over altitude.
WindValue = Annotated[FiniteFloat | list[FiniteFloat], number_or_lists(1)]
WindSpeed = Annotated[NonNegativeFloat | list[NonNegativeFloat], number_or_lists(1, minimum=0.0)]

#: Aerodynamic coefficient names of seed 001 eq. 33 (plus the damping derivatives the seed
#: names in its text and a wind-axis drag ``cd`` used by the NASA check cases).
#: Derivatives are per radian (``cz_alpha``) or per radian squared (``cx_alpha2``); the
#: damping derivatives multiply the rate normalised by d / (2 V).
AERO_COEFFICIENTS: tuple[str, ...] = (
    "cx0",  # axial force, motor on (negative = drag), eq. 33 C_X base terms
    "cx_alpha2",
    "cx_beta2",
    "cx0_coast",  # added after burnout (delta_eng = 1), eq. 33 C_X eng terms
    "cx_alpha2_coast",
    "cx_beta2_coast",
    "cy0",
    "cy_beta",
    "cz0",
    "cz_alpha",
    "cl0",  # spin-driving rolling moment
    "clp",  # spin damping, C_lp0
    "clp_alpha2",
    "clp_beta2",
    "cm0",
    "cm_alpha",
    "cmq",
    "cn0",
    "cn_beta",
    "cnr",
    "cd",  # drag along the air-relative velocity (wind axes), positive opposes motion
    "czq",  # normal force due to pitch rate, C_Z per Q d / 2V (negative for aft fins)
    "cyr",  # side force due to yaw rate, C_Y per R d / 2V (positive for aft fins)
)


class StrictModel(BaseModel):
    """Base: unknown keys are errors, types are strict (a string or a boolean is not a
    number), values are frozen once validated."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


class EarthConfig(StrictModel):
    """Earth model: ``flat`` (seed 001 §2.1.7: non-rotating, constant g) or ``wgs84``
    (ellipsoidal, rotating at 7.292115e-5 rad/s, J2 gravity)."""

    model: Literal["flat", "wgs84"] = "flat"
    gravity_m_s2: PositiveFloat = 9.80665


class GriddedColumn(StrictModel):
    """One grid column of a gridded weather field at one valid time (docs/weather.md,
    "Along the trajectory"): levels of geometric altitude (m, increasing), pressure (Pa),
    temperature (K), optionally vapour pressure (Pa) and the wind (m/s, towards north and
    east) at the same levels."""

    altitude_m: FiniteList
    pressure_pa: FiniteList
    temperature_k: FiniteList
    vapour_pressure_pa: FiniteList | None = None
    north_m_s: FiniteList | None = None
    east_m_s: FiniteList | None = None


class GriddedWeather(StrictModel):
    """A box of grid columns around the launch site at the file's valid times around the
    flight, made from ``[atmosphere] file`` (GRIB, ERA5) by ``sixdof.weather.grid_field``:
    ``latitude_deg`` (ny, increasing), ``longitude_deg`` (nx, increasing east, one cell
    apart), ``time_s`` (nt, s from the launch time, increasing), ``columns`` nt x ny x nx,
    time slowest, longitude fastest. The engine takes the air along the trajectory from it
    (``core.weather_grid``)."""

    latitude_deg: FiniteList
    longitude_deg: FiniteList
    time_s: FiniteList
    columns: list[GriddedColumn]
    source: str = ""

    @model_validator(mode="after")
    def _shape(self) -> GriddedWeather:
        from sixdof.weather.grid_field import shape_problem

        problem = shape_problem(self)
        if problem is not None:
            raise FieldProblem(*problem)
        return self


class AtmosphereConfig(StrictModel):
    """``us1976`` (US Standard Atmosphere 1976, -5 km to 86 km), ``seed_troposphere``
    (seed 001 eq. 47-49, for reproducing the seed) or ``table``: a measured profile
    (geometric altitude above MSL, m; pressure, Pa; temperature, K; optionally density,
    speed of sound and vapour pressure), blended into US 1976 above its top over
    ``blend_m`` metres (``sixdof.weather.table``; docs/weather.md). A scenario's ``file``
    key (CSV or sounding) is read into these lists by ``config.load``."""

    model: Literal["us1976", "seed_troposphere", "table"] = "us1976"
    altitude_m: FiniteList | None = None
    pressure_pa: FiniteList | None = None
    temperature_k: FiniteList | None = None
    density_kg_m3: FiniteList | None = None
    speed_of_sound_m_s: FiniteList | None = None
    vapour_pressure_pa: FiniteList | None = None
    blend_m: PositiveFloat = 5000.0
    hydrostatic_check: bool = True
    #: a gridded field taken along the trajectory (GRIB/ERA5 ``file`` with
    #: ``along_trajectory``); the lists above are then its column at the launch site
    grid: GriddedWeather | None = None

    @model_validator(mode="after")
    def _profile(self) -> AtmosphereConfig:
        lists = {k: getattr(self, k) for k in _PROFILE_KEYS}
        given = [k for k, v in lists.items() if v is not None]
        if self.grid is not None and (self.model != "table" or not given):
            raise FieldProblem("grid", "(a gridded field)", 'model = "table" and its site column')
        if self.model != "table":
            if given:
                raise FieldProblem(given[0], lists[given[0]], 'profile values need model = "table"')
            return self
        for k in _PROFILE_KEYS[:3]:
            if lists[k] is None:
                raise FieldProblem(
                    k,
                    None,
                    'missing: model = "table" needs altitude_m, '
                    "pressure_pa and temperature_k (or a file)",
                )
        n = len(lists["altitude_m"])
        for k in given:
            if len(lists[k]) != n:
                raise FieldProblem(k, lists[k], f"expected {n} values, one per altitude_m")
        key = tuple(None if v is None else tuple(v) for v in lists.values())
        problem = _profile_problem(key, self.hydrostatic_check)
        if problem is not None:
            i, column, value, expected = problem
            raise FieldProblem(f"{column}[{i}]", value, expected)
        _check_profile_range(lists["altitude_m"], self.blend_m)
        return self


_PROFILE_KEYS = (
    "altitude_m",
    "pressure_pa",
    "temperature_k",
    "density_kg_m3",
    "speed_of_sound_m_s",
    "vapour_pressure_pa",
)


@lru_cache(maxsize=32)
def _profile_problem(
    key: tuple[tuple[float, ...] | None, ...], hydrostatic: bool
) -> tuple[int, str, float, str] | None:
    """The first problem of a profile (``weather.physics.profile_problem``, then the
    optional columns), cached: a campaign re-validates the same profile for every run."""
    from sixdof.weather.physics import profile_problem

    lists = dict(zip(_PROFILE_KEYS, key, strict=True))
    z, p, t = (lists[k] or () for k in _PROFILE_KEYS[:3])
    problem = profile_problem(z, p, t, hydrostatic)
    return problem if problem is not None else _positive_columns(lists)


def _positive_columns(lists: dict[str, Any]) -> tuple[int, str, float, str] | None:
    """Density and speed of sound > 0, vapour pressure >= 0 and below the pressure."""
    for k in ("density_kg_m3", "speed_of_sound_m_s"):
        for i, v in enumerate(lists[k] or []):
            if not v > 0.0:
                return i, k, v, "a positive value"
    for i, v in enumerate(lists["vapour_pressure_pa"] or []):
        if not 0.0 <= v < lists["pressure_pa"][i]:
            return (
                i,
                "vapour_pressure_pa",
                v,
                f"between 0 and the pressure {lists['pressure_pa'][i]}",
            )
    return None


def _check_profile_range(altitude_m: list[float], blend_m: float) -> None:
    """The profile must lie on the engine's atmosphere grid, with room for the blend."""
    from sixdof.core.atmosphere import TABLE_BOTTOM_M, TABLE_TOP_M

    if altitude_m[0] < TABLE_BOTTOM_M:
        raise FieldProblem("altitude_m[0]", altitude_m[0], f">= {TABLE_BOTTOM_M} m")
    if altitude_m[-1] + blend_m > TABLE_TOP_M:
        raise FieldProblem(
            f"altitude_m[{len(altitude_m) - 1}]",
            altitude_m[-1],
            f"a top at most {TABLE_TOP_M} m - blend_m ({blend_m} m): the blend into US 1976 "
            "must end below 86 km",
        )


class WindConfig(StrictModel):
    """Horizontal wind versus altitude above mean sea level.

    ``constant``: ``north_m_s``/``east_m_s`` or ``speed_m_s``/``from_direction_deg``
    (one value each). ``table``: ``altitude_m`` with either components or speed and the
    direction the wind blows *from* (as a balloon sounding gives it), linear in between,
    held constant beyond the ends; ``file`` may name a CSV with those columns instead.
    ``linear_shear``: two or more points, linear in altitude and extrapolated linearly.
    """

    model: Literal["none", "constant", "table", "linear_shear"] = "none"
    altitude_m: FiniteList | None = None
    north_m_s: WindValue | None = None
    east_m_s: WindValue | None = None
    speed_m_s: WindSpeed | None = None
    from_direction_deg: WindValue | None = None

    @model_validator(mode="after")
    def _consistent(self) -> WindConfig:
        components = self.north_m_s is not None or self.east_m_s is not None
        polar = self.speed_m_s is not None or self.from_direction_deg is not None
        if self.model == "none":
            if components or polar or self.altitude_m is not None:
                raise ValueError('wind values given but model = "none"; set model')
            return self
        if components == polar:
            raise ValueError(
                "give either north_m_s/east_m_s or speed_m_s/from_direction_deg (one pair)"
            )
        if polar and (self.speed_m_s is None or self.from_direction_deg is None):
            missing = "from_direction_deg" if self.from_direction_deg is None else "speed_m_s"
            raise FieldProblem(
                missing, None, "missing: speed_m_s and from_direction_deg go together"
            )
        values = (
            [self.north_m_s, self.east_m_s]
            if components
            else [self.speed_m_s, self.from_direction_deg]
        )
        if self.model == "constant":
            if self.altitude_m is not None or any(isinstance(v, list) for v in values):
                raise ValueError("a constant wind takes single values and no altitude_m")
            return self
        need = 2 if self.model == "linear_shear" else 1
        alt = self.altitude_m
        if alt is None or len(alt) < need:
            raise ValueError(f"model = {self.model!r} needs altitude_m with >= {need} values")
        if any(b <= a for a, b in zip(alt, alt[1:], strict=False)):
            raise FieldProblem("altitude_m", alt, "must be strictly increasing")
        names = ["north_m_s", "east_m_s"] if components else ["speed_m_s", "from_direction_deg"]
        for name, v in zip(names, values, strict=True):
            if v is not None and (not isinstance(v, list) or len(v) != len(alt)):
                raise FieldProblem(name, v, f"expected {len(alt)} values, one per altitude_m")
        return self


class LaunchConfig(StrictModel):
    """Launcher and initial state (seed 001 §3.1: 25 deg, 42 m/s, 1073 deg/s roll).

    The navigation frame has x along ``azimuth_deg`` (clockwise from north), z down.
    ``body_rates_deg_s`` are [P, Q, R] relative to the Earth (``body_rates_frame =
    "earth"``) or to inertial space. ``velocity_ned_m_s`` replaces ``speed_m_s`` along the
    body axis by an Earth-relative velocity in north-east-down components.
    """

    latitude_deg: Annotated[float, Field(ge=-90.0, le=90.0, allow_inf_nan=False)] = 0.0
    longitude_deg: Annotated[float, Field(ge=-360.0, le=360.0, allow_inf_nan=False)] = 0.0
    altitude_m: FiniteFloat = 0.0
    azimuth_deg: FiniteFloat = 0.0
    elevation_deg: Annotated[float, Field(ge=-90.0, le=90.0, allow_inf_nan=False)] = 0.0
    yaw_offset_deg: FiniteFloat = 0.0
    roll_deg: FiniteFloat = 0.0
    speed_m_s: NonNegativeFloat = 0.0
    velocity_ned_m_s: Vector3 | None = None
    body_rates_deg_s: Vector3 = (0.0, 0.0, 0.0)
    body_rates_frame: Literal["earth", "inertial"] = "earth"
    rail_length_m: NonNegativeFloat = 0.0


class InertiaConfig(StrictModel):
    """Inertia tensor about the centre of mass in body axes (kg m^2).

    Products are ``I_xy = integral of x*y dm``; the tensor is
    [[xx, -xy, -xz], [-xy, yy, -yz], [-xz, -yz, zz]].
    """

    xx: PositiveFloat
    yy: PositiveFloat
    zz: PositiveFloat
    xy: FiniteFloat = 0.0
    xz: FiniteFloat = 0.0
    yz: FiniteFloat = 0.0

    def tensor(self) -> np.ndarray:
        return np.array(
            [
                [self.xx, -self.xy, -self.xz],
                [-self.xy, self.yy, -self.yz],
                [-self.xz, -self.yz, self.zz],
            ]
        )

    @model_validator(mode="after")
    def _positive_definite(self) -> InertiaConfig:
        # Both tests are scale-invariant: scaling by the largest entry keeps values up to
        # the float limit (1e308) from overflowing inside the eigen-solver.
        scale = max(abs(v) for v in (self.xx, self.yy, self.zz, self.xy, self.xz, self.yz))
        eig = np.linalg.eigvalsh(self.tensor() / scale)
        if eig.min() <= 0.0:
            moments = ", ".join(f"{float(e) * scale:.6g}" for e in eig)
            raise ValueError(f"inertia tensor is not positive definite (eigenvalues {moments})")
        if eig.max() > eig.sum() - eig.max() + 1e-12 * eig.max():
            raise ValueError("principal moments violate the triangle inequality")
        return self


class BatesConfig(StrictModel):
    """A solid motor of ``count`` BATES grains (hollow cylinders burning on the core and
    both ends) and its case; stations along the body axis, growing toward the nose, as
    ``cg_initial_m``. ``aft_station_m``: aft face of the aftmost grain; ``case_*``: the
    motor's dry parts (by default a point mass at the middle of the grain stack).
    ``sixdof.motor_grains``; docs/scenario.md "BATES motor"."""

    count: Annotated[int, Field(ge=1, le=100)]
    density_kg_m3: PositiveFloat
    outer_radius_m: PositiveFloat
    core_radius_m: NonNegativeFloat
    height_m: PositiveFloat
    spacing_m: NonNegativeFloat = 0.0
    aft_station_m: FiniteFloat
    case_kg: NonNegativeFloat = 0.0
    case_cg_m: FiniteFloat | None = None
    case_inertia_kg_m2: InertiaConfig | None = None

    @model_validator(mode="after")
    def _sizes(self) -> BatesConfig:
        """Within what a rocket has (``config.preflight``'s bounds, checked here because
        the grains are worked out before the scenario's plausibility check: a radius of
        1e300 m raised OverflowError, a traceback)."""
        from sixdof.config import preflight as pf

        pf.check_sizes(
            self,
            {
                "outer_radius_m": (0.5 * pf.MAX_DIAMETER_M, "m (a 15 m body; Saturn V is 10.1 m)"),
                "height_m": pf.STATION_BOUND,
                "spacing_m": pf.STATION_BOUND,
                "aft_station_m": pf.STATION_BOUND,
                "case_cg_m": pf.STATION_BOUND,
                "density_kg_m3": pf.DENSITY_BOUND,
                "case_kg": pf.MASS_BOUND,
            },
        )
        return self

    @model_validator(mode="after")
    def _core_inside(self) -> BatesConfig:
        if self.core_radius_m >= self.outer_radius_m:
            raise FieldProblem(
                "core_radius_m",
                self.core_radius_m,
                f"must be less than outer_radius_m = {self.outer_radius_m}",
            )
        return self


#: The keys of [vehicle.mass] that a BATES motor computes from the dry parts and grains.
BATES_DERIVED = (
    "initial_kg",
    "propellant_kg",
    "cg_initial_m",
    "cg_burnout_m",
    "inertia_initial_kg_m2",
    "inertia_burnout_kg_m2",
)


class MassConfig(StrictModel):
    """Mass properties at ignition and at burnout, varying linearly with the delivered
    impulse fraction between them (seed 001 eq. 43-46).

    Or, with a ``[vehicle.mass.bates]`` motor: the airframe's ``dry_kg``, ``cg_dry_m``,
    ``inertia_dry_kg_m2`` plus the grains, which give the ignition and burnout values
    (filled in here) and the CG and inertia in between (``sixdof.motor_grains``)."""

    initial_kg: PositiveFloat
    propellant_kg: NonNegativeFloat = 0.0
    cg_initial_m: FiniteFloat = 0.0
    cg_burnout_m: FiniteFloat | None = None
    inertia_initial_kg_m2: InertiaConfig
    inertia_burnout_kg_m2: InertiaConfig | None = None
    dry_kg: PositiveFloat | None = None
    cg_dry_m: FiniteFloat | None = None
    inertia_dry_kg_m2: InertiaConfig | None = None
    bates: BatesConfig | None = None

    @model_validator(mode="before")
    @classmethod
    def _from_grains(cls, data: Any) -> Any:
        if not isinstance(data, dict) or data.get("bates") is None:
            return data
        from sixdof.motor_grains import derived_mass_keys

        return derived_mass_keys(data)

    @model_validator(mode="after")
    def _dry_parts_need_grains(self) -> MassConfig:
        for key in ("dry_kg", "cg_dry_m", "inertia_dry_kg_m2"):
            if self.bates is None and getattr(self, key) is not None:
                raise FieldProblem(
                    key, getattr(self, key), "is used only with a [vehicle.mass.bates] motor"
                )
        return self

    @model_validator(mode="after")
    def _propellant_below_mass(self) -> MassConfig:
        if self.propellant_kg >= self.initial_kg:
            raise FieldProblem(
                "propellant_kg",
                self.propellant_kg,
                f"must be less than initial_kg = {self.initial_kg}",
            )
        return self


#: A coefficient: a number, or a table over [mach], [mach][alpha] or [mach][alpha][beta].
Coefficient = Annotated[
    FiniteFloat | list[FiniteFloat] | list[list[FiniteFloat]] | list[list[list[FiniteFloat]]],
    number_or_lists(3),
]


class AerodynamicsConfig(StrictModel):
    """Aerodynamic coefficient tables (seed 001 eq. 26-33), body axes, about the moment
    reference point ``reference_point_m``.

    Each coefficient is a scalar, a list over ``mach``, a nested list over
    [mach][alpha] or [mach][alpha][beta]. Tables in alpha/beta are looked up with |alpha|
    and |beta| (the model terms carry the sign, as for an axisymmetric vehicle).
    Interpolation is linear; values beyond a grid's ends are held.
    ``file`` may name a CSV (long format: ``mach``, optional ``alpha_deg``/``beta_deg``,
    one column per coefficient) instead of inline tables.
    """

    reference_point_m: FiniteFloat | None = None
    mach: NonNegativeList = Field(default_factory=lambda: [0.0])
    alpha_deg: NonNegativeList = Field(default_factory=lambda: [0.0])
    beta_deg: NonNegativeList = Field(default_factory=lambda: [0.0])
    coefficients: dict[str, Coefficient] = Field(default_factory=dict)

    @field_validator("mach", "alpha_deg", "beta_deg")
    @classmethod
    def _increasing(cls, grid: list[float]) -> list[float]:
        if len(grid) == 0:
            raise ValueError("grid is empty; give at least one value")
        if any(b <= a for a, b in zip(grid, grid[1:], strict=False)):
            raise ValueError(f"grid values must be strictly increasing, got {grid}")
        return grid

    @field_validator("coefficients")
    @classmethod
    def _known_names(cls, coefficients: dict[str, Coefficient]) -> dict[str, Coefficient]:
        unknown = sorted(set(coefficients) - set(AERO_COEFFICIENTS))
        if unknown:
            raise ValueError(
                f"unknown coefficient(s) {unknown}; expected some of {list(AERO_COEFFICIENTS)}"
            )
        return coefficients

    @model_validator(mode="after")
    def _shapes(self) -> AerodynamicsConfig:
        full = (len(self.mach), len(self.alpha_deg), len(self.beta_deg))
        for name, value in self.coefficients.items():
            key = f"coefficients.{name}"
            try:
                arr = np.asarray(value, dtype=float)
            except ValueError as exc:
                raise FieldProblem(key, value, "ragged table: rows of different lengths") from exc
            shape = arr.shape
            if shape != full[: len(shape)]:
                raise FieldProblem(
                    key,
                    value,
                    f"has shape {shape}; expected a scalar or a table of shape {full[:1]}, "
                    f"{full[:2]} or {full} (mach, alpha_deg, beta_deg)",
                )
        return self


class MotorConfig(StrictModel):
    """Main motor: a thrust curve (inline ``time_s``/``thrust_n``, or ``file``: RASP
    ``.eng`` or CSV with ``time_s,thrust_n``), thrust misalignment (seed 001 eq. 37-38).

    Times are relative to ignition at ``ignition_time_s``; the curve is linear between
    its points and zero outside them. ``nozzle_exit_radius_m`` (0: not given) adds the
    roll part of the jet damping, -mdot r_e^2/2 P ([simulation] jet_damping).
    """

    time_s: FiniteList
    thrust_n: NonNegativeList
    ignition_time_s: NonNegativeFloat = 0.0
    thrust_scale: PositiveFloat = 1.0
    misalignment_pitch_deg: FiniteFloat = 0.0
    misalignment_yaw_deg: FiniteFloat = 0.0
    nozzle_position_m: FiniteFloat = 0.0
    nozzle_exit_radius_m: NonNegativeFloat = 0.0

    @model_validator(mode="after")
    def _curve(self) -> MotorConfig:
        check_thrust_curve(self.time_s, self.thrust_n)
        return self


def check_thrust_curve(time_s: list[float], thrust_n: list[float]) -> None:
    """Raise FieldProblem (a ValueError) unless the curve has >= 2 points, increasing
    times from >= 0, non-negative finite thrust and a positive impulse."""
    if len(time_s) != len(thrust_n):
        raise FieldProblem(
            "thrust_n",
            thrust_n,
            f"has {len(thrust_n)} values but time_s has {len(time_s)}; expected the same number",
        )
    if len(time_s) < 2:
        raise FieldProblem("time_s", time_s, "a thrust curve needs at least 2 points")
    for i, (a, b) in enumerate(zip(time_s, time_s[1:], strict=False)):
        if not b > a:
            raise FieldProblem(
                "time_s",
                time_s,
                f"thrust-curve times must be strictly increasing: time_s[{i + 1}] = {b} "
                f"follows {a}",
            )
    if time_s[0] < 0.0:
        raise FieldProblem("time_s", time_s, f"times start at {time_s[0]}; expected >= 0")
    for i, f in enumerate(thrust_n):
        if not (math.isfinite(f) and f >= 0.0):
            raise FieldProblem("thrust_n", thrust_n, f"thrust_n[{i}] = {f}; expected >= 0")
    impulse = curve_impulse(time_s, thrust_n)
    if impulse <= 0.0:
        raise FieldProblem("thrust_n", thrust_n, "the curve delivers no impulse")
    if not math.isfinite(impulse):
        raise FieldProblem(
            "thrust_n", thrust_n, "the total impulse overflows a float; expected a finite impulse"
        )


def curve_impulse(
    time_s: Sequence[float] | np.ndarray, thrust_n: Sequence[float] | np.ndarray
) -> float:
    """Total impulse (N s) of a piecewise-linear thrust curve, sum of (F_i + F_i+1) / 2 dt
    (trapezoidal rule); inf, without a numpy warning, when it overflows a float."""
    with np.errstate(over="ignore", invalid="ignore"):
        return float(np.trapezoid(thrust_n, time_s))


class VehicleConfig(StrictModel):
    """The rocket: reference geometry, mass properties, aerodynamics, motor.

    ``body_origin_m`` places the body-frame origin O_b on the axis (seed 001 §2.1.3 lets it
    be any point); by default it is the centre of mass at ignition.
    """

    name: str = "vehicle"
    reference_diameter_m: PositiveFloat
    reference_area_m2: PositiveFloat | None = None
    body_origin_m: FiniteFloat | None = None
    mass: MassConfig
    aerodynamics: AerodynamicsConfig = Field(default_factory=AerodynamicsConfig)
    motor: MotorConfig | None = None
    length_m: PositiveFloat | None = None
    thrusters: ThrustersConfig | None = None
    recovery: RecoveryConfig | None = None  # parachutes, streamers (docs/recovery.md)

    @model_validator(mode="after")
    def _motor_and_propellant(self) -> VehicleConfig:
        if not math.isfinite(self.area_m2):  # d^2 overflows for d > 1.3e154 m
            raise FieldProblem(
                "reference_diameter_m",
                self.reference_diameter_m,
                "the reference area pi d^2 / 4 overflows a float; expected a smaller diameter",
            )
        if self.mass.propellant_kg > 0.0 and self.motor is None:
            raise FieldProblem(
                "mass.propellant_kg",
                self.mass.propellant_kg,
                "is > 0 but there is no [vehicle.motor] to burn it",
            )
        return self

    @property
    def area_m2(self) -> float:
        if self.reference_area_m2 is not None:
            return self.reference_area_m2
        d = self.reference_diameter_m
        return math.pi * d * d / 4.0  # d * d: inf rather than OverflowError for huge d


class SeparationConfig(StrictModel):
    """When a stage separates from the stack above it (docs/stages.md): at its motor's
    ``burnout`` + ``delay_s``, at ``time_s`` after launch, or at the stack's ``apogee`` +
    ``delay_s``."""

    trigger: Literal["burnout", "time", "apogee"]
    delay_s: NonNegativeFloat = 0.0
    time_s: PositiveFloat | None = None

    @model_validator(mode="after")
    def _time_with_time(self) -> SeparationConfig:
        if self.trigger == "time" and self.time_s is None:
            raise FieldProblem("time_s", None, 'required with trigger = "time"')
        if self.trigger != "time" and self.time_s is not None:
            raise FieldProblem(
                "time_s",
                self.time_s,
                f'only with trigger = "time" (use delay_s after {self.trigger})',
            )
        if self.trigger == "time" and self.delay_s != 0.0:
            raise FieldProblem("delay_s", self.delay_s, 'not with trigger = "time"; give time_s')
        return self


class StageConfig(VehicleConfig):
    """One stage of a multi-stage vehicle (``[[stages]]``, bottom to top; docs/stages.md):
    the stage alone as a vehicle (mass properties, motor, ``aerodynamics`` of the stage
    flying alone), the aerodynamics of the stack from this stage up
    (``stack_aerodynamics``, about this stage's reference area), when it separates from
    the stages above, and (above the first) the ignition delay of its motor after the
    separation below it. Stations of every stage are measured from the base of the
    whole stack."""

    name: Annotated[str, Field(pattern=r"^[A-Za-z][A-Za-z0-9_]*$")]
    stack_aerodynamics: AerodynamicsConfig | None = None
    separation: SeparationConfig | None = None
    ignition_delay_s: NonNegativeFloat | None = None


class StackConfig(StrictModel):
    """Checks on the stack as a whole: its lift-off mass, if given, must equal the sum of
    the stages' initial masses within ``total_mass_tolerance_kg`` (default 0.1 %)."""

    total_mass_kg: PositiveFloat
    total_mass_tolerance_kg: NonNegativeFloat | None = None


class SimulationConfig(StrictModel):
    """Integrator and stop conditions.

    ``adaptive`` is Dormand-Prince 5(4) with error control (``rtol``, ``atol``);
    ``bs3`` (Bogacki-Shampine 3, the seed's method) and ``rk4`` use the fixed ``dt_s``.
    The flight stops at ground impact (altitude ``ground_altitude_m``, by default the
    launch altitude) or at ``max_time_s``.

    ``integration_axes``: the state is integrated in ``non_rolling`` axes (x along the
    body axis, not turning about it), which lets the step grow past the spin period, or
    in ``body`` axes as the seed writes it. The equations and results are the same to
    within the integrator's error (``sixdof.core.axes``).

    ``jet_damping`` applies the moment of the exhaust's momentum flux at the nozzle,
    -mdot ((x_nozzle - x_cg)^2 + r_e^2/4) (Q, R) and -mdot r_e^2/2 P about the CG;
    ``rate_normal_force`` flies the table's ``czq``/``cyr`` (force due to pitch and yaw
    rate). Both are on by default; false for both is the seed's model (seed 001 eq. 33,
    eq. 7 without a jet-damping moment), docs/aerodynamics.md "Rate terms".
    """

    integrator: Literal["adaptive", "bs3", "rk4"] = "adaptive"
    integration_axes: Literal["non_rolling", "body"] = "non_rolling"
    dt_s: PositiveFloat = 1e-4
    rtol: PositiveFloat = 3e-5
    atol: PositiveFloat = 3e-5
    max_step_s: PositiveFloat = 0.5
    max_time_s: PositiveFloat = 2000.0
    output_interval_s: PositiveFloat = 0.01
    stop_at_impact: bool = True
    ground_altitude_m: FiniteFloat | None = None
    jet_damping: bool = True
    rate_normal_force: bool = True


class Scenario(StrictModel):
    """A whole flight: where, in what air, which vehicle, how to integrate."""

    name: str = "flight"
    description: str = ""
    earth: EarthConfig = Field(default_factory=EarthConfig)
    atmosphere: AtmosphereConfig = Field(default_factory=AtmosphereConfig)
    wind: WindConfig = Field(default_factory=WindConfig)
    launch: LaunchConfig = Field(default_factory=LaunchConfig)
    vehicle: VehicleConfig
    simulation: SimulationConfig = Field(default_factory=SimulationConfig)
    imu: ImuConfig | None = None
    navigation: NavigationConfig = Field(default_factory=NavigationConfig)
    gnss: GnssConfig | None = None
    guidance: GuidanceConfig = Field(default_factory=GuidanceConfig)
    #: A multi-stage vehicle (docs/stages.md); ``vehicle`` is then the stack at launch,
    #: made from the stages (``sixdof.mission.stack``), never given with them.
    stages: list[StageConfig] | None = None
    stack: StackConfig | None = None

    @model_validator(mode="before")
    @classmethod
    def _stack_vehicle(cls, data: Any) -> Any:
        if isinstance(data, dict) and data.get("stages") is not None:
            from sixdof.mission.stack import PLACEHOLDER

            data = {**data, "vehicle": PLACEHOLDER}  # replaced once the stages are valid
        return data

    @model_validator(mode="after")
    def _stages_consistent(self) -> Scenario:
        if self.stages is not None or self.stack is not None:
            from sixdof.mission.stack import check_stages, launch_vehicle

            if self.stages:  # the stack at launch, made from the validated stages
                object.__setattr__(self, "vehicle", launch_vehicle(self.stages))
            check_stages(self)
        return self

    @property
    def imu_on(self) -> bool:
        """An [imu] table with enabled = true."""
        return self.imu is not None and self.imu.enabled

    @property
    def onboard(self) -> bool:
        """Any on-board component in the loop (IMU, guidance or thrusters)."""
        return self.imu_on or self.guidance.active or self.vehicle.thrusters is not None

    @model_validator(mode="after")
    def _onboard_tables(self) -> Scenario:
        onboard_problems(self)
        return self

    @model_validator(mode="after")
    def _plausible(self) -> Scenario:
        # physical plausibility and step budgets, once the types are right (issue 8)
        from sixdof.config.preflight import validate_plausible

        validate_plausible(self)
        return self
