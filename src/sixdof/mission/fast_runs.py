"""Staged campaign runs without validating and lowering every body from scratch.

The full path of a staged run (``sampling.run_scenario``, then ``mission.fly_mission``)
validates the whole perturbed scenario (every stage, its tables, the stack checks), then
lowers and packs each of the five or so bodies (the stacks, the spent stages, the top
stage) from nothing: about 4 ms a run, as much as the flights. This module gives the same
packed parameters of every body, bit for bit, and so the same results, with less work,
from a plan made once per worker process and campaign (and per weather source):

* **aerodynamic coefficients of a stage's table** (``stages[i].aerodynamics`` or
  ``stages[i].stack_aerodynamics``, ``.coefficients.NAME``, whole coefficients) are not
  applied to the scenario: each body whose table it is gets the nominal table with that
  column scaled, offset or replaced (``dispersion.fast_runs.column_draws``: the same float
  operation per element as on the values, and the checks of the models and preflight);
* **the other draws** are applied to the base data as on the full path and validated
  with every table no draw touched passed as the base's validated model
  (``dispersion.fast_runs.mixed``, stage by stage), so exactly the validators of the
  changed tables and of the scenario (the stack checks included) run;
* **each body** is lowered with a memo (``lower``'s ``memo``): the aerodynamic and wind
  tables of a model object already lowered (the base's, in every run) are reused, the
  rest (scalars, thrust curve at the run's ignition time, recovery block) computed as
  on the full path. The separation state hand-off is ``fly_mission``'s own.

Whatever the plan cannot express (a geometry draw, an invalid sample, a coefficient drawn
out of its table) returns None and the run takes the full path, which also gives the
failed run's reason text. The first run a plan accepts is also flown by the full path and
every body's packed parameters and the result row are compared bit for bit; a difference
turns the plan off for the campaign.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pydantic import ValidationError

from sixdof.config.models import AERO_COEFFICIENTS, Scenario
from sixdof.config.preflight import check_before_flight, launch_problems
from sixdof.core.params import Reused, pack_reusing
from sixdof.dispersion.fast_runs import column_draws, mixed, remembered_plan, validated_base
from sixdof.dispersion.sampling import PreparedCampaign, apply_draws, draw_run, run_inputs
from sixdof.errors import ScenarioError, ScenarioErrors
from sixdof.lower import lower

#: ``stages[i].(stack_)aerodynamics.coefficients.NAME``: a column of that table.
_COLUMN = re.compile(r"stages\[(\d+)\]\.(aerodynamics|stack_aerodynamics)\.coefficients\.(\w+)")

#: (stage index, table attribute) -> the (draw index, mode, name) of its column draws
Tables = dict[tuple[int, str], tuple[tuple[int, str, str], ...]]


@dataclass(frozen=True)
class _Nominal:
    """A staged base scenario (one per weather source): its data and validated model."""

    raw: dict[str, Any]
    scenario: Scenario


@dataclass
class StagedPlan:
    """How each draw of a staged campaign reaches the bodies' packed arrays: ``tables``
    the column draws of each stage table, ``skip`` their draw indices (not applied to
    the scenario), ``memo`` the lowering memo of this process."""

    tables: Tables
    skip: frozenset[int]
    nominals: dict[int, _Nominal | None] = field(default_factory=dict)
    memo: dict[Any, Any] = field(default_factory=dict)
    enabled: bool = True
    verified: bool = False
    #: per weather source, per body lowered in a run (in order), its last packed array and
    #: the blocks in it (``core.params.pack_reusing``): a run's bodies are alive together,
    #: so one memo each; per source, so that a run does not copy again the atmosphere
    #: table (36 400 values) of the run before's sounding (``held_for``)
    held: dict[int, list[Reused]] = field(default_factory=dict, repr=False)

    def held_for(self, source: int) -> list[Reused]:
        """The packed-array memos of weather source ``source``'s runs; past
        ``HELD_BYTES`` held, the sources not yet seen share one (key -1)."""
        if source not in self.held:
            size = sum(
                a.nbytes for memos in self.held.values() for m in memos for a, _ in m.values()
            )
            if size > HELD_BYTES:
                return self.held.setdefault(-1, [])
            self.held[source] = []
        return self.held[source]


#: Bytes of packed arrays a staged plan keeps per process beyond the first weather
#: source's (``StagedPlan.held_for``): a few soundings' atmosphere tables, not as many
#: gridded fields (~10 MB each).
HELD_BYTES = 64e6


class _Unexpressed(Exception):
    """A body's table fails a check of its column draws: the run takes the full path."""


_PLANS: dict[str, StagedPlan | None] = {}


def plan_for(prepared: PreparedCampaign) -> StagedPlan | None:
    """The staged campaign's plan (once per process and campaign), None if it has none."""
    return remembered_plan(_PLANS, prepared, make_plan)


def make_plan(prepared: PreparedCampaign) -> StagedPlan | None:
    """The plan of a staged campaign, or None (not staged, or a geometry draw)."""
    if not prepared.base.get("stages") or prepared.geometry is not None:
        return None
    stages = prepared.base["stages"]
    tables: dict[tuple[int, str], list[tuple[int, str, str]]] = {}
    for k, (unc, path) in enumerate(prepared.draws):
        match = _COLUMN.fullmatch(path)
        if match is None:
            continue
        i, table, name = int(match[1]), match[2], match[3]
        given = stages[i].get(table) if i < len(stages) else None
        if given is not None and name in given["coefficients"] and name in AERO_COEFFICIENTS:
            tables.setdefault((i, table), []).append((k, unc.mode, name))
    skip = frozenset(k for draws in tables.values() for k, _, _ in draws)
    return StagedPlan({key: tuple(v) for key, v in tables.items()}, skip)


