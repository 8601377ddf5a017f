"""Campaigns: reproducible per (seed, run), resumable without loss or duplicates, failed
runs recorded, impossible specifications rejected before any run, Dask cluster runner."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
import tomli_w

from sixdof.dispersion.runner import ResultStore, run_campaign, run_chunk
from sixdof.dispersion.sampling import load_campaign, sample_run
from sixdof.errors import ScenarioError, ScenarioErrors

RUNS = 12


def _write(directory: Path, rocket: dict[str, Any], **campaign: Any) -> Path:
    (directory / "rocket.toml").write_text(tomli_w.dumps(rocket), encoding="utf-8")
    spec = {
        "name": "test",
        "scenario": "rocket.toml",
        "seed": 7,
        "runs": RUNS,
        "chunk_size": 4,
        **campaign,
    }
    path = directory / "campaign.toml"
    path.write_text(tomli_w.dumps(spec), encoding="utf-8")
    return path


UNCERTAIN = [
    {"path": "launch.elevation_deg", "sigma": 1.0},
    {"path": "vehicle.aerodynamics.coefficients.*", "mode": "scale", "sigma": 0.1},
    {"path": "vehicle.mass.initial_kg", "distribution": "uniform", "min": -0.2, "max": 0.2},
    {
        "path": "launch.body_rates_deg_s[1]",
        "distribution": "truncated_normal",
        "sigma": 2.0,
        "min": -3.0,
        "max": 3.0,
    },
]


@pytest.fixture
def campaign(tmp_path: Path, rocket_dict: dict[str, Any]) -> Path:
    return _write(tmp_path, rocket_dict, uncertainty=UNCERTAIN)


def _frame(results: pd.DataFrame) -> pd.DataFrame:
    return results.sort_values("run", ignore_index=True)


def test_inputs_depend_only_on_seed_and_run(campaign: Path) -> None:
    prepared = load_campaign(campaign)
    _, first = sample_run(prepared, 5)
    for other in (0, 11, 3):
        sample_run(prepared, other)
    _, again = sample_run(prepared, 5)
    assert first == again
    _, different = sample_run(prepared, 6)
    assert first != different
    # the truncated normal stays within its bounds
    assert -3.0 <= first["launch.body_rates_deg_s[1]"] <= 3.0


def test_same_results_whatever_the_workers_and_chunks(campaign: Path, tmp_path: Path) -> None:
    prepared = load_campaign(campaign)
    serial = run_campaign(prepared, tmp_path / "serial", workers=1)
    parallel = run_campaign(prepared, tmp_path / "parallel", workers=2)
    pd.testing.assert_frame_equal(_frame(serial), _frame(parallel), check_exact=True)
    rechunked = load_campaign(campaign)
    rechunked = type(rechunked)(
        rechunked.campaign.model_copy(update={"chunk_size": 5}),
        rechunked.source,
        rechunked.base,
        rechunked.draws,
    )
    pd.testing.assert_frame_equal(
        _frame(serial), _frame(run_campaign(rechunked, tmp_path / "c5")), check_exact=True
    )
    assert len(serial) == RUNS and list(serial["run"]) == list(range(RUNS))
    assert (serial["status"] == "ok").all()
    assert serial["impact_x_m"].std() > 0.0  # the draws do perturb the flights


@pytest.mark.parametrize("workers", [1, 2])
def test_results_merged_in_memory_are_the_chunk_files(
    campaign: Path, tmp_path: Path, workers: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The chunks a campaign flies are merged from memory (their files are not read back):
    the same table, values and types, as reading every chunk file."""
    prepared = load_campaign(campaign)
    read: list[Path] = []
    reader = pd.read_parquet
    monkeypatch.setattr(pd, "read_parquet", lambda path, **kw: read.append(path) or reader(path))
    merged = run_campaign(prepared, tmp_path / "out", workers=workers)
    assert read == []
    monkeypatch.undo()
    from_files = ResultStore(tmp_path / "out", prepared).collect()
    pd.testing.assert_frame_equal(merged, from_files, check_exact=True)
    assert len(merged) == RUNS


