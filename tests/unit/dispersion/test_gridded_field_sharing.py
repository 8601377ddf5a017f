"""A campaign's runs in gridded weather along the trajectory share the packed field
(``core.params.pack`` with a ``held`` memo: ``dispersion.fast_runs``, ``geometry_runs``,
``runner.fly_run``; ``core.params.pack_reusing``: ``mission.fast_runs``): the field's
~5-10 MB are copied once per process, not once per run.

Independent reference: the same campaign with the sharing turned off (every run packed
afresh, as before), whose results must be equal bit for bit, on one worker and on two;
and each run's packed array against a fresh ``lower`` + ``pack`` of its full-path
scenario (``sampling.run_scenario``)."""

from __future__ import annotations

import shutil
from typing import Any

import numpy as np
import pandas as pd
import pytest
import tomli_w
from tests.conftest import REPO
from tests.unit.weather.weather_helpers import DATA

from sixdof.config.load import read_toml
from sixdof.core import layout as L
from sixdof.core import params as params_module
from sixdof.core.params import pack
from sixdof.dispersion import fast_runs
from sixdof.dispersion.runner import run_campaign
from sixdof.dispersion.sampling import load_campaign, run_scenario
from sixdof.lower import lower

GFS = DATA / "gfs_2011-10-08T00_f072_2p5deg_levels.grib2"
ROCKET = REPO / "examples" / "generic_122mm" / "scenario.toml"
EXAMPLE = REPO / "examples" / "two_stage"
SOUNDING = """[atmosphere]            # temperature, pressure, humidity and wind of the sounding
file = "../../tests/data/weather/wyoming_72681_BOI_2010-12-09T12.html"
format = "wyoming"
"""
STATION = "altitude_m = 874.0      # the station's elevation (the sounding's surface level)"
RELOWERED = [  # a mass and a launcher draw: every run is lowered again
    {"path": "vehicle.mass.propellant_kg", "mode": "scale", "sigma": 0.01},
    {"path": "launch.elevation_deg", "mode": "offset", "sigma": 0.5},
]
COEFFICIENT = [  # a coefficient draw alone: the nominal's packed array, one column changed
    {"path": "vehicle.aerodynamics.coefficients.cx0", "mode": "scale", "sigma": 0.03},
]
SITE_DRAWS = [  # the launch site: the field stays the one built around the nominal site
    {"path": "launch.latitude_deg", "mode": "offset", "sigma": 0.2},
    {"path": "launch.longitude_deg", "mode": "offset", "sigma": 0.2},
]


def _campaign(tmp_path, draws: list[dict[str, Any]], runs: int = 8) -> Any:
    """The 122 mm rocket at 40 N, 100 W in the GFS sample's gridded weather (its wind)."""
    raw = read_toml(ROCKET)
    raw["launch"].update(latitude_deg=40.0, longitude_deg=-100.0, altitude_m=900.0)
    raw["simulation"]["max_time_s"] = 200.0
    raw["atmosphere"] = {"file": str(GFS), "format": "grib", "time": "2011-10-11T00"}
    del raw["wind"]
    raw["vehicle"]["motor"]["file"] = str(ROCKET.parent / raw["vehicle"]["motor"]["file"])
    (tmp_path / "rocket.toml").write_text(tomli_w.dumps(raw))
    campaign = {"scenario": "rocket.toml", "seed": 4, "runs": runs, "chunk_size": 2}
    (tmp_path / "campaign.toml").write_text(tomli_w.dumps({**campaign, "uncertainty": draws}))
    prepared = load_campaign(tmp_path / "campaign.toml")
    assert prepared.base["atmosphere"]["grid"] is not None
    return prepared


def _no_sharing(monkeypatch) -> None:
    """Every pack allocates afresh (the forked workers inherit the patch)."""
    from sixdof.mission import fast_runs as staged

    monkeypatch.setattr(params_module, "shared_array", lambda held, field, size: None)
    monkeypatch.setattr(staged, "pack_reusing", lambda params, reused: pack(params))
    fast_runs._PLANS.clear()


