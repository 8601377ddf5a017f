"""The packed parameters of an unguided campaign run without building its scenario anew.

The full path of a run (``sampling.run_scenario``, then ``lower`` and ``pack``) dumps,
perturbs and validates the whole scenario and lowers every table: about 0.6 ms, as much
as the flight itself. This module gets the same packed array and initial state, bit for
bit, with less work, from a plan made once per campaign (and per weather source):

* **aerodynamic coefficients** (``vehicle.aerodynamics.coefficients.NAME``, whole
  coefficients): a coefficient enters the packed array only as its column of the
  aerodynamic table (``lower.aero_table``: the value broadcast over the grids), so the
  run's table is the nominal table with that column scaled, offset or replaced, the same
  float operation per element as ``sampling.apply_parameter`` makes on the values. The
  checks the models and preflight make on a coefficient are applied to the column: every
  value finite (``config.models.Coefficient``), |value| <= ``MAX_COEFFICIENT``
  (``config.preflight``); a column that becomes all zero would leave the table (a
  coefficient is in it when not all zero), and goes the full path.
* **the other supported parameters** (launch, Earth, simulation, wind, mass, motor,
  reference geometry: ``RELOWERED``): the draws are applied to the base data as on the
  full path, then validated by pydantic with every table the draws did not touch passed
  as the base's validated model (a model instance is not validated again), so exactly
  the validators of the changed tables and of the scenario (plausibility included) run;
  then ``lower`` and ``pack`` as on the full path.

Whatever the plan cannot express (another path, a guided base, an invalid sample, a
failed thrust quadrilateral) returns None and the run takes the full path, which also
gives the failed run's reason text. The first run a plan accepts is also lowered by the
full path and compared bit for bit; a difference turns the plan off for the campaign
(results then come from the full path only).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pydantic import BaseModel, ValidationError

from sixdof.config.load import validate_scenario
from sixdof.config.models import AERO_COEFFICIENTS, Scenario
from sixdof.config.preflight import MAX_COEFFICIENT, check_before_flight, launch_problems
from sixdof.core import layout as L
from sixdof.core.params import Held, copy_packed, pack
from sixdof.dispersion.guided_runs import has_onboard
from sixdof.dispersion.sampling import (
    WIND_PSEUDO,
    PreparedCampaign,
    RunDraws,
    apply_draws,
    draw_run,
    run_inputs,
    run_scenario,
)
from sixdof.errors import ScenarioError, ScenarioErrors
from sixdof.lower import lower

COEFFICIENTS = "vehicle.aerodynamics.coefficients."
#: Parameter paths (prefixes) that reach the packed array only through ``lower``'s
#: scalars, thrust and wind tables: re-lowered from a validated scenario.
RELOWERED = (
    "launch.",
    "earth.",
    "simulation.",
    "wind.",
    "vehicle.mass.",
    "vehicle.motor.",
    "vehicle.reference_diameter_m",
    "vehicle.reference_area_m2",
    "vehicle.body_origin_m",
    "vehicle.length_m",
    "vehicle.aerodynamics.reference_point_m",
    "vehicle.recovery.",
)


@dataclass(frozen=True)
class FastRun:
    """A run lowered by the fast path: its scenario (launch site and Earth model for the
    outputs; the aerodynamic coefficients may be the nominal ones, the run's are in
    ``packed``), sampled inputs, packed parameters (RECORD off) and initial state.
    With a gridded weather field ``packed`` is the plan's array, rewritten by the next
    run of the process (``core.params.pack``, ``held``): fly it before the next."""

    scenario: Scenario
    inputs: dict[str, Any]
    packed: np.ndarray
    y0: np.ndarray


@dataclass(frozen=True)
class _Nominal:
    """A base scenario (one per weather source): its data, model, packed parameters."""

    raw: dict[str, Any]
    scenario: Scenario
    #: its packed parameters before the gridded field (``core.params.copy_packed``; all
    #: of them without a field): the field's ~10 MB are not copied for the nominal
    head: np.ndarray
    y0: np.ndarray
    aero: np.ndarray
    #: column of the aerodynamic table of each coefficient name (absent: not in it)
    columns: dict[str, int]
    #: its gridded weather field (``lower``: ``weather.grid_field``'s block; or empty)
    field: np.ndarray


@dataclass
class FastPlan:
    """How each draw of a campaign reaches the packed array.

    ``columns``: (draw index, mode, coefficient name) of each coefficient draw;
    ``relower``: the indices of the other draws, which re-lower, as a drawn thrust
    quadrilateral does; ``nominals``: the lowered base of each weather source."""

    columns: tuple[tuple[int, str, str], ...]
    relower: frozenset[int]
    quadrilateral: bool
    nominals: dict[int, _Nominal | None] = field(default_factory=dict)
    enabled: bool = True
    verified: bool = False
    #: the packed array of the last run and its gridded field (``core.params.pack``)
    held: Held = field(default_factory=dict, repr=False)


_PLANS: dict[str, FastPlan | None] = {}
_PREPARED: dict[str, PreparedCampaign] = {}


def same_preparation(prepared: PreparedCampaign) -> PreparedCampaign:
    """The first copy of ``prepared`` this process saw (same ``key``: the same preparation).
    A local worker receives a pickled copy with every chunk; the plans compare the run's
    data with their nominal's by identity (``mixed``: a table no draw touched is the base's
    own object), so the runs of a copy other than the one the plan was made from would be
    validated and lowered in full, about 0.8 ms a run more for the three-body mission."""
    kept = _PREPARED.get(prepared.key)
    if kept is None:
        if len(_PREPARED) > 8:  # a long-lived process (a Dask worker): the last few
            _PREPARED.pop(next(iter(_PREPARED)))
        kept = _PREPARED[prepared.key] = prepared
    return kept


def remembered_plan(plans: dict[str, Any], prepared: PreparedCampaign, make: Any) -> Any:
    """``make(prepared)``, once per process and campaign, kept in ``plans`` (the last few:
    a long-lived process, a Dask worker, may fly many campaigns)."""
    key = prepared.key
    if key not in plans:
        if len(plans) > 8:
            plans.pop(next(iter(plans)))
        plans[key] = make(prepared)
    return plans[key]


def plan_for(prepared: PreparedCampaign) -> FastPlan | None:
    """The campaign's plan (made once per process and campaign), None if a path is not
    supported or the base is guided."""
    return remembered_plan(_PLANS, prepared, make_plan)


def make_plan(prepared: PreparedCampaign) -> FastPlan | None:
    """The plan of a campaign, or None if some draw cannot be expressed."""
    bases = prepared.weather.bases if prepared.weather is not None else (prepared.base,)
    if any(has_onboard(base) or base.get("stages") for base in bases):
        return None  # guided runs (guided_runs) and staged ones (mission) take the full path
    columns: list[tuple[int, str, str]] = []
    relower: set[int] = set()
    names = bases[0]["vehicle"]["aerodynamics"]["coefficients"]
    for k, (unc, path) in enumerate(prepared.draws):
        name = path.removeprefix(COEFFICIENTS)
        if unc.mode == "sigma":
            return None  # the predicted sigma is added on the full path (sampling)
        if path.startswith(COEFFICIENTS) and name in names and "[" not in name:
            columns.append((k, unc.mode, name))
        elif path in WIND_PSEUDO or path.startswith(RELOWERED):
            relower.add(k)
        else:
            return None
    quad = prepared.campaign.thrust_quadrilateral is not None
    return FastPlan(tuple(columns), frozenset(relower), quad)


def validated_base(
    prepared: PreparedCampaign, source: int
) -> tuple[dict[str, Any], Scenario] | None:
    """(raw, validated scenario) of weather source ``source``'s base, or None if it does
    not validate or fails the pre-flight checks (each run then reports its own problem)."""
    weather = prepared.weather
    raw = weather.bases[source] if weather is not None else prepared.base
    try:
        scenario = validate_scenario(raw, prepared.source)
        check_before_flight(scenario, record=False)
    except (ScenarioError, ScenarioErrors):
        return None
    return raw, scenario


def _nominal(prepared: PreparedCampaign, plan: FastPlan, source: int) -> _Nominal | None:
    """The validated, lowered base of weather source ``source`` (once per plan)."""
    if source not in plan.nominals:
        base = validated_base(prepared, source)
        if base is None:
            plan.nominals[source] = None  # every run reports its own problem
            return None
        raw, scenario = base
        params, y0 = lower(scenario)
        packed = pack(params, plan.held)  # the array the runs then reuse
        packed[L.RECORD] = 0.0
        head = packed[: int(packed[L.OFF_WX])].copy()
        columns = {AERO_COEFFICIENTS[int(i)]: j for j, i in enumerate(params.aero_index)}
        plan.nominals[source] = _Nominal(
            raw, scenario, head, y0, params.aero, columns, params.weather_grid
        )
    return plan.nominals[source]


def fast_run(prepared: PreparedCampaign, run: int) -> FastRun | None:
    """Run ``run`` lowered by the plan, or None: the run takes the full path."""
    plan = plan_for(prepared)
    if plan is None or not plan.enabled:
        return None
    draws = draw_run(prepared, run)
    nominal = _nominal(prepared, plan, draws.source)
    if nominal is None or (plan.quadrilateral and draws.times is None):
        return None
    lowered = _lowered(prepared, plan, nominal, run, draws)
    if lowered is None:
        return None
    result = FastRun(lowered[0], run_inputs(prepared, draws), lowered[1], lowered[2])
    if not plan.verified:
        plan.enabled = plan.verified = _same_as_full(prepared, run, result)
        if not plan.enabled:
            return None
    return result


def _lowered(
    prepared: PreparedCampaign, plan: FastPlan, nominal: _Nominal, run: int, draws: RunDraws
) -> tuple[Scenario, np.ndarray, np.ndarray] | None:
    """(scenario, packed, y0) of a run, or None if a check fails."""
    aero = _aero_table(plan, nominal, draws.values) if plan.columns else None
    if plan.columns and aero is None:
        return None
    if plan.relower or plan.quadrilateral:
        skip = frozenset(k for k, _, _ in plan.columns)
        raw = apply_draws(prepared, run, draws, skip)
        try:
            scenario = Scenario.model_validate(mixed(raw, nominal.raw, nominal.scenario))
        except ValidationError:
            return None
        if launch_problems(scenario):
            return None
        params, y0 = lower(scenario)
        packed = pack(params, plan.held)  # the field's values kept from the last run
        packed[L.RECORD] = 0.0
    else:
        packed = copy_packed(nominal.head, nominal.field, plan.held)
        scenario, y0 = nominal.scenario, nominal.y0
    if aero is not None:
        if int(packed[L.LEN_AERO_ACTIVE]) != nominal.aero.shape[-1]:
            return None  # the re-lowered table has other columns
        off = int(packed[L.OFF_AERO])
        packed[off : off + aero.size] = aero.ravel()
    return scenario, packed, y0


def _aero_table(plan: FastPlan, nominal: _Nominal, values: tuple[float, ...]) -> np.ndarray | None:
    """The nominal aerodynamic table with the plan's coefficient draws (``column_draws``)."""
    return column_draws(plan.columns, nominal.aero, nominal.columns, values)


