"""Physical plausibility and budget checks of a scenario, before anything flies.

The models (``config.models``) check types and signs; these checks catch values that are
valid numbers but no rocket has, most often a unit slip (a diameter in millimetres, a
mass in grams), and runs that would not finish (too many steps or output rows). Each
bound is far outside what real vehicles need and is justified below; a value past it
would otherwise end as "state became non-finite", an overflow or a run killed for memory.

``Scenario`` calls :func:`validate_plausible` as its last validator, so ``sixdof check``,
``sixdof fly`` and every Monte Carlo run see the problems (named by file, key and value,
all reported together). Two checks concern flying only, so ``sixdof.fly`` makes them
(:func:`check_before_flight`): a launch from ground level that does not point up, or
that starts underground (a scenario may be built only for its parameters, e.g. with the
default elevation 0), and the output-row budget, which depends on recording (a Monte
Carlo run does not record; one that starts at the ground heading down ends at once
with status "did not lift off").
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import ValidationError
from pydantic_core import InitErrorDetails, PydanticCustomError

from sixdof.core.flight_loop import GROUND_TOLERANCE_M, MAX_STEPS
from sixdof.core.outputs import N_OUTPUTS
from sixdof.errors import ScenarioError, ScenarioErrors

if TYPE_CHECKING:
    from sixdof.config.models import Scenario

#: Reference diameter, m: Saturn V is 10.1 m, Starship 9 m.
MAX_DIAMETER_M = 15.0
#: Reference area, m^2: a disc of MAX_DIAMETER_M.
MAX_AREA_M2 = math.pi / 4.0 * MAX_DIAMETER_M**2
#: Lift-off mass, kg: Saturn V 2.9e6 kg, Starship with Super Heavy about 5e6 kg.
MAX_MASS_KG = 1e7
#: Lift-off mass, kg: below 1 g no rocket carries a motor (the smallest model rockets
#: weigh about 10 g); smaller masses make every acceleration overflow.
MIN_MASS_KG = 1e-3
#: Mean density (steel, kg/m^3) and length in diameters of the densest, most slender body
#: a mass is compared with: m <= rho (pi/4) d^2 (L/d) d. Sounding rockets have L/d of
#: 15-40 and mean densities of 1000-3000 kg/m^3.
MAX_MEAN_DENSITY_KG_M3 = 8000.0
MAX_SLENDERNESS = 50.0
#: Principal moment of inertia, kg m^2: Saturn V in pitch is about m L^2 / 12 = 3e9.
MAX_INERTIA_KG_M2 = 1e11
#: Peak thrust, N: the Saturn V first stage gave 3.5e7 N, Super Heavy about 7.6e7 N.
MAX_THRUST_N = 1e8
#: Thrust scale factor: 1000 still converts a curve in kN.
MAX_THRUST_SCALE = 1e3
#: Peak thrust over lift-off weight: the fastest-accelerating missiles (Sprint, HIBEX)
#: reached 100-400 g.
MAX_THRUST_TO_WEIGHT = 2e3
#: Launch speed, m/s: above orbital speed (7.9 km/s), below escape speed (11.2 km/s).
MAX_LAUNCH_SPEED_M_S = 1e4
#: Launch body rate, deg/s: rifle bullets spin at about 5000 rev/s = 1.8e6 deg/s.
MAX_BODY_RATE_DEG_S = 2e6
#: Wind speed, m/s: the strongest jet streams reach about 110 m/s, tornadoes 135 m/s.
MAX_WIND_M_S = 200.0
#: Gravity, m/s^2: Jupiter's is 24.8; only a unit slip gives more than 100.
MAX_GRAVITY_M_S2 = 100.0
#: Launch and ground altitudes, m: the atmosphere table starts at -5 km; 1000 km is above
#: any atmosphere.
ALTITUDE_RANGE_M = (-5000.0, 1e6)
#: Vehicle stations, m from the base: Starship is 121 m long.
MAX_STATION_M = 200.0
#: Density of a material (BATES propellant, airframe, .ork materials), kg/m^3: osmium, the
#: densest element, is 22590; more is a unit slip (g/cm^3 x 1e6) and overflows the masses.
MAX_MATERIAL_DENSITY_KG_M3 = 3e4
#: Aerodynamic coefficients: damping derivatives of slender rockets reach a few thousand.
MAX_COEFFICIENT = 1e6
#: Thrust misalignment, deg: real ones are a fraction of a degree.
MAX_MISALIGNMENT_DEG = 30.0
#: Largest drag area of a recovery device, m^2: ten times Orion's three 35 m mains together
#: (C_D 0.8 x 962 m^2 each, about 2300 m^2).
MAX_DRAG_AREA_M2 = 2.5e4
#: Thruster azimuths, deg: taken mod 360 (``config.onboard``); one turn either way covers
#: every layout, and a larger value is a unit slip (radians x 57.3 is within it).
MAX_AZIMUTH_DEG = 360.0
#: Navigation alignment error, deg: a rotation about one axis; past half a turn it is the
#: same rotation the other way (the seed's errors are a fraction of a degree).
MAX_ALIGNMENT_DEG = 180.0
#: Wall time of one step, s, to turn a step count into a duration (benchmarks/
#: bench_flight.py: 1.0 us with bs3, 1.3 us with rk4, 2.5 us adaptive, 2 cores).
SECONDS_PER_STEP = {"bs3": 1.0e-6, "rk4": 1.3e-6, "adaptive": 2.5e-6}
#: Memory of the recorded rows (N_OUTPUTS floats each), bytes; the table doubles as it
#: grows and is copied once more into the data frame, so the peak is about 3x this.
ROW_BUDGET_BYTES = 1e9

Problem = tuple[str, Any, str]


def plausibility_problems(sc: Scenario) -> list[Problem]:
    """(key, value, what was expected) for each implausible value or exceeded budget."""
    problems: list[Problem] = []
    for check in (_vehicle, _motor, _launch, _altitudes, _environment, _budgets, _onboard):
        problems.extend(check(sc))
    return problems


def vehicle_problems(sc: Scenario) -> list[Problem]:
    """The problems of :func:`plausibility_problems` that concern the vehicle alone
    (its size, mass, inertia, stations, coefficients and motor)."""
    return [*_vehicle(sc), *_motor(sc)]


def launch_problems(sc: Scenario) -> list[Problem]:
    """A flight that ends at the ground must start above it and head up from it (only
    when flying: a scenario lowered for its parameters may sit anywhere)."""
    return _ground(sc)


def validate_plausible(sc: Scenario) -> None:
    """Raise a pydantic ValidationError with one error per problem (used by Scenario's
    last validator, so the errors carry the file like every other validation error)."""
    problems = plausibility_problems(sc)
    if problems:
        raise ValidationError.from_exception_data(
            "Scenario",
            [
                InitErrorDetails(
                    type=PydanticCustomError("implausible", "{expected}", {"expected": text}),
                    loc=tuple(key.split(".")),
                    input=value,
                )
                for key, value, text in problems
            ],
        )


def check_scenario(sc: Scenario, source: str | Path | None = None) -> None:
    """Raise ScenarioErrors naming every problem of an already built scenario."""
    problems = plausibility_problems(sc)
    if problems:
        raise ScenarioErrors([ScenarioError(source, *p) for p in problems])


def check_before_flight(sc: Scenario, record: bool, source: str | Path | None = None) -> None:
    """Raise ScenarioErrors for a launch that would end at once at the ground
    (:func:`launch_problems`) or, when recording, rows beyond the budget."""
    errors = [ScenarioError(source, *p) for p in launch_problems(sc)]
    if record:
        try:
            check_output_budget(sc, source)
        except ScenarioError as exc:
            errors.append(exc)
    if errors:
        raise ScenarioErrors(errors)


def check_output_budget(sc: Scenario, source: str | Path | None = None) -> None:
    """Raise a ScenarioError if recording every output_interval_s up to max_time_s could
    take more than ROW_BUDGET_BYTES."""
    sim = sc.simulation
    rows = math.floor(sim.max_time_s / sim.output_interval_s) + 1
    size = rows * N_OUTPUTS * 8.0
    if size > ROW_BUDGET_BYTES:
        budget_rows = int(ROW_BUDGET_BYTES / (N_OUTPUTS * 8))
        long_flight = sim.max_time_s > type(sim).model_fields["max_time_s"].default
        key = "max_time_s" if long_flight else "output_interval_s"
        raise ScenarioError(
            source,
            f"simulation.{key}",
            getattr(sim, key),
            f"max_time_s = {sim.max_time_s:g} s at output_interval_s = "
            f"{sim.output_interval_s:g} s records up to {rows:.3g} rows of {N_OUTPUTS} values "
            f"({_bytes(size)}); expected at most {budget_rows:.3g} rows "
            f"({_bytes(ROW_BUDGET_BYTES)}): raise output_interval_s or lower max_time_s",
        )


def _bytes(n: float) -> str:
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n / 1e3:.3g} kB"


def check_sizes(model: object, bounds: dict[str, tuple[float, str]]) -> None:
    """FieldProblem for the first attribute of ``model`` named in ``bounds`` (key ->
    (bound, "unit (why)")) beyond +-bound; None values are skipped. For tables whose
    values are worked with before the scenario's own check (a BATES motor's grains, a
    structure's parts), where a unit slip would overflow first."""
    from sixdof.errors import FieldProblem

    for key, (bound, why) in bounds.items():
        value = getattr(model, key)
        if value is not None and abs(value) > bound:
            raise FieldProblem(key, value, f"expected at most {bound:g} {why}")