@pytest.mark.parametrize("draws", [RELOWERED, COEFFICIENT], ids=["relowered", "coefficient"])
def test_shared_field_gives_the_same_campaign_bit_for_bit(tmp_path, monkeypatch, draws) -> None:
    prepared = _campaign(tmp_path, draws)
    shared = {w: run_campaign(prepared, tmp_path / f"shared{w}", workers=w) for w in (1, 2)}
    _no_sharing(monkeypatch)
    fresh = {w: run_campaign(prepared, tmp_path / f"fresh{w}", workers=w) for w in (1, 2)}
    assert (fresh[1]["status"] == "ok").all()
    for w in (1, 2):
        pd.testing.assert_frame_equal(shared[w], fresh[1], check_exact=True)
        pd.testing.assert_frame_equal(fresh[w], fresh[1], check_exact=True)


@pytest.mark.parametrize("draws", [RELOWERED, COEFFICIENT, SITE_DRAWS], ids=["mass", "cx0", "site"])
def test_each_run_packs_as_its_full_path_scenario(tmp_path, draws) -> None:
    """The fast path's array (the field kept from the run before) is, run after run, the
    one a fresh lower + pack of the run's own scenario gives; and it is the same array
    each run (the field is not copied again)."""
    prepared = _campaign(tmp_path, draws, runs=5)
    fast_runs._PLANS.clear()
    arrays = []
    for run in range(5):
        fast = fast_runs.fast_run(prepared, run)
        assert fast is not None
        params, y0 = lower(run_scenario(prepared, run)[0])
        want = pack(params)
        want[L.RECORD] = 0.0
        assert fast.packed.tobytes() == want.tobytes()
        assert fast.y0.tobytes() == y0.tobytes()
        arrays.append(fast.packed)
    assert all(a is arrays[0] for a in arrays)


def _gridded_params(tmp_path) -> Any:
    prepared = _campaign(tmp_path, RELOWERED, runs=1)
    return lower(run_scenario(prepared, 0)[0])[0]


def test_a_changed_field_is_not_taken_from_the_memo(tmp_path) -> None:
    """A field of the same size but other values (another object), or the same field
    behind blocks of another size, is written afresh: never a stale field."""
    params = _gridded_params(tmp_path)
    held: params_module.Held = {}
    first = pack(params, held)
    other = params.weather_grid.copy()
    other[-100:] += 1.0  # the last column's values: same size, other content
    changed = params._replace(weather_grid=other)
    second = pack(changed, held)
    assert second is not first
    assert second.tobytes() == pack(changed).tobytes()
    longer = params._replace(tstops=np.append(params.tstops, 1e9))  # same field, moved
    third = pack(longer, held)
    assert third.tobytes() == pack(longer).tobytes()
    assert pack(params, {}).tobytes() == pack(params).tobytes()


def test_same_field_reuses_the_array_and_rewrites_the_rest(tmp_path) -> None:
    """With the same field object the held array is reused and every value before the
    field is written again (a flight's writes into the array do not carry over)."""
    params = _gridded_params(tmp_path)
    held: params_module.Held = {}
    first = pack(params, held)
    end = int(first[L.OFF_WX])
    first[:end] = -1.0  # what a flight and a run's later edits could leave behind
    second = pack(params, held)
    assert second is first
    assert second.tobytes() == pack(params).tobytes()
    head = pack(params)[:end]  # what a plan's nominal keeps (no copy of the field)
    copied = params_module.copy_packed(head, params.weather_grid, held)
    assert copied is first and copied.tobytes() == pack(params).tobytes()
    fresh = params_module.copy_packed(head, params.weather_grid, {})
    assert fresh is not first and fresh.tobytes() == pack(params).tobytes()


STAGED = [  # draws of the staged fast path (mission.fast_runs): a mass and the launcher
    {"path": "stages[1].mass.cg_initial_m", "sigma": 0.01},
    {"path": "launch.elevation_deg", "sigma": 0.5},
]


