"""``chunk_size = "auto"`` (``dispersion.chunking``): chunks of about a second of one
worker's CPU time, at least four per worker, recorded in campaign.json, reused by
--resume; the results are those of any other chunk size."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pandas as pd
import pytest
import tomli_w

from sixdof.cli_mc import _runs_done
from sixdof.dispersion import chunking
from sixdof.dispersion.runner import ResultStore, run_campaign
from sixdof.dispersion.sampling import load_campaign
from sixdof.errors import ScenarioError, ScenarioErrors

RUNS = 24


def _campaign(directory: Path, rocket: dict[str, Any], chunk_size: Any) -> Path:
    (directory / "rocket.toml").write_text(tomli_w.dumps(rocket), encoding="utf-8")
    spec = {"name": "auto", "scenario": "rocket.toml", "seed": 3, "runs": RUNS}
    spec["chunk_size"] = chunk_size
    spec["uncertainty"] = [{"path": "launch.elevation_deg", "sigma": 1.0}]
    path = directory / f"campaign-{chunk_size}.toml"
    path.write_text(tomli_w.dumps(spec), encoding="utf-8")
    return path


def _recorded(out: Path) -> Any:
    return json.loads((out / "campaign.json").read_text(encoding="utf-8"))["chunk_size"]


@pytest.mark.parametrize("workers", [1, 2])
def test_auto_chunks_are_timed_recorded_and_give_the_same_results(
    tmp_path: Path, rocket_dict: dict[str, Any], workers: int
) -> None:
    auto = run_campaign(
        load_campaign(_campaign(tmp_path, rocket_dict, "auto")), tmp_path / "a", workers=workers
    )
    size = _recorded(tmp_path / "a")
    # a flight of this rocket takes about 1 ms: a second of it is far more than the
    # spread bound, runs / (4 chunks x workers)
    assert size == math.ceil(RUNS / (chunking.CHUNKS_PER_WORKER * workers))
    files = sorted((tmp_path / "a" / "chunks").iterdir())
    assert len(files) == math.ceil(RUNS / size)
    assert [len(pd.read_parquet(p)) for p in files[:-1]] == [size] * (len(files) - 1)
    fixed = run_campaign(load_campaign(_campaign(tmp_path, rocket_dict, 5)), tmp_path / "f")
    assert _recorded(tmp_path / "f") == 5
    pd.testing.assert_frame_equal(auto, fixed, check_exact=True)


def test_resume_keeps_the_recorded_chunk_size(
    tmp_path: Path, rocket_dict: dict[str, Any], monkeypatch: pytest.MonkeyPatch
) -> None:
    path = _campaign(tmp_path, rocket_dict, "auto")
    out = tmp_path / "out"
    full = run_campaign(load_campaign(path), out, workers=1)
    size = _recorded(out)
    assert size > 1
    for chunk in (1, 2):  # as if the campaign had been killed with these in flight
        (out / "chunks" / f"chunk-{chunk:06d}.parquet").unlink()
    kept = {p.name: p.stat().st_mtime_ns for p in (out / "chunks").iterdir()}
    # what an interrupted `sixdof mc run` says is done: the recorded chunks' runs
    assert _runs_done(load_campaign(path), out) == f"{RUNS - 2 * size} of {RUNS} runs done"
    # this machine would now time another size: the files here have the recorded one
    monkeypatch.setattr(chunking, "timed_size", lambda prepared, workers: 1)
    resumed = run_campaign(load_campaign(path), out, workers=1, resume=True)
    assert _recorded(out) == size
    assert all((out / "chunks" / n).stat().st_mtime_ns == t for n, t in kept.items())
    assert len(list((out / "chunks").iterdir())) == math.ceil(RUNS / size)
    pd.testing.assert_frame_equal(full, resumed, check_exact=True)
    # a fresh campaign in another directory is timed again
    run_campaign(load_campaign(path), tmp_path / "other", workers=1)
    assert _recorded(tmp_path / "other") == 1
    store = ResultStore(out, load_campaign(path))
    assert store.recorded_chunk_size() == size


def test_the_timed_size_is_about_chunk_s_of_cpu(
    tmp_path: Path, rocket_dict: dict[str, Any], monkeypatch: pytest.MonkeyPatch
) -> None:
    prepared = load_campaign(_campaign(tmp_path, rocket_dict, "auto"))
    bound = math.ceil(RUNS / chunking.CHUNKS_PER_WORKER)
    assert chunking.timed_size(prepared, 1) == bound  # ~1 ms runs: the spread bound
    monkeypatch.setattr(chunking, "CHUNK_S", 1e-9)  # shorter than a run: one run a chunk
    assert chunking.timed_size(prepared, 1) == 1


@pytest.mark.parametrize("value", ["fast", 0, 2.5, True])
def test_a_bad_chunk_size_is_one_error(
    tmp_path: Path, rocket_dict: dict[str, Any], value: Any
) -> None:
    path = _campaign(tmp_path, rocket_dict, "auto")
    text = path.read_text(encoding="utf-8").replace('chunk_size = "auto"', "chunk_size = 0")
    path.write_text(text.replace("chunk_size = 0", tomli_w.dumps({"chunk_size": value}).strip()))
    with pytest.raises((ScenarioError, ScenarioErrors)) as info:
        load_campaign(path)
    message = str(info.value)
    assert message.count("\n") == 0
    assert (
        "chunk_size = " in message and 'expected a whole number of runs >= 1, or "auto"' in message
    )