#: (bound, "unit (why)") of :func:`check_sizes` by quantity.
STATION_BOUND = (MAX_STATION_M, "m (Starship is 121 m long)")
DENSITY_BOUND = (MAX_MATERIAL_DENSITY_KG_M3, "kg/m^3 (osmium is 22590)")
MASS_BOUND = (MAX_MASS_KG, "kg (Saturn V is 2.9e6 kg)")
INERTIA_BOUND = (MAX_INERTIA_KG_M2, "kg m^2 (Saturn V in pitch is about 3e9)")


def _above(key: str, value: float, bound: float, why: str, unit: str = "") -> list[Problem]:
    """A value beyond +-bound (a negative value is signed: "within +-")."""
    if abs(value) > bound:
        limit = f"within +-{bound:g}" if value < 0.0 else f"at most {bound:g}"
        return [(key, value, f"expected {limit}{unit} ({why})")]
    return []


def _vehicle(sc: Scenario) -> list[Problem]:
    v, m = sc.vehicle, sc.vehicle.mass
    out = _above(
        "vehicle.reference_diameter_m",
        v.reference_diameter_m,
        MAX_DIAMETER_M,
        "Saturn V is 10.1 m; is it in millimetres?",
        " m",
    )
    if v.reference_area_m2 is not None:
        out += _above(
            "vehicle.reference_area_m2", v.reference_area_m2, MAX_AREA_M2, "a 15 m disc", " m^2"
        )
    out += _above(
        "vehicle.mass.initial_kg", m.initial_kg, MAX_MASS_KG, "Saturn V is 2.9e6 kg", " kg"
    )
    if m.initial_kg < MIN_MASS_KG:
        out.append(
            ("vehicle.mass.initial_kg", m.initial_kg, f"expected at least {MIN_MASS_KG:g} kg")
        )
    d = v.reference_diameter_m
    heaviest = MAX_MEAN_DENSITY_KG_M3 * math.pi / 4.0 * d**2 * MAX_SLENDERNESS * d
    if not out and m.initial_kg > heaviest:
        out.append(
            (
                "vehicle.mass.initial_kg",
                m.initial_kg,
                f"a body of diameter {d:g} m, 50 diameters long, of solid steel weighs "
                f"{heaviest:.3g} kg; expected less (is reference_diameter_m in metres?)",
            )
        )
    for name, inertia in (
        ("inertia_initial_kg_m2", m.inertia_initial_kg_m2),
        ("inertia_burnout_kg_m2", m.inertia_burnout_kg_m2),
    ):
        if inertia is not None:
            for axis in ("xx", "yy", "zz", "xy", "xz", "yz"):
                out += _above(
                    f"vehicle.mass.{name}.{axis}",
                    getattr(inertia, axis),
                    MAX_INERTIA_KG_M2,
                    "Saturn V in pitch is about 3e9 kg m^2",
                    " kg m^2",
                )
    stations = {
        "vehicle.mass.cg_initial_m": m.cg_initial_m,
        "vehicle.mass.cg_burnout_m": m.cg_burnout_m,
        "vehicle.body_origin_m": v.body_origin_m,
        "vehicle.aerodynamics.reference_point_m": v.aerodynamics.reference_point_m,
        "vehicle.motor.nozzle_position_m": v.motor.nozzle_position_m if v.motor else None,
        "vehicle.mass.cg_dry_m": m.cg_dry_m,
        "vehicle.mass.bates.aft_station_m": m.bates.aft_station_m if m.bates else None,
    }
    for key, station in stations.items():
        if station is not None:
            out += _above(key, station, MAX_STATION_M, "Starship is 121 m long", " m")
    out += _radii(sc)
    out += _drag_areas(sc)
    for name, value in v.aerodynamics.coefficients.items():
        peak = _peak(value)
        if peak > MAX_COEFFICIENT:
            out.append(
                (
                    f"vehicle.aerodynamics.coefficients.{name}",
                    value,
                    f"has |value| {peak:g}; expected at most {MAX_COEFFICIENT:g}",
                )
            )
    return out


