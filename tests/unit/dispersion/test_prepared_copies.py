"""A local worker receives a pickled copy of the campaign with every chunk. The fast
plans compare a run's data with their nominal's by identity (a table no draw touched is
the base's own object, validated and lowered once), so a copy must be flown as the
preparation the plan was made from (``fast_runs.same_preparation``): before, every chunk
after a worker's first was validated and lowered in full (same results, 0.8 ms a run
more for the three-body mission)."""

from __future__ import annotations

import dataclasses
import pickle
from pathlib import Path
from typing import Any

import pandas as pd
import pytest

from sixdof.core import layout as L
from sixdof.dispersion.runner import run_chunk
from sixdof.dispersion.sampling import PreparedCampaign, load_campaign
from sixdof.mission import fast_runs

REPO = Path(__file__).resolve().parents[3]
CAMPAIGN = REPO / "examples" / "two_stage" / "mission_campaign.toml"


def _prepared() -> PreparedCampaign:
    """The example's campaign in 20-run chunks (it has ``chunk_size = "auto"``)."""
    return dataclasses.replace(load_campaign(CAMPAIGN), chunks=20)


def test_a_copy_of_the_campaign_reuses_the_plans_tables() -> None:
    prepared = _prepared()
    first = run_chunk(prepared, 0)  # 20 runs: every one of the four soundings drawn
    assert first["weather.source"].nunique() == 4
    plan = fast_runs.plan_for(prepared)
    assert plan is not None and plan.enabled
    lowered = set(plan.memo)  # the tables lowered so far, by the ids of their models
    copy = pickle.loads(pickle.dumps(prepared))
    from_copy = run_chunk(copy, 1)
    assert set(plan.memo) == lowered  # no table validated or lowered anew
    pd.testing.assert_frame_equal(from_copy, run_chunk(prepared, 1))


def test_each_sounding_keeps_its_packed_arrays(monkeypatch: pytest.MonkeyPatch) -> None:
    """A staged plan keeps every body's packed array per weather source: a run packs into
    the array of its own sounding's last run and does not copy the atmosphere table again
    (36 400 values; the run before may have flown another sounding)."""
    from sixdof.core import params

    prepared = _prepared()
    run_chunk(prepared, 0)  # every sounding flown, every array made
    plan = fast_runs.plan_for(prepared)
    assert plan is not None and plan.enabled and sorted(plan.held) == [0, 1, 2, 3]
    atmosphere = [k for k, (off, _, _) in enumerate(params._blocks(_any_params()))
                  if off == L.OFF_ATMOS][0]  # fmt: skip
    copied: list[bool] = []
    write = params._write

    def recorded(p: Any, blocks: Any, packed: Any, same: tuple[bool, ...]) -> None:
        copied.append(not same[atmosphere])
        write(p, blocks, packed, same)

    monkeypatch.setattr(params, "_write", recorded)
    frame = run_chunk(prepared, 1)
    assert frame["weather.source"].nunique() > 1 and len(copied) == 5 * len(frame)
    assert not any(copied)


def _any_params() -> Any:
    from sixdof.config.load import load_scenario
    from sixdof.lower import lower

    return lower(load_scenario(CAMPAIGN.parent / "mission_scenario.toml"))[0]