def _nominal(prepared: PreparedCampaign, plan: StagedPlan, source: int) -> _Nominal | None:
    """The validated base of weather source ``source`` (once per plan)."""
    if source not in plan.nominals:
        base = validated_base(prepared, source)
        plan.nominals[source] = None if base is None else _Nominal(*base)
    return plan.nominals[source]


def fast_staged_row(prepared: PreparedCampaign, run: int) -> dict[str, Any] | None:
    """The result-row entries of staged run ``run`` (sampled inputs, status, outputs:
    ``mission.campaign.fly_staged_run``'s), or None: the run takes the full path."""
    plan = plan_for(prepared)
    if plan is None or not plan.enabled:
        return None
    draws = draw_run(prepared, run)
    nominal = _nominal(prepared, plan, draws.source)
    if nominal is None:
        return None
    scenario = _run_scenario(prepared, plan, nominal, run, draws)
    if scenario is None:
        return None
    tables = _drawn_tables(scenario, plan.tables)
    lowering = BodyLowering(plan.memo, tables, draws.values, plan.held_for(draws.source))
    try:
        row, segments = _fly(scenario, lowering)
    except _Unexpressed:
        return None
    row = {**run_inputs(prepared, draws), **row}
    if not plan.verified:
        plan.enabled = plan.verified = _same_as_full(prepared, run, row, segments)
        if not plan.enabled:
            return None
    return row


def _run_scenario(
    prepared: PreparedCampaign, plan: StagedPlan, nominal: _Nominal, run: int, draws: Any
) -> Scenario | None:
    """The run's validated scenario without its column draws, or None if invalid."""
    try:
        raw = apply_draws(prepared, run, draws, plan.skip)
    except ScenarioError:  # no admissible thrust quadrilateral
        return None
    if raw is nominal.raw:  # only column draws: the base itself
        return nominal.scenario
    try:
        scenario = Scenario.model_validate(mixed(raw, nominal.raw, nominal.scenario))
    except ValidationError:
        return None
    return None if launch_problems(scenario) else scenario


def _drawn_tables(scenario: Scenario, tables: Tables) -> dict[int, tuple[Any, tuple]]:
    """id(aerodynamics model) -> (the model, its column draws) of the run's stage tables."""
    stages = scenario.stages
    assert stages is not None
    out: dict[int, tuple[Any, tuple]] = {}
    for (i, attr), column_draws_ in tables.items():
        model = getattr(stages[i], attr)
        out[id(model)] = (model, column_draws_)
    return out


@dataclass
class BodyLowering:
    """``mission.flight.Lowering`` of one run: ``lower`` with the plan's memo, then the
    run's column draws on the aerodynamic table of each body whose table they perturb;
    the k-th body's array packed into the one of the run before, ``held[k]``, without
    copying again the tables that are the same objects (``core.params.pack_reusing``)."""

    memo: dict[Any, Any]
    drawn: dict[int, tuple[Any, tuple]]
    values: tuple[float, ...]
    #: the plan's memos of the packed arrays, the k-th for the run's k-th body
    held: list[Reused] = field(default_factory=list)
    lowered: int = 0

    def __call__(self, body: Scenario) -> tuple[np.ndarray, np.ndarray]:
        params, y0 = lower(body, memo=self.memo)
        aero_model = body.vehicle.aerodynamics
        hit = self.drawn.get(id(aero_model))
        if hit is not None and hit[0] is aero_model:
            names = [AERO_COEFFICIENTS[int(i)] for i in params.aero_index]
            columns = {name: j for j, name in enumerate(names)}
            table = column_draws(hit[1], params.aero, columns, self.values)
            if table is None:
                raise _Unexpressed
            params = params._replace(aero=table)
        if self.lowered == len(self.held):
            self.held.append({})
        self.lowered += 1
        return pack_reusing(params, self.held[self.lowered - 1]), y0


def _fly(scenario: Scenario, lowering: BodyLowering) -> tuple[dict[str, Any], list[Any]]:
    from sixdof.mission.campaign import staged_row
    from sixdof.mission.flight import fly_mission

    mission = fly_mission(scenario, record=False, lowering=lowering)
    return staged_row(mission), mission.segments


def _same_as_full(
    prepared: PreparedCampaign, run: int, row: dict[str, Any], segments: list[Any]
) -> bool:
    """The full path gives the same packed parameters of every body and the same row."""
    from sixdof.dispersion.sampling import run_scenario
    from sixdof.mission.campaign import staged_row
    from sixdof.mission.flight import fly_mission

    try:
        scenario, inputs = run_scenario(prepared, run)
        check_before_flight(scenario, record=False)
    except (ScenarioError, ScenarioErrors):
        return False
    mission = fly_mission(scenario, record=False)
    full = {**inputs, **staged_row(mission)}
    return (
        len(mission.segments) == len(segments)
        and all(
            same_bits(a.packed, b.packed) and a.t0 == b.t0
            for a, b in zip(mission.segments, segments, strict=False)
        )
        and same_row(full, row)
    )


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two arrays hold the same bytes (NaN equal to itself, 0.0 not -0.0: as
    ``a.tobytes() == b.tobytes()``), compared in place through 8-byte integer views of
    their buffers: no copy (a packed array with a gridded field is ~10 MB)."""
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    if a.nbytes % 8 or not (a.flags.c_contiguous and b.flags.c_contiguous):
        return a.tobytes() == b.tobytes()
    return a.data.cast("B").cast("Q") == b.data.cast("B").cast("Q")


def same_row(a: dict[str, Any], b: dict[str, Any]) -> bool:
    """Equal rows, NaN equal to NaN (a body without a canopy has no landing speed)."""

    def same(x: Any, y: Any) -> bool:
        if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
            return True
        return bool(x == y)

    return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
