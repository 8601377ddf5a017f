"""A local worker receives a pickled copy of the campaign with every chunk. The fast
plans compare a run's data with their nominal's by identity (a table no draw touched is
the base's own object, validated and lowered once), so a copy must be flown as the
preparation the plan was made from (``fast_runs.same_preparation``): before, every chunk
after a worker's first was validated and lowered in full (same results, 0.8 ms a run
more for the three-body mission)."""

from __future__ import annotations

import pickle
from pathlib import Path

import pandas as pd

from sixdof.dispersion.runner import run_chunk
from sixdof.dispersion.sampling import load_campaign
from sixdof.mission import fast_runs

REPO = Path(__file__).resolve().parents[3]
CAMPAIGN = REPO / "examples" / "two_stage" / "mission_campaign.toml"


def test_a_copy_of_the_campaign_reuses_the_plans_tables() -> None:
    prepared = load_campaign(CAMPAIGN)
    first = run_chunk(prepared, 0)  # 20 runs: every one of the four soundings drawn
    assert first["weather.source"].nunique() == 4
    plan = fast_runs.plan_for(prepared)
    assert plan is not None and plan.enabled
    lowered = set(plan.memo)  # the tables lowered so far, by the ids of their models
    copy = pickle.loads(pickle.dumps(prepared))
    from_copy = run_chunk(copy, 1)
    assert set(plan.memo) == lowered  # no table validated or lowered anew
    pd.testing.assert_frame_equal(from_copy, run_chunk(prepared, 1))