def _drag_areas(sc: Scenario) -> list[Problem]:
    """Each recovery device's C_D S within :data:`MAX_DRAG_AREA_M2` (a value typed in the
    wrong unit, or 1e308, would make the descent non-finite instead of an input error)."""
    rec = sc.vehicle.recovery
    out: list[Problem] = []
    for i, device in enumerate(rec.devices if rec is not None else []):
        key = f"vehicle.recovery.devices[{i}]." + (
            "cd_s_m2" if device.cd_s_m2 is not None else "diameter_m"
        )
        value = device.cd_s_m2 if device.cd_s_m2 is not None else device.diameter_m
        if device.drag_area_m2 > MAX_DRAG_AREA_M2:
            why = f"a drag area C_D S of {device.drag_area_m2:.4g} m^2; expected at most "
            out.append(
                (key, value, why + f"{MAX_DRAG_AREA_M2:g} m^2 (ten times Orion's three mains)")
            )
    return out


def _radii(sc: Scenario) -> list[Problem]:
    """The nozzle exit and the BATES grains fit in a body of the reference diameter."""
    v, d = sc.vehicle, sc.vehicle.reference_diameter_m
    radii = {
        "vehicle.motor.nozzle_exit_radius_m": v.motor.nozzle_exit_radius_m if v.motor else None,
        "vehicle.mass.bates.outer_radius_m": v.mass.bates.outer_radius_m if v.mass.bates else None,
    }
    out: list[Problem] = []
    for key, radius in radii.items():
        if radius is not None and radius > d:
            out.append(
                (key, radius, f"expected at most the reference diameter {d:g} m (in millimetres?)")
            )
    return out


