"""How many runs a chunk holds: a chunk is one worker's task and one results file.

A chunk file costs about 4 ms to write whatever its size (pandas to Arrow, Parquet
metadata), so small chunks of fast runs spend a good part of a campaign writing: 0.2 ms
a run with the three-body mission's 20-run chunks of 5 ms runs. ``chunk_size = "auto"``
sizes the chunks by time instead: about ``CHUNK_S`` of one worker's CPU time (timed on
the first runs, flown in the campaign's process before its workers start), and at most
``runs / (CHUNKS_PER_WORKER x workers)`` so that every worker gets work and the progress
moves. Results are still written as they go (a chunk file every second or so per
worker), a Ctrl-C or a kill loses at most the chunks in flight, and ``--resume`` reuses
the size recorded in ``campaign.json`` (the layout of the files already there); the
results do not depend on it (run i draws from (seed, i) only).
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any

from sixdof.dispersion.campaign import Campaign

#: CPU seconds of one worker per chunk that "auto" aims at
CHUNK_S = 1.0
#: "auto" leaves at least this many chunks per worker
CHUNKS_PER_WORKER = 4
#: runs per chunk of an "auto" campaign that is not timed (sent to a Dask cluster, or a
#: chunk flown by itself): the campaign default
UNTIMED = int(Campaign.model_fields["chunk_size"].default)


def chunk_size(prepared: Any) -> int:
    """Runs per chunk of a prepared campaign: its ``chunk_size``, or the resolved "auto"
    size (``prepared.chunks``), else ``UNTIMED``."""
    size = prepared.chunks or prepared.campaign.chunk_size
    return size if isinstance(size, int) else UNTIMED


def resolved(prepared: Any, recorded: int | None, workers: int, timed: bool) -> Any:
    """``prepared`` with its "auto" chunk size resolved (``chunks``): ``recorded`` (the
    size of the results being resumed) if given, else timed on this process
    (:func:`timed_size`) if ``timed``, else ``UNTIMED``. A campaign with a given size is
    returned as it is."""
    if prepared.campaign.chunk_size != "auto" or prepared.chunks is not None:
        return prepared
    if recorded is None:
        recorded = timed_size(prepared, workers) if timed else UNTIMED
    return dataclasses.replace(prepared, chunks=recorded)


def timed_size(prepared: Any, workers: int) -> int:
    """Runs per chunk for about ``CHUNK_S`` of CPU time a chunk, from the CPU time of the
    campaign's second and third runs (the first also loads the compiled engine and makes
    the per-process plans), at least 1, at most ``runs / (CHUNKS_PER_WORKER x workers)``
    (rounded up)."""
    from sixdof.dispersion.runner import release_full_path_field, run_function

    fly = run_function(prepared)[0]
    runs = prepared.campaign.runs
    spent = []
    try:
        for run in range(min(3, runs)):
            start = time.process_time()
            fly(prepared, run)
            spent.append(time.process_time() - start)
    finally:
        release_full_path_field()
    per_run = min(spent[1:] or spent)
    size = round(CHUNK_S / max(per_run, 1e-6))
    return max(1, min(size, math.ceil(runs / (CHUNKS_PER_WORKER * max(1, workers)))))