def column_draws(
    draws: tuple[tuple[int, str, str], ...],
    aero: np.ndarray,
    columns: dict[str, int],
    values: tuple[float, ...],
) -> np.ndarray | None:
    """The aerodynamic table ``aero`` [mach, alpha, beta, active] (``columns``: the column
    of each coefficient name in it) with the coefficient draws (draw index, mode, name)
    applied to their columns in draw order, or None if a column fails a check."""
    ops: list[tuple[int, str, float]] = []
    for k, mode, name in draws:
        x = values[k]
        if not math.isfinite(x):
            return None
        j = columns.get(name, -1)
        if j >= 0:
            ops.append((j, mode, x))
        elif mode != "scale":  # a coefficient out of the table would join it
            return None
        # else: zero times a finite factor stays zero, out of the table
    touched = sorted({j for j, _, _ in ops})
    if not touched:
        return aero
    if len(touched) == len(ops) and all(mode == "scale" for _, mode, _ in ops):
        factors = np.ones(aero.shape[-1])  # x 1.0 leaves a column as it is
        for j, _, x in ops:
            factors[j] = x
        table = aero * factors
    else:
        table = aero.copy()
        for j, mode, x in ops:
            column = table[..., j]
            if mode == "scale":
                column *= x
            elif mode == "offset":
                column += x
            else:
                column[...] = x
    changed = table[..., touched].reshape(-1, len(touched))
    if not np.isfinite(changed).all() or not changed.any(axis=0).all():
        return None
    return None if np.abs(changed).max(initial=0.0) > MAX_COEFFICIENT else table