def _peak(value: Any) -> float:
    """Largest |x| of a number or of (nested) lists of numbers, 0 for an empty list. The
    tables are rectangular (validated before this check), so the first item tells the
    depth; a flat list needs no per-item call (a campaign checks every run's tables)."""
    if not isinstance(value, list):
        return abs(float(value))
    if value and isinstance(value[0], list):
        return max((_peak(v) for v in value), default=0.0)
    return max(map(abs, value), default=0.0)


def _motor(sc: Scenario) -> list[Problem]:
    motor = sc.vehicle.motor
    if motor is None:
        return []
    out = _above(
        "vehicle.motor.thrust_scale",
        motor.thrust_scale,
        MAX_THRUST_SCALE,
        "1000 converts a curve in kN",
    )
    for key, angle in (
        ("vehicle.motor.misalignment_pitch_deg", motor.misalignment_pitch_deg),
        ("vehicle.motor.misalignment_yaw_deg", motor.misalignment_yaw_deg),
    ):
        out += _above(key, angle, MAX_MISALIGNMENT_DEG, "real ones are below 1 deg", " deg")
    if out:
        return out
    peak = max(motor.thrust_n) * motor.thrust_scale
    if peak > MAX_THRUST_N:
        out.append(
            (
                "vehicle.motor.thrust_n",
                motor.thrust_n,
                f"peak thrust {peak:.3g} N (thrust_scale {motor.thrust_scale:g} applied); "
                f"expected at most {MAX_THRUST_N:g} N (Saturn V gave 3.5e7 N)",
            )
        )
    weight = sc.vehicle.mass.initial_kg * sc.earth.gravity_m_s2
    if not out and peak > MAX_THRUST_TO_WEIGHT * weight:
        out.append(
            (
                "vehicle.motor.thrust_n",
                motor.thrust_n,
                f"peak thrust {peak:.3g} N is {peak / weight:.3g} times the lift-off weight "
                f"{weight:.3g} N; expected at most {MAX_THRUST_TO_WEIGHT:g} (the fastest "
                f"missiles reached 400 g): is vehicle.mass.initial_kg in kg?",
            )
        )
    if motor.ignition_time_s >= sc.simulation.max_time_s:
        out.append(
            (
                "vehicle.motor.ignition_time_s",
                motor.ignition_time_s,
                f"expected before simulation.max_time_s = {sc.simulation.max_time_s:g} s "
                f"(the motor would never fire)",
            )
        )
    return out