def _staged_campaign(tmp_path) -> Any:
    """The three-body mission example in the GFS sample's field at 40 N, 100 W."""
    text = (EXAMPLE / "mission_scenario.toml").read_text()
    assert SOUNDING in text and STATION in text
    grib = f'[atmosphere]\nfile = "{GFS}"\nformat = "grib"\ntime = "2011-10-11T00"\n'
    text = text.replace(SOUNDING, grib).replace(
        STATION, "latitude_deg = 40.0\nlongitude_deg = -100.0\naltitude_m = 900.0"
    )
    for motor in EXAMPLE.glob("*_motor.csv"):
        shutil.copy(motor, tmp_path)
    (tmp_path / "mission.toml").write_text(text)
    campaign = {"scenario": "mission.toml", "seed": 2, "runs": 4, "chunk_size": 2}
    (tmp_path / "campaign.toml").write_text(tomli_w.dumps({**campaign, "uncertainty": STAGED}))
    prepared = load_campaign(tmp_path / "campaign.toml")
    assert prepared.base["atmosphere"]["grid"] is not None
    return prepared


def _shared_equals_fresh(prepared: Any, plans: Any, tmp_path, monkeypatch) -> tuple[Any, int]:
    """The campaign with the field shared (1 and 2 workers) equals it packed afresh, bit for
    bit; returns the fast path's verified, enabled plan (``plans``: its module; None for
    guided runs, which have none) of the shared runs, and how many packs of the one-worker
    campaign reused the array kept from the run before (``core.params.shared_array``)."""
    reused: list[bool] = []
    share = params_module.shared_array

    def counted(held: Any, field: Any, size: int) -> Any:
        kept = share(held, field, size)
        reused.append(kept is not None)
        return kept

    monkeypatch.setattr(params_module, "shared_array", counted)
    if plans is not None:
        plans._PLANS.clear()
    shared = {w: run_campaign(prepared, tmp_path / f"shared{w}", workers=w) for w in (1, 2)}
    plan = None
    if plans is not None:
        plan = plans.plan_for(prepared)
        assert plan is not None and plan.verified and plan.enabled
    _no_sharing(monkeypatch)
    if plans is not None:
        plans._PLANS.clear()
    fresh = run_campaign(prepared, tmp_path / "fresh", workers=1)
    assert (fresh["status"] == "ok").all(), fresh["reason"].tolist()
    for w in (1, 2):
        pd.testing.assert_frame_equal(shared[w], fresh, check_exact=True)
    return plan, sum(reused)


def test_staged_runs_share_the_field_per_body_bit_for_bit(tmp_path, monkeypatch) -> None:
    """Every body of a staged run has its own kept array (they fly in one run), and the
    campaign equals the one packed afresh, on one worker and on two."""
    from sixdof.mission import fast_runs as staged

    plan, _ = _shared_equals_fresh(_staged_campaign(tmp_path), staged, tmp_path, monkeypatch)
    assert list(plan.held) == [0]  # one weather source: one set of kept arrays
    held = plan.held[0]
    assert len(held) == 5  # the stack, then two stacks or bodies per separation
    assert len({id(array) for h in held for array, _ in h.values()}) == 5


def test_geometry_runs_share_the_field_bit_for_bit(tmp_path, monkeypatch) -> None:
    """A campaign drawing the fin span (``dispersion.geometry_runs``) in the GFS field."""
    from tests.unit.design.test_geometry_scenario import SCENARIO

    from sixdof.dispersion import geometry_runs

    site = "[launch]\nlatitude_deg = 40.0\nlongitude_deg = -100.0\naltitude_m = 900.0\n"
    grib = f'[atmosphere]\nfile = "{GFS}"\nformat = "grib"\ntime = "2011-10-11T00"\n'
    text = SCENARIO.replace("[launch]\n", site).replace("[vehicle]\n", grib + "[vehicle]\n")
    (tmp_path / "rocket.toml").write_text(text)
    draws = [{"path": "vehicle.geometry.fins[0].span_m", "mode": "scale", "sigma": 0.02}]
    campaign = {"scenario": "rocket.toml", "seed": 6, "runs": 6, "chunk_size": 2}
    (tmp_path / "campaign.toml").write_text(tomli_w.dumps({**campaign, "uncertainty": draws}))
    prepared = load_campaign(tmp_path / "campaign.toml")
    assert prepared.geometry is not None and prepared.base["atmosphere"]["grid"] is not None
    plan, _ = _shared_equals_fresh(prepared, geometry_runs, tmp_path, monkeypatch)
    assert len(plan.held) == 1


