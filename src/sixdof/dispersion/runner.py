"""Campaign runners: all local cores (process pool) or a Dask cluster, same chunks.

Runs are grouped in fixed chunks of ``chunk_size`` consecutive run numbers (``"auto"``:
sized by time, ``chunking``). Each finished chunk is written at once as
``OUT/chunks/chunk-NNNNNN.parquet`` (written to a temporary name, then renamed:
``store``), so a killed campaign loses at most the chunks in flight, and ``resume`` flies
only the chunks that have no file yet, once ``campaign.json`` proves the directory was
made from the same inputs (``fingerprint``). No trajectory is kept: the result rows of
the chunks flown come back to the campaign's process, which merges them at the end with
the chunk files of an earlier run. Local workers stop with the campaign (``local_pool``);
a Dask cluster is reached before anything is written (``dask_runner``).
"""

from __future__ import annotations

import math
import os
import threading
from collections.abc import Callable, Generator
from concurrent.futures import FIRST_COMPLETED, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import closing
from functools import partial
from itertools import islice
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from sixdof.config.models import Scenario
from sixdof.config.preflight import check_before_flight
from sixdof.core import layout as L
from sixdof.core.flight_loop import (
    EV_APOGEE,
    EV_END,
    EV_IMPACT,
    MAX_STEPS,
    ST_MAX_LOAD,
    ST_MAX_MACH,
    ST_STATUS,
    STATUS_IMPACT,
    fly_one,
)
from sixdof.core.outputs import COLUMN
from sixdof.core.params import Held, pack
from sixdof.dispersion import guided_runs
from sixdof.dispersion.chunking import chunk_size, resolved
from sixdof.dispersion.dask_runner import CONNECT_TIMEOUT_S, close, connect, dask_results
from sixdof.dispersion.fast_runs import fast_run, plan_for, same_preparation
from sixdof.dispersion.geometry_runs import geometry_run
from sixdof.dispersion.geometry_runs import plan_for as geometry_plan
from sixdof.dispersion.guided_runs import GUIDED_COLUMNS, GUIDED_TEXT_COLUMNS
from sixdof.dispersion.local_pool import POLL_S, deferred_interrupt, start_pool, stop_pool
from sixdof.dispersion.sampling import PreparedCampaign, run_scenario
from sixdof.dispersion.store import CampaignStopped, CampaignWriteError, ResultStore
from sixdof.errors import ScenarioError, ScenarioErrors
from sixdof.lower import lower
from sixdof.recovery import LANDING_COLUMNS, landing_columns, resolve_trigger
from sixdof.simulate import status_message
from sixdof.trajectory import ground_offsets

__all__ = ["CampaignStopped", "CampaignWriteError", "ResultStore", "run_campaign", "run_chunk"]

OUTPUT_COLUMNS = (
    "impact_x_m",
    "impact_y_m",
    "impact_latitude_deg",
    "impact_longitude_deg",
    "range_m",
    "cross_range_m",
    "apogee_m",
    "flight_time_s",
    "max_mach",
    "max_load_factor_g",
    *LANDING_COLUMNS,
)


def chunk_runs(prepared: PreparedCampaign, chunk: int) -> range:
    """Run numbers of chunk ``chunk``."""
    size = chunk_size(prepared)
    return range(chunk * size, min((chunk + 1) * size, prepared.campaign.runs))


def n_chunks(prepared: PreparedCampaign) -> int:
    return math.ceil(prepared.campaign.runs / chunk_size(prepared))


#: the full path's (and a guided run's) last packed array and its gridded weather field
#: (``core.params.pack``), per thread; released at the end of each chunk (``run_chunk``)
_FULL_PATH_FIELD: Held = {}


def fly_run(prepared: PreparedCampaign, run: int) -> dict[str, Any]:
    """One row of results: run, status, reason, sampled inputs, outputs. A run whose
    inputs are invalid or whose integration fails is recorded as failed, with the reason."""
    row: dict[str, Any] = {"run": run, "status": "ok", "reason": ""}
    staged = _fast_staged_row(prepared, run)
    if staged is not None:  # every body's packed parameters as below, cheaper
        return {**row, **staged}
    # the same packed parameters, cheaper (fast_runs; geometry_runs when the shape is drawn)
    fast = fast_run(prepared, run) if prepared.geometry is None else geometry_run(prepared, run)
    if fast is not None:
        scenario, inputs, packed, y0 = fast.scenario, fast.inputs, fast.packed, fast.y0
    else:
        try:
            scenario, inputs = run_scenario(prepared, run)
            # the launch checks of sixdof.fly: a run drawn into the ground fails
            check_before_flight(scenario, record=False)
        except (ScenarioError, ScenarioErrors) as exc:
            row.update(status="failed", reason=f"invalid inputs: {exc}")
            return row
        if scenario.stages is not None:  # every body of a multi-stage vehicle (mission)
            return _staged_row({**row, **inputs}, scenario)
        params, y0 = lower(scenario)
        packed = pack(params, _full_path_held(prepared))  # a gridded field kept from before
        packed[L.RECORD] = 0.0
    row.update(inputs)
    _, events, stats = fly_one(packed, y0, 0.0, MAX_STEPS, resolve_trigger(scenario))
    return flight_row(row, scenario, packed, events, stats)