def _launch(sc: Scenario) -> list[Problem]:
    launch = sc.launch
    out = _above(
        "launch.speed_m_s",
        launch.speed_m_s,
        MAX_LAUNCH_SPEED_M_S,
        "orbital speed is 7.9e3 m/s",
        " m/s",
    )
    if launch.velocity_ned_m_s is not None:
        speed = math.hypot(*launch.velocity_ned_m_s)
        if speed > MAX_LAUNCH_SPEED_M_S:
            out.append(
                (
                    "launch.velocity_ned_m_s",
                    list(launch.velocity_ned_m_s),
                    f"speed {speed:.3g} m/s; expected at most {MAX_LAUNCH_SPEED_M_S:g} m/s",
                )
            )
    rates = launch.body_rates_deg_s
    if launch.rail_length_m > 0.0 and (rates[1] != 0.0 or rates[2] != 0.0):
        # also in lower(); here so that a campaign run records it instead of stopping
        out.append(
            (
                "launch.body_rates_deg_s",
                list(rates),
                "pitch and yaw rates must be 0 with a launch rail",
            )
        )
    peak = max(abs(r) for r in rates)
    if peak > MAX_BODY_RATE_DEG_S:
        out.append(
            (
                "launch.body_rates_deg_s",
                list(rates),
                f"has {peak:g} deg/s; expected at most {MAX_BODY_RATE_DEG_S:g} deg/s (rifle "
                f"bullets spin at 1.8e6 deg/s)",
            )
        )
    return out


def ground_altitude(sc: Scenario) -> float:
    """Altitude of the ground that ends the flight, m (by default the launch altitude)."""
    g = sc.simulation.ground_altitude_m
    return sc.launch.altitude_m if g is None else g


def _altitudes(sc: Scenario) -> list[Problem]:
    lo, hi = ALTITUDE_RANGE_M
    out = []
    for key, alt in (
        ("launch.altitude_m", sc.launch.altitude_m),
        ("simulation.ground_altitude_m", sc.simulation.ground_altitude_m),
    ):
        if alt is not None and not lo <= alt <= hi:
            out.append((key, alt, f"expected between {lo:g} and {hi:g} m"))
    return out


def _ground(sc: Scenario) -> list[Problem]:
    launch, sim = sc.launch, sc.simulation
    if not sim.stop_at_impact:
        return []
    height = launch.altitude_m - ground_altitude(sc)
    if height < -GROUND_TOLERANCE_M:
        return [
            (
                "launch.altitude_m",
                launch.altitude_m,
                f"is {-height:g} m below simulation.ground_altitude_m = "
                f"{ground_altitude(sc):g}: the flight would start underground",
            )
        ]
    if height > GROUND_TOLERANCE_M:
        rise = launch.rail_length_m * math.sin(math.radians(launch.elevation_deg))
        if launch.rail_length_m > 0.0 and height + rise < -GROUND_TOLERANCE_M:
            return [
                (
                    "launch.rail_length_m",
                    launch.rail_length_m,
                    f"at elevation {launch.elevation_deg:g} deg from {height:g} m above the ground "
                    f"the rail's end is {-(height + rise):.3g} m underground",
                )
            ]
        return []
    v_ned = launch.velocity_ned_m_s
    if launch.rail_length_m == 0.0 and v_ned is not None and any(v_ned):
        if -v_ned[2] <= 0.0:
            return [
                (
                    "launch.velocity_ned_m_s",
                    list(v_ned),
                    "from ground level the launch velocity must point up (down component "
                    "< 0), or the flight ends at once",
                )
            ]
    elif launch.elevation_deg <= 0.0:
        return [
            (
                "launch.elevation_deg",
                launch.elevation_deg,
                "from ground level the launch must point above the horizon (elevation > 0), "
                "or the flight ends at once",
            )
        ]
    return []


def _environment(sc: Scenario) -> list[Problem]:
    out = _above(
        "earth.gravity_m_s2", sc.earth.gravity_m_s2, MAX_GRAVITY_M_S2, "Jupiter's is 24.8", " m/s^2"
    )
    wind = sc.wind
    for name in ("north_m_s", "east_m_s", "speed_m_s"):
        value = getattr(wind, name)
        if value is None:
            continue
        peak = _peak(value)
        if peak > MAX_WIND_M_S:
            out.append(
                (
                    f"wind.{name}",
                    value,
                    f"has {peak:g} m/s; expected at most {MAX_WIND_M_S:g} m/s (jet streams "
                    f"reach 110 m/s, tornadoes 135 m/s)",
                )
            )
    return out