def test_resume_completes_without_rerunning_or_duplicating(campaign: Path, tmp_path: Path) -> None:
    prepared = load_campaign(campaign)
    out = tmp_path / "out"
    full = run_campaign(prepared, tmp_path / "full", workers=1)
    store = ResultStore(out, prepared)
    store.open(resume=False)
    store.write(1, run_chunk(prepared, 1))  # as if killed after one chunk finished
    (store.chunk_dir / "chunk-000002.tmp").write_bytes(b"partial")  # a chunk in flight
    before = store.path(1).stat().st_mtime_ns
    with pytest.raises(ScenarioError, match="--resume"):
        run_campaign(prepared, out, workers=1)
    resumed = run_campaign(prepared, out, workers=1, resume=True)
    assert store.path(1).stat().st_mtime_ns == before  # the finished chunk was not rerun
    assert resumed["run"].is_unique
    pd.testing.assert_frame_equal(_frame(full), _frame(resumed), check_exact=True)


def test_failed_run_is_recorded_and_campaign_goes_on(
    tmp_path: Path, rocket_dict: dict[str, Any]
) -> None:
    # A mass offset that makes some runs' propellant exceed the mass: invalid inputs.
    path = _write(
        tmp_path,
        rocket_dict,
        uncertainty=[
            {"path": "vehicle.mass.initial_kg", "distribution": "uniform", "min": -9.5, "max": 0.0}
        ],
    )
    results = run_campaign(load_campaign(path), tmp_path / "out", workers=1)
    failed = results[results["status"] == "failed"]
    assert len(results) == RUNS and 0 < len(failed) < RUNS
    assert failed["reason"].str.contains("propellant_kg").all()
    assert np.isnan(failed["impact_x_m"]).all()


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ({"uncertainty": [{"path": "vehicle.mass.wet_kg", "sigma": 1.0}]}, "no such parameter"),
        ({"uncertainty": [{"path": "launch.elevation_deg", "sigma": -1.0}]}, "sigma"),
        (
            {
                "uncertainty": [
                    {
                        "path": "launch.elevation_deg",
                        "distribution": "uniform",
                        "min": 2.0,
                        "max": 1.0,
                    }
                ]
            },
            "must not exceed max",
        ),
        ({"uncertainty": [{"path": "name", "sigma": 1.0}]}, "expected a number"),
        (
            {
                "thrust_quadrilateral": {
                    "time_min_s": [0, 0.1, 1, 2],
                    "time_max_s": [0, 0.2, 1.5, 3],
                    "thrust_min_n": [0, 100, 100, 0],
                    "thrust_max_n": [0, 200, 200, 0],
                    "impulse_min_n_s": 1e6,
                }
            },
            "impulse",
        ),
        (
            {
                "thrust_quadrilateral": {
                    "time_min_s": [0, 0.1, 1, 2],
                    "time_max_s": [0, 0.2, 1.5, 3],
                    "thrust_min_n": [0, 100, 100, 0],
                    "thrust_max_n": [0, 200, 200, 0],
                    "impulse_min_n_s": 5e5,
                    "impulse_max_n_s": 6e5,
                }
            },
            "no sample met",
        ),
    ],
)
def test_impossible_specification_rejected_before_any_run(
    tmp_path: Path, rocket_dict: dict[str, Any], spec: dict, message: str
) -> None:
    path = _write(tmp_path, rocket_dict, **spec)
    with pytest.raises((ScenarioError, ScenarioErrors)) as info:
        load_campaign(path)
    assert message in str(info.value) and str(path) in str(info.value)