def _full_path_held(prepared: PreparedCampaign) -> Held:
    """The memo a full-path run packs with: the fast path's (``fast_runs``,
    ``geometry_runs``) when the campaign has a plan, so a run the plan leaves to the full
    path reuses the array the plan keeps rather than building a second one alongside it;
    else the full path's own, ``_FULL_PATH_FIELD``."""
    plan: Any = plan_for(prepared) if prepared.geometry is None else geometry_plan(prepared)
    return _FULL_PATH_FIELD if plan is None else plan.held


def release_full_path_field() -> None:
    """Drop this thread's array from ``_FULL_PATH_FIELD``: it (~10 MB with a gridded
    field) does not outlive the chunk, or the warm-up run, that packed it."""
    _FULL_PATH_FIELD.pop(threading.get_ident(), None)


def flight_row(
    row: dict[str, Any], scenario: Scenario, packed: Any, events: Any, stats: Any
) -> dict[str, Any]:
    """``row`` with the flight's status and outputs (OUTPUT_COLUMNS) added."""
    status = int(stats[ST_STATUS])
    if status != STATUS_IMPACT:
        row.update(status="failed", reason=status_message(packed, events, stats))
        return row
    impact = events[EV_IMPACT]
    launch = scenario.launch
    down, cross = ground_offsets(
        impact,
        launch.latitude_deg,
        launch.longitude_deg,
        launch.azimuth_deg,
        scenario.earth.model == "wgs84",
    )
    apogee = events[EV_APOGEE, COLUMN["altitude_m"]]
    row.update(
        impact_x_m=down,
        impact_y_m=cross,
        impact_latitude_deg=impact[COLUMN["latitude_deg"]],
        impact_longitude_deg=impact[COLUMN["longitude_deg"]],
        range_m=math.hypot(down, cross),
        cross_range_m=cross,
        apogee_m=float(apogee),
        flight_time_s=float(events[EV_END, 0]),
        max_mach=float(stats[ST_MAX_MACH]),
        max_load_factor_g=float(stats[ST_MAX_LOAD]),
    )

    def offsets(r: Any) -> tuple[float, float]:
        wgs84 = scenario.earth.model == "wgs84"
        return ground_offsets(
            r, launch.latitude_deg, launch.longitude_deg, launch.azimuth_deg, wgs84
        )

    row.update(landing_columns(events, offsets))
    return row


def _fast_staged_row(prepared: PreparedCampaign, run: int) -> dict[str, Any] | None:
    """A staged run by ``sixdof.mission.fast_runs`` (None: not staged, or the full path)."""
    if not prepared.base.get("stages"):
        return None
    from sixdof.mission.fast_runs import fast_staged_row

    return fast_staged_row(prepared, run)


def _staged_row(row: dict[str, Any], scenario: Any) -> dict[str, Any]:
    """``fly_run`` of a multi-stage scenario (``sixdof.mission.campaign``)."""
    from sixdof.mission.campaign import fly_staged_run

    row.update(fly_staged_run(scenario))
    return row


def _body_columns(prepared: PreparedCampaign) -> list[str]:
    """Per-body result columns of a multi-stage base scenario ([] for one body)."""
    if not prepared.base.get("stages"):
        return []
    from sixdof.mission.campaign import body_columns

    return body_columns(prepared.base)


def run_chunk(prepared: PreparedCampaign, chunk: int) -> pd.DataFrame:
    """Results of one chunk, columns in a fixed order (run, status, reason, inputs,
    outputs); inputs and outputs are floats but the text inputs (``weather.name``).
    A copy of a preparation already seen in this process is flown as that one (its plans'
    nominal data are compared by identity: ``fast_runs.same_preparation``)."""
    prepared = same_preparation(prepared)
    fly, guided = run_function(prepared)
    try:
        rows = [fly(prepared, run) for run in chunk_runs(prepared, chunk)]
    finally:
        release_full_path_field()
    columns = ["run", "status", "reason", *prepared.input_columns, *OUTPUT_COLUMNS]
    columns += _body_columns(prepared)
    columns += list(GUIDED_COLUMNS) if guided else []
    text = (*prepared.text_columns, *GUIDED_TEXT_COLUMNS)
    return results_frame(rows, columns, text)