def _budgets(sc: Scenario) -> list[Problem]:
    """Steps the integrator may take up to max_time_s, within the loop's MAX_STEPS."""
    sim = sc.simulation
    out: list[Problem] = []
    if sim.output_interval_s > sim.max_time_s:
        out.append(
            (
                "simulation.output_interval_s",
                sim.output_interval_s,
                f"expected at most max_time_s = {sim.max_time_s:g} s (one sample only)",
            )
        )
    default_max_time = type(sim).model_fields["max_time_s"].default
    if sim.integrator == "adaptive":
        step, what, step_key = sim.max_step_s, "adaptive steps at least", "max_step_s"
    else:
        step, what, step_key = sim.dt_s, "fixed steps", "dt_s"
    steps = sim.max_time_s / step
    if steps > MAX_STEPS:
        hours = steps * SECONDS_PER_STEP[sim.integrator] / 3600.0
        # name the value that is off: a long max_time_s, else a short step
        key, value = (
            ("max_time_s", sim.max_time_s)
            if sim.max_time_s > default_max_time
            else (step_key, step)
        )
        out.append(
            (
                f"simulation.{key}",
                value,
                f"max_time_s = {sim.max_time_s:g} s at {step_key} = {step:g} s is {steps:.3g} "
                f"{what} (about {hours:.3g} h); expected at most {MAX_STEPS:.0e} steps: "
                f"raise {step_key} or lower max_time_s",
            )
        )
    return out


#: The guidance times bounded by the flight's max_time_s (seed 001 eq. 59-61, §2.1.13),
#: with what a longer one means.
_GUIDANCE_TIMES = {
    "t_g_s": "eq. 61's window opens at t_g_s: no firing would ever be allowed",
    "period_s": "the time between guidance decisions: at most one decision",
    "tau_s": "eq. 59's time between two ignitions: at most one firing",
    "tau_d_s": "a lead time of eq. 60 longer than the flight",
    "tau_sk_s": "a lead time of eq. 60 longer than the flight",
}


def _onboard(sc: Scenario) -> list[Problem]:
    """Guidance and thruster times within the flight (``simulation.max_time_s``) and
    angles within a turn. A value past them is a unit slip (ms read as s, degrees given
    in radians x 57.3 twice) or guidance that can never act: the flight would fly
    unguided, with only a warning in its summary afterwards. Guidance times count only
    with a law (the defaults stay when ``law = "none"``)."""
    t_max = sc.simulation.max_time_s
    within = f"expected at most simulation.max_time_s = {t_max:g} s"
    out: list[Problem] = []
    g = sc.guidance
    for name, why in _GUIDANCE_TIMES.items() if g.active else ():
        if getattr(g, name) > t_max:
            out.append((f"guidance.{name}", getattr(g, name), f"{within} ({why})"))
    th = sc.vehicle.thrusters
    if th is not None:
        if th.ignition_delay_s > t_max:
            what = f"{within} (a thruster's ignition delay longer than the flight)"
            out.append(("vehicle.thrusters.ignition_delay_s", th.ignition_delay_s, what))
        if th.profile_time_s[-1] > t_max:
            what = f"{within} at its end (a thruster pulse longer than the flight)"
            out.append(("vehicle.thrusters.profile_time_s", th.profile_time_s, what))
        out += _above(
            "vehicle.thrusters.azimuth_offset_deg",
            th.azimuth_offset_deg,
            MAX_AZIMUTH_DEG,
            "one turn; azimuths are taken mod 360",
            " deg",
        )
        for i, layer in enumerate(th.azimuths_deg or []):
            for j, a in enumerate(layer):
                out += _above(
                    f"vehicle.thrusters.azimuths_deg[{i}][{j}]",
                    a,
                    MAX_AZIMUTH_DEG,
                    "one turn; azimuths are taken mod 360",
                    " deg",
                )
    for i, a in enumerate(sc.navigation.alignment_error_deg):
        out += _above(
            f"navigation.alignment_error_deg[{i}]",
            a,
            MAX_ALIGNMENT_DEG,
            "a rotation about one axis: past half a turn it is one the other way",
            " deg",
        )
    return out