def test_guided_runs_share_the_field_bit_for_bit(tmp_path, monkeypatch) -> None:
    """A guided campaign (seed 001's mPNG rocket, its thrusters and IMU; the full path of
    ``runner.fly_guided_run``) in the GFS field: every run but a chunk's first reuses the
    array of the run before, and the campaign equals the one packed afresh, on one worker
    and on two."""
    import sys

    sys.path.insert(0, str(REPO / "examples" / "generic_122mm" / "guided"))
    import table2

    raw = table2.raw_scenario("mpng", "truth", {})
    raw["launch"].update(latitude_deg=40.0, longitude_deg=-100.0, altitude_m=900.0)
    raw["simulation"]["max_time_s"] = 200.0
    raw["atmosphere"] = {"file": str(GFS), "format": "grib", "time": "2011-10-11T00"}
    raw.pop("wind", None)
    (tmp_path / "guided.toml").write_text(tomli_w.dumps(raw))
    draws = [
        {"path": "launch.yaw_offset_deg", "sigma": 1.0},
        {"path": "guidance.gamma_t_deg", "sigma": 0.3},
    ]
    campaign = {"scenario": "guided.toml", "seed": 5, "runs": 4, "chunk_size": 2}
    (tmp_path / "campaign.toml").write_text(tomli_w.dumps({**campaign, "uncertainty": draws}))
    prepared = load_campaign(tmp_path / "campaign.toml")
    assert prepared.base["atmosphere"]["grid"] is not None and prepared.base["guidance"]
    _, reused = _shared_equals_fresh(prepared, None, tmp_path, monkeypatch)
    assert reused >= 2  # runs 1 and 3 of the one-worker campaign (two chunks of two)


def test_each_thread_keeps_its_own_array(tmp_path) -> None:
    """Runs packed in two threads of one process (a Dask worker with several) never
    share an array: each thread's is its own, and reused only by that thread."""
    import threading

    params = _gridded_params(tmp_path)
    held: params_module.Held = {}
    mine = pack(params, held)
    theirs: list[np.ndarray] = []
    thread = threading.Thread(target=lambda: theirs.append(pack(params, held)))
    thread.start()
    thread.join()
    assert theirs[0] is not mine and len(held) == 2
    assert pack(params, held) is mine
    assert theirs[0].tobytes() == mine.tobytes() == pack(params).tobytes()


def _retained_bytes(prepared: Any, out) -> int:
    """Bytes still allocated (tracemalloc) after the campaign ``prepared`` flew on one
    worker, its plans made afresh (as a worker's first campaign) after a warm-up run."""
    import gc
    import tracemalloc

    run_campaign(prepared, out / "warm", workers=1)  # the field built, the loop loaded
    fast_runs._PLANS.clear()
    gc.collect()
    tracemalloc.start()
    try:
        start = tracemalloc.get_traced_memory()[0]
        run_campaign(prepared, out / "measured", workers=1)
        gc.collect()
        return tracemalloc.get_traced_memory()[0] - start
    finally:
        tracemalloc.stop()


@pytest.mark.parametrize(
    "draws",
    [RELOWERED, COEFFICIENT, [{"path": f"{COEFFICIENT[0]['path']}[3]", "sigma": 0.03}]],
    ids=["relowered", "coefficient", "full-path"],
)
def test_a_campaign_keeps_at_most_one_copy_of_the_field(tmp_path, draws) -> None:
    """After a campaign a worker holds the field's values once, in the array its plan
    reuses (none when no plan expresses the draws: one point of a coefficient's table
    takes the full path), not a second copy in the plan's nominal or in the full path's
    memo (each was ~10 MB for a real ERA5 field). Measured by tracemalloc: what the
    campaign left allocated, against the field's size (the plans' other tables are
    ~0.1 MB)."""
    from sixdof.dispersion import runner

    prepared = _campaign(tmp_path, draws, runs=4)
    field = lower(run_scenario(prepared, 0)[0])[0].weather_grid.nbytes
    retained = _retained_bytes(prepared, tmp_path)
    plan = fast_runs.plan_for(prepared)
    copies = 0 if plan is None else 1
    assert runner._FULL_PATH_FIELD == {}
    assert copies * field <= retained < (copies + 0.5) * field, (retained, field)