def results_frame(
    rows: list[dict[str, Any]], columns: list[str], text: tuple[str, ...]
) -> pd.DataFrame:
    """The rows as a frame with ``columns`` in order: the first three as they are, then
    floats (NaN where a row has no value) but the ``text`` columns (strings). Built column
    by column from lists: a frame of dicts re-typed by ``astype`` cost six times more."""
    data: dict[str, Any] = {}
    for k, name in enumerate(columns):
        values = [row.get(name) for row in rows]
        if k < 3:
            data[name] = values
        elif name in text:
            data[name] = ["nan" if v is None else str(v) for v in values]  # as astype(str)
        else:
            data[name] = np.array([np.nan if v is None else v for v in values], dtype=float)
    return pd.DataFrame(data)


Progress = Callable[[int], None]


def run_campaign(
    prepared: PreparedCampaign,
    out_dir: str | Path,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Progress | None = None,
    *,
    overwrite: bool = False,
    on_start: Progress | None = None,
    connect_timeout_s: float = CONNECT_TIMEOUT_S,
) -> pd.DataFrame:
    """Fly every pending chunk and return all results (one row per run, sorted by run).

    ``scheduler`` (``tcp://HOST:PORT``) sends the chunks to a Dask cluster; otherwise they
    run on ``workers`` local processes (default: all cores). The output directory is
    checked, and the scheduler reached, before anything is written; then
    ``on_start(runs already done)`` is called, and ``progress(n)`` after each chunk of n
    runs. A failed write or a lost scheduler raises :class:`CampaignStopped`; finished
    chunks are kept whatever stops the campaign (Ctrl-C included), partial files removed.
    """
    store = ResultStore(Path(out_dir), prepared)
    store.check(resume, overwrite)
    guided_runs.check_law(prepared)  # a bad law before campaign.json is written
    client = connect(scheduler, prepared.source, connect_timeout_s) if scheduler else None
    try:
        recorded = store.recorded_chunk_size() if resume else None
        prepared = resolved(prepared, recorded, workers or os.cpu_count() or 1, client is None)
        store = ResultStore(Path(out_dir), prepared)  # "auto": the chunks of that size
        store.open(resume, overwrite)
        done = store.done()
        if on_start is not None:
            on_start(sum(len(chunk_runs(prepared, k)) for k in done))
        pending = [k for k in range(n_chunks(prepared)) if k not in done]
        flown: dict[int, pd.DataFrame] = {}  # merged from memory: not read back from disk
        if pending:
            finished = (
                dask_results(client, store, pending, run_chunk)
                if client is not None
                else _local_results(store, pending, workers)
            )
            with closing(finished):
                for chunk, frame in finished:
                    flown[chunk] = frame
                    if progress is not None:
                        progress(len(frame))
        return store.collect(flown)
    finally:
        if client is not None:
            close(client)
        store.remove_partial()


def fly_and_store(store: ResultStore, chunk: int) -> tuple[int, pd.DataFrame]:
    """Fly one chunk and write its file; (the chunk, its results)."""
    frame = run_chunk(store.prepared, chunk)
    store.write(chunk, frame)
    return chunk, frame


#: The store of each campaign flying on local processes, by ``id``: the forked workers
#: inherit it, so a chunk's task sends its number only, not the campaign (~80 kB pickled)
_FORKED_STORES: dict[int, ResultStore] = {}


def _fly_forked(store_id: int, chunk: int) -> tuple[int, pd.DataFrame]:
    """:func:`fly_and_store` in a local worker, the store inherited (``_FORKED_STORES``)."""
    return fly_and_store(_FORKED_STORES[store_id], chunk)


def _local_results(
    store: ResultStore, chunks: list[int], workers: int | None
) -> Generator[tuple[int, pd.DataFrame], None, None]:
    """Fly the chunks on local processes; each worker writes its own chunk files and sends
    their results back. At most two chunks per worker are queued; the first failure (a
    write, Ctrl-C, the consumer closing us) cancels them and terminates the workers."""
    workers = workers or os.cpu_count() or 1
    if workers == 1:
        for chunk in chunks:
            yield fly_and_store(store, chunk)
        return
    _FORKED_STORES[id(store)] = store
    try:
        yield from _pool_results(store, chunks, workers)
    finally:
        _FORKED_STORES.pop(id(store), None)