def test_thrust_quadrilateral_meets_its_constraints(
    tmp_path: Path, rocket_dict: dict[str, Any]
) -> None:
    quad = {
        "time_min_s": [0.0, 0.0, 1.0, 1.2],
        "time_max_s": [0.0, 0.2, 1.5, 2.5],
        "thrust_min_n": [0.0, 800.0, 1200.0, 0.0],
        "thrust_max_n": [0.0, 1200.0, 1800.0, 0.0],
        "impulse_min_n_s": 1800.0,
        "impulse_max_n_s": 2200.0,
    }
    prepared = load_campaign(_write(tmp_path, rocket_dict, thrust_quadrilateral=quad))
    for run in range(50):
        raw, inputs = sample_run(prepared, run)
        t = np.array(raw["vehicle"]["motor"]["time_s"])
        f = np.array(raw["vehicle"]["motor"]["thrust_n"])
        assert np.all(np.diff(t) > 0.0)
        assert 1800.0 <= np.trapezoid(f, t) <= 2200.0
        assert inputs["thrust_impulse_n_s"] == pytest.approx(np.trapezoid(f, t))
        assert np.all(f >= np.array(quad["thrust_min_n"]))
        assert np.all(f <= np.array(quad["thrust_max_n"]))


@pytest.mark.slow
def test_dask_cluster_gives_the_local_results(campaign: Path, tmp_path: Path) -> None:
    import distributed

    prepared = load_campaign(campaign)
    local = run_campaign(prepared, tmp_path / "local", workers=1)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as cluster:
        remote = run_campaign(prepared, tmp_path / "dask", scheduler=cluster.scheduler_address)
    pd.testing.assert_frame_equal(_frame(local), _frame(remote), check_exact=True)


@pytest.mark.parametrize(
    "paths",
    [
        ["vehicle.aerodynamics.coefficients.*", "vehicle.aerodynamics.coefficients.cx0"],
        ["launch.elevation_deg", "launch.elevation_deg"],
    ],
)
def test_a_parameter_drawn_twice_is_refused_at_load(
    tmp_path: Path, rocket_dict: dict[str, Any], paths: list[str]
) -> None:
    """Two uncertainties on one parameter (a wildcard and an explicit path, or the same
    path twice) would give two result columns of one name: refused in one line when the
    campaign is loaded, before anything is flown or written."""
    uncertainty = [{"path": p, "mode": "scale", "sigma": 0.1} for p in paths]
    path = _write(tmp_path, rocket_dict, uncertainty=uncertainty)
    with pytest.raises(ScenarioError) as info:
        load_campaign(path)
    message = str(info.value)
    assert "\n" not in message and str(path) in message
    assert f"uncertainty[1].path = '{paths[1]}'" in message
    assert "already drawn by uncertainty[0]" in message


def test_flat_earth_impact_latitude_longitude_are_the_maps(
    tmp_path: Path, rocket_dict: dict[str, Any]
) -> None:
    """A flat-Earth campaign at 45 deg: each run's impact_latitude/longitude_deg is where
    the campaign map places its impact_x/y_m (geodetic_from_offsets) within 1e-9 deg
    (0.1 mm; the old local approximation in the engine was about a metre off here)."""
    from sixdof.geodesy import geodetic_from_offsets

    rocket_dict["launch"].update(latitude_deg=45.0, longitude_deg=7.0, azimuth_deg=30.0)
    uncertainty = [{"path": "launch.elevation_deg", "sigma": 2.0}]
    path = _write(tmp_path, rocket_dict, uncertainty=uncertainty, runs=3)
    results = run_campaign(load_campaign(path), tmp_path / "out", workers=1)
    assert (results["status"] == "ok").all()
    lat, lon = geodetic_from_offsets(results["impact_x_m"], results["impact_y_m"], 45.0, 7.0, 30.0)
    np.testing.assert_allclose(results["impact_latitude_deg"], lat, rtol=0, atol=1e-9)
    np.testing.assert_allclose(results["impact_longitude_deg"], lon, rtol=0, atol=1e-9)
    assert (np.hypot(results["impact_x_m"], results["impact_y_m"]) > 1000.0).all()
