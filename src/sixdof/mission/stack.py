"""The bodies of a multi-stage vehicle as ordinary single-body vehicles (docs/stages.md).

A stack (stages k..N-1 flying together, stage k's motor burning) and a spent stage flying
alone are each a :class:`~sixdof.config.models.VehicleConfig`, so every body is flown by
the single-body path (lower -> pack -> fly_one). All stations are measured from the base
of the whole stack, so stage stations combine without offsets.

The stack's mass properties at its motor's ignition and burnout are exact compositions of
its stages (the stages above stage k keep their initial mass properties):

    m = sum m_i,   x_G = sum m_i x_i / m,
    I_G = sum [I_i + m_i (x_i - x_G)^2 diag(0, 1, 1)]    (parallel axes along the body x)

Between them the engine interpolates linearly in the delivered impulse (seed 001
eq. 43-46); the mass is exact throughout, the CG and inertia are exact at both ends.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from sixdof.config.models import InertiaConfig, MassConfig, StageConfig, VehicleConfig
from sixdof.errors import FieldProblem

if TYPE_CHECKING:
    from sixdof.config.models import Scenario

#: Default tolerance of [stack] total_mass_kg against the sum of the stages (fraction).
TOTAL_MASS_RTOL = 1e-3


def combine(parts: Sequence[tuple[float, float, InertiaConfig]]) -> tuple[float, float, np.ndarray]:
    """(mass kg, CG station m, inertia tensor about that CG kg m^2) of rigidly joined parts,
    each (mass, CG station, inertia about its own CG), all on the body x axis."""
    mass = sum(m for m, _, _ in parts)
    cg = sum(m * x for m, x, _ in parts) / mass
    tensor = np.zeros((3, 3))
    for m, x, inertia in parts:
        tensor += inertia.tensor() + m * (x - cg) ** 2 * np.diag([0.0, 1.0, 1.0])
    return mass, cg, tensor


def _inertia(tensor: np.ndarray) -> InertiaConfig:
    # model_construct: a sum of positive-definite tensors and parallel-axis terms
    # m d^2 diag(0, 1, 1) is positive definite and keeps the triangle inequality
    return InertiaConfig.model_construct(
        xx=float(tensor[0, 0]),
        yy=float(tensor[1, 1]),
        zz=float(tensor[2, 2]),
        xy=float(-tensor[0, 1]),
        xz=float(-tensor[0, 2]),
        yz=float(-tensor[1, 2]),
    )


def _initial(stage: StageConfig) -> tuple[float, float, InertiaConfig]:
    m = stage.mass
    return m.initial_kg, m.cg_initial_m, m.inertia_initial_kg_m2


def _burnout(stage: StageConfig) -> tuple[float, float, InertiaConfig]:
    m = stage.mass
    cg = m.cg_burnout_m if m.cg_burnout_m is not None else m.cg_initial_m
    return m.initial_kg - m.propellant_kg, cg, m.inertia_burnout_kg_m2 or m.inertia_initial_kg_m2


#: ``stack_mass`` results by the identity of the stages' mass models (frozen), which hold
#: them: a campaign whose draws leave the masses alone composes each stack once
_STACK_MASS: dict[tuple[int, ...], tuple[tuple[MassConfig, ...], MassConfig]] = {}


def stack_mass(stages: Sequence[StageConfig]) -> MassConfig:
    """Mass properties of stages[0] (burning) carrying stages[1:] (unburnt); the same
    object again for the same mass models (``_STACK_MASS``)."""
    masses = tuple(s.mass for s in stages)
    key = tuple(map(id, masses))
    hit = _STACK_MASS.get(key)
    if hit is not None and all(a is b for a, b in zip(hit[0], masses, strict=True)):
        return hit[1]
    if len(_STACK_MASS) >= 64:  # mass draws: a new composition every run
        _STACK_MASS.clear()
    composed = _composed(stages)
    _STACK_MASS[key] = (masses, composed)
    return composed


def _composed(stages: Sequence[StageConfig]) -> MassConfig:
    above = [_initial(s) for s in stages[1:]]
    m0, cg0, i0 = combine([_initial(stages[0]), *above])
    mk, cgk, ik = combine([_burnout(stages[0]), *above])
    return MassConfig.model_construct(  # validated parts; m0 - m_p > 0 as for stages[0]
        initial_kg=m0,
        propellant_kg=stages[0].mass.propellant_kg,
        cg_initial_m=cg0,
        cg_burnout_m=cgk,
        inertia_initial_kg_m2=_inertia(i0),
        inertia_burnout_kg_m2=_inertia(ik),
    )


def body_vehicle(stage: StageConfig, ignition_time_s: float) -> VehicleConfig:
    """The stage alone as a single-body vehicle (its own mass properties, motor with its
    ignition at ``ignition_time_s`` after launch, aerodynamics; every field a vehicle has,
    so what a vehicle gains later, e.g. recovery, comes with it)."""
    fields = {name: getattr(stage, name) for name in VehicleConfig.model_fields}
    if stage.motor is not None:
        fields["motor"] = stage.motor.model_copy(update={"ignition_time_s": ignition_time_s})
    return VehicleConfig.model_construct(**fields)  # the stage's fields, validated


def stack_vehicle(stages: Sequence[StageConfig], ignition_time_s: float) -> VehicleConfig:
    """Stages[0] carrying stages[1:] as one vehicle: composed mass properties, stages[0]'s
    motor (ignition at ``ignition_time_s``), reference area and ``stack_aerodynamics``.
    A stack of one stage is that stage alone (:func:`body_vehicle`)."""
    if len(stages) == 1:
        return body_vehicle(stages[0], ignition_time_s)
    bottom = stages[0]
    motor = bottom.motor
    if motor is not None:
        motor = motor.model_copy(update={"ignition_time_s": ignition_time_s})
    return VehicleConfig.model_construct(  # fields of validated stages
        name="+".join(s.name for s in stages),
        reference_diameter_m=bottom.reference_diameter_m,
        reference_area_m2=bottom.reference_area_m2,
        mass=stack_mass(stages),
        aerodynamics=bottom.stack_aerodynamics or bottom.aerodynamics,
        motor=motor,
    )


def first_ignition(stages: Sequence[StageConfig]) -> float:
    motor = stages[0].motor
    return motor.ignition_time_s if motor is not None else 0.0


#: The ``vehicle`` of a staged scenario until its stages are validated (the Scenario's
#: after-validator then puts the stack there; if the stages are invalid their own errors
#: are the ones reported and it is never used).
PLACEHOLDER = VehicleConfig(
    reference_diameter_m=1.0,
    mass=MassConfig(initial_kg=1.0, inertia_initial_kg_m2=InertiaConfig(xx=1.0, yy=1.0, zz=1.0)),
)


def launch_vehicle(stages: Sequence[StageConfig]) -> VehicleConfig:
    """The stack at launch: all stages, the first one's motor at its own ignition time."""
    return stack_vehicle(stages, first_ignition(stages))