def _pool_results(
    store: ResultStore, chunks: list[int], workers: int
) -> Generator[tuple[int, pd.DataFrame], None, None]:
    """:func:`_local_results` on ``workers`` forked processes."""
    # Load the compiled flight loop (and a guided campaign's law and reference) before
    # forking, so no worker loads it again; the workers inherit its plans, made from the
    # preparation their copies are flown as (``same_preparation``).
    prepared = same_preparation(store.prepared)
    try:
        run_function(prepared)[0](prepared, chunk_runs(prepared, chunks[0])[0])
    finally:
        release_full_path_field()
    queue = iter(chunks)
    with deferred_interrupt() as interrupted:
        pool = start_pool(workers)
        try:
            key = id(store)
            pending = {pool.submit(_fly_forked, key, k) for k in islice(queue, 2 * workers)}
            while pending:
                finished, pending = wait(pending, POLL_S, return_when=FIRST_COMPLETED)
                if interrupted.is_set():
                    raise KeyboardInterrupt
                for future in finished:
                    result = future.result()
                    pending |= {pool.submit(_fly_forked, key, k) for k in islice(queue, 1)}
                    yield result
        except BrokenProcessPool:
            stop_pool(pool)
            raise CampaignStopped("a worker process died (killed, or out of memory)") from None
        except BaseException:
            stop_pool(pool)
            raise
        pool.shutdown(wait=True)


def run_function(prepared: PreparedCampaign) -> tuple[Callable[..., dict[str, Any]], bool]:
    """(the function flying one run, whether the runs are guided): :func:`fly_run`, or
    :func:`fly_guided_run` bound to the law and reference shared by the campaign's runs
    (``guided_runs.context``, resolved once per worker process)."""
    if not guided_runs.has_onboard(prepared.base):
        return fly_run, False
    from sixdof.config.load import validate_scenario

    ctx = guided_runs.context(validate_scenario(prepared.base, prepared.source), prepared.source)
    return partial(fly_guided_run, ctx=ctx), True


def fly_guided_run(
    prepared: PreparedCampaign, run: int, ctx: guided_runs.GuidedContext
) -> dict[str, Any]:
    """One row of a guided campaign: :func:`fly_run`'s, plus the firing log
    (``guided_runs``). The run's IMU errors and noise are its own (seed, run); the law
    and MCCA's reference are the campaign's (``ctx``)."""
    row: dict[str, Any] = {"run": run, "status": "ok", "reason": "", "firing_log": ""}
    row["guidance_warning"] = ""
    try:
        scenario, inputs = run_scenario(prepared, run)
        check_before_flight(scenario, record=False)
        blocks = guided_runs.blocks(scenario, run, prepared.campaign.seed, ctx)
    except (ScenarioError, ScenarioErrors) as exc:
        row.update(status="failed", reason=f"invalid inputs: {exc}")
        return row
    row.update(inputs)
    params, y0 = lower(scenario, onboard=blocks)
    packed = pack(params, _FULL_PATH_FIELD)  # a gridded field kept from the run before
    packed[L.RECORD] = 0.0
    events, stats, firings = guided_runs.fly_packed(packed, y0, ctx, resolve_trigger(scenario))
    row.update(guided_runs.firing_columns(scenario, firings))
    row["guidance_warning"] = guided_runs.window_warning(scenario, events, stats, firings)
    return flight_row(row, scenario, packed, events, stats)


def nominal_impact(prepared: PreparedCampaign) -> tuple[float, float]:
    """Impact point (downrange, cross-range) of the unperturbed base scenario."""
    from sixdof.config.load import validate_scenario
    from sixdof.simulate import fly

    if prepared.base.get("stages"):  # the top stage's impact (sixdof.mission.campaign)
        return _staged_nominal(prepared)
    summary = fly(validate_scenario(prepared.base, prepared.source), record=False).summary
    if summary["impact"] is None:
        raise ScenarioError(
            prepared.source,
            "scenario",
            prepared.campaign.scenario,
            f"the nominal flight does not impact ({summary['status_message']})",
        )
    return float(summary["downrange_m"]), float(summary["cross_range_m"])


def _staged_nominal(prepared: PreparedCampaign) -> tuple[float, float]:
    from sixdof.mission.campaign import body_names, nominal_body_impacts

    top = body_names(prepared.base)[-1]
    impacts = nominal_body_impacts(prepared.base, prepared.source)
    if top not in impacts:
        raise ScenarioError(
            prepared.source, "scenario", prepared.campaign.scenario,
            f"the nominal flight's {top} does not impact",
        )  # fmt: skip
    return impacts[top]