def mixed(raw: dict[str, Any], base: dict[str, Any], model: BaseModel) -> dict[str, Any]:
    """``raw`` with every table that is the base's own object (no draw touched it:
    ``sampling._set`` copies only along a changed path) replaced by the base's validated
    model, so that validation checks only what changed (and the scenario as a whole);
    an array of tables (``[[stages]]``) item by item."""
    out = dict(raw)
    for key, value in raw.items():
        out[key] = _mixed_value(value, base.get(key), getattr(model, key, None))
    return out


def _mixed_value(value: Any, base: Any, sub: Any) -> Any:
    if isinstance(sub, BaseModel):
        if value is base:
            return sub
        if isinstance(value, dict) and isinstance(base, dict):
            return mixed(value, base, sub)
    elif _same_length_lists(value, base, sub):
        return [_mixed_value(v, b, m) for v, b, m in zip(value, base, sub, strict=True)]
    return value


def _same_length_lists(value: Any, base: Any, sub: Any) -> bool:
    """An array of tables drawn into (``value``), its base data and its models."""
    if not (isinstance(value, list) and isinstance(base, list) and isinstance(sub, list)):
        return False
    return len(value) == len(base) == len(sub) and all(isinstance(m, BaseModel) for m in sub)


def _same_as_full(prepared: PreparedCampaign, run: int, fast: FastRun) -> bool:
    """The full path gives the same packed parameters, initial state and inputs."""
    try:
        scenario, inputs = run_scenario(prepared, run)
        check_before_flight(scenario, record=False)
    except (ScenarioError, ScenarioErrors):
        return False
    params, y0 = lower(scenario)
    packed = pack(params)
    packed[L.RECORD] = 0.0
    return same_bits(packed, fast.packed) and same_bits(y0, fast.y0) and inputs == fast.inputs


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Two float arrays equal bit for bit (NaNs included), without the two byte copies of
    ``a.tobytes() == b.tobytes()`` (~10 MB each with a gridded field)."""
    return a.shape == b.shape and np.array_equal(a.view(np.int64), b.view(np.int64))