def static_separation_time(stage: StageConfig, ignition_time_s: float) -> float | None:
    """Separation time after launch known before flying (None for an apogee trigger)."""
    sep = stage.separation
    if sep is None or sep.trigger == "apogee":
        return None
    if sep.trigger == "time":
        assert sep.time_s is not None
        return sep.time_s
    assert stage.motor is not None
    return ignition_time_s + stage.motor.time_s[-1] + sep.delay_s


def check_stages(sc: Scenario) -> None:
    """Raise FieldProblem (key from the scenario's top) for a staged scenario that cannot
    fly: fewer than two stages, a separation missing or misplaced, a separation before
    its stage's ignition or after max_time_s, stack masses that do not add up, guided
    components."""
    stages = sc.stages
    if stages is None:
        raise FieldProblem("stack", None, "only with [[stages]]")
    if len(stages) < 2:
        raise FieldProblem("stages", [s.name for s in stages], "give at least 2 stages")
    names = [s.name for s in stages]
    if len(set(names)) != len(names):
        raise FieldProblem("stages", names, "stage names must differ")
    if sc.onboard or any(s.thrusters is not None for s in stages):
        raise FieldProblem("stages", names, "guided flight ([imu], [guidance], thrusters) "
                           "is not available with stages")  # fmt: skip
    _check_plausible(sc, stages)
    _check_total(sc, stages)
    previous = 0.0  # separation time below (launch for the first stage)
    for k, stage in enumerate(stages):
        key = f"stages[{k}]"
        top = k == len(stages) - 1
        _check_layout(stage, key, k, top)
        if k and stage.motor is not None and stage.motor.ignition_time_s != 0.0:
            raise FieldProblem(
                f"{key}.motor.ignition_time_s",
                stage.motor.ignition_time_s,
                f"expected 0 above the first stage; give {key}.ignition_delay_s "
                "(after the separation below)",
            )
        if previous is None:
            continue
        ignition = first_ignition(stages) if k == 0 else previous + (stage.ignition_delay_s or 0.0)
        sep_time = None if top else static_separation_time(stage, ignition)
        if sep_time is not None:
            _check_separation_time(sc, stage, key, sep_time, ignition, previous)
        previous = sep_time  # type: ignore[assignment]


def _check_plausible(sc: Scenario, stages: Sequence[StageConfig]) -> None:
    """Each stage alone through the vehicle plausibility bounds (config.preflight), its
    keys named ``stages[k].*`` (a mass in grams or a diameter in millimetres of an upper
    stage would otherwise hide inside the stack)."""
    from sixdof.config.preflight import vehicle_problems

    for k, stage in enumerate(stages):
        body = sc.model_copy(update={"vehicle": body_vehicle(stage, 0.0), "stages": None})
        for key, value, text in vehicle_problems(body):
            if key.startswith("vehicle."):
                raise FieldProblem(f"stages[{k}].{key.removeprefix('vehicle.')}", value, text)


def _check_total(sc: Scenario, stages: Sequence[StageConfig]) -> None:
    if sc.stack is None:
        return
    total = sum(s.mass.initial_kg for s in stages)
    given = sc.stack.total_mass_kg
    tol = sc.stack.total_mass_tolerance_kg
    tol = TOTAL_MASS_RTOL * given if tol is None else tol
    if abs(total - given) > tol:
        raise FieldProblem(
            "stack.total_mass_kg",
            given,
            f"the stages' initial_kg add up to {total:.6g} kg "
            f"({' + '.join(f'{s.mass.initial_kg:g}' for s in stages)}); "
            f"expected within {tol:.3g} kg of it",
        )


def _check_layout(stage: StageConfig, key: str, k: int, top: bool) -> None:
    if top and stage.separation is not None:
        raise FieldProblem(f"{key}.separation", stage.separation.trigger,
                           "the top stage has nothing to separate from")  # fmt: skip
    if not top and stage.separation is None:
        raise FieldProblem(f"{key}.separation", None, "required below the top stage "
                           '(trigger = "burnout", "time" or "apogee")')  # fmt: skip
    if top and stage.stack_aerodynamics is not None:
        raise FieldProblem(f"{key}.stack_aerodynamics", "(table)",
                           "the top stage flies alone: give its aerodynamics only")  # fmt: skip
    if not top and stage.stack_aerodynamics is None:
        raise FieldProblem(f"{key}.stack_aerodynamics", None,
                           "required below the top stage: the aerodynamics of the stack "
                           "from this stage up")  # fmt: skip
    if k == 0 and stage.ignition_delay_s is not None:
        raise FieldProblem(f"{key}.ignition_delay_s", stage.ignition_delay_s,
                           "not for the first stage; give motor.ignition_time_s")  # fmt: skip
    sep = stage.separation
    if sep is not None and sep.trigger == "burnout" and stage.motor is None:
        raise FieldProblem(f"{key}.separation.trigger", "burnout",
                           "the stage has no motor to burn out")  # fmt: skip


def _check_separation_time(
    sc: Scenario, stage: StageConfig, key: str, t_sep: float, ignition: float, previous: float
) -> None:
    if stage.motor is not None and t_sep <= ignition:
        raise FieldProblem(f"{key}.separation.time_s", t_sep,
                           f"separation before the stage's motor ignites at {ignition:g} s; "
                           f"expected > {ignition:g} s")  # fmt: skip
    if t_sep <= previous:
        raise FieldProblem(f"{key}.separation.time_s", t_sep,
                           f"expected after the separation below it at {previous:g} s")  # fmt: skip
    if t_sep >= sc.simulation.max_time_s:
        raise FieldProblem(f"{key}.separation", t_sep,
                           f"separation at {t_sep:g} s is at or after simulation.max_time_s = "
                           f"{sc.simulation.max_time_s:g}")  # fmt: skip
