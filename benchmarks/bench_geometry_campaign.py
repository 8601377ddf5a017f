"""Benchmark a campaign that perturbs the airframe's shape (issue 10, Performance).

Each run draws fin cant, fin span and nose length (``vehicle.geometry.*`` paths,
``dispersion.geometry_draws``) and predicts its own aerodynamic table on the base's grid.
The scenario is the rocket of tests/unit/design/test_geometry_scenario.py (von Karman
nose, 4 fins, table to Mach 1.8: 19 Mach x 8 alpha).

Prints the CPU time per run on one process of the full path (predict, the rest of
building the run's scenario, lower + pack, the flight) and of the fast path that
campaigns take (``dispersion.geometry_runs``: predict into arrays, pack the base's
parameters with the run's table; then the flight), the runs per second that gives on two
cores (2 / per-run total), and the wall time and runs per second of ``run_campaign`` on
two worker processes (after a warm-up campaign that compiles the engine in the workers),
with the workers' CPU time per run and the runs per second it gives on two free cores
(the wall figure depends on what else the machine runs: the load average is printed).
Target (issue 10): >= 200 runs/s on 2 cores.
``--fins-only`` leaves the nose length out: the body is then the base's in every run and
its supersonic solution is remembered (``design.memo.per_body``). ``--boattail`` puts a
conical boattail (0.1 to 0.085 m over 0.06 m, 7 deg) behind the tube: its supersonic
pressure is the method of characteristics (``design.boattail_characteristics``), which a
drawn nose length (a new boundary layer, new effective radii) makes every run pay.
Run: ``.venv/bin/python benchmarks/bench_geometry_campaign.py [--runs 400] [--fins-only]
[--boattail]``.
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "tests" / "unit" / "design" / "test_geometry_scenario.py"

CAMPAIGN = """
name = "geometry-perturbed"
scenario = "rocket.toml"
seed = 10
runs = {runs}
chunk_size = 50
[[uncertainty]]
path = "vehicle.geometry.fins[0].cant_deg"
mode = "offset"
distribution = "normal"
sigma = 0.1
[[uncertainty]]
path = "vehicle.geometry.fins[0].span_m"
mode = "scale"
distribution = "normal"
sigma = 0.02
{nose}"""
NOSE = """[[uncertainty]]
path = "vehicle.geometry.nose.length_m"
mode = "scale"
distribution = "normal"
sigma = 0.02
"""


BOATTAIL = """
[[vehicle.geometry.body]]
kind = "transition"
length_m = 0.06
fore_diameter_m = 0.1
aft_diameter_m = 0.085
"""


def _write(folder: Path, runs: int, nose: bool = True, boattail: bool = False) -> Path:
    scenario = SOURCE.read_text().split('SCENARIO = """')[1].split('"""')[0]
    if boattail:  # after the tube, before the fins' table
        scenario = scenario.replace(
            "[[vehicle.geometry.fins]]", BOATTAIL + "[[vehicle.geometry.fins]]"
        )
    (folder / "rocket.toml").write_text(scenario)
    path = folder / "campaign.toml"
    path.write_text(CAMPAIGN.format(runs=runs, nose=NOSE if nose else ""))
    return path


def breakdown(path: Path, runs: int = 100) -> float:
    """CPU ms per run of each stage on one process; returns the per-run total."""
    from sixdof.core import layout as L
    from sixdof.core.flight_loop import fly_one
    from sixdof.core.params import pack
    from sixdof.design import predict as predict_module
    from sixdof.dispersion.sampling import load_campaign, run_scenario
    from sixdof.lower import lower

    prepared = load_campaign(path)
    spent = {"predict": 0.0}
    original = predict_module.predict

    def timed(*args, **kwargs):
        t0 = time.process_time()
        try:
            return original(*args, **kwargs)
        finally:
            spent["predict"] += time.process_time() - t0

    predict_module.predict = timed  # lower_geometry looks it up in its module
    scenario, _ = run_scenario(prepared, 0)
    params, y0 = lower(scenario)
    packed = pack(params)
    packed[L.RECORD] = 0.0
    fly_one(packed, y0, 0.0)  # compile / load the engine
    spent["predict"] = 0.0
    build = low = flight = 0.0
    clock = time.process_time
    for run in range(runs):
        t0 = clock()
        scenario, _ = run_scenario(prepared, run)
        t1 = clock()
        params, y0 = lower(scenario)
        packed = pack(params)
        packed[L.RECORD] = 0.0
        t2 = clock()
        fly_one(packed, y0, 0.0)
        t3 = clock()
        build, low, flight = build + t1 - t0, low + t2 - t1, flight + t3 - t2
    predict_module.predict = original
    ms = {k: 1e3 * v / runs for k, v in {"predict": spent["predict"], "flight": flight}.items()}
    rest, low_ms = 1e3 * build / runs - ms["predict"], 1e3 * low / runs
    total = ms["predict"] + rest + low_ms + ms["flight"]
    print(f"CPU ms per run, one process; full path (run_scenario, lower, pack), {runs} runs:")
    print(
        f"  predict {ms['predict']:.2f}  rest of the run's scenario {rest:.2f}  "
        f"lower+pack {low_ms:.2f}  flight {ms['flight']:.2f}  = {total:.2f}"
        f"  -> {2e3 / total:.0f} runs/s on 2 cores"
    )
    return total


def fast_breakdown(path: Path, runs: int = 100) -> float:
    """CPU ms per run of the fast path (``geometry_run``, of which predict) and the flight
    on one process; returns the per-run total."""
    from sixdof.core.flight_loop import fly_one
    from sixdof.design import memo
    from sixdof.design.boattail_characteristics import boattail_cp_characteristics
    from sixdof.dispersion import geometry_runs
    from sixdof.dispersion.sampling import load_campaign

    memo.clear()  # nothing remembered from the full-path breakdown's runs
    boattail_cp_characteristics.cache_clear()  # its own lru_cache, keyed by value
    prepared = load_campaign(path)
    spent = {"predict": 0.0}
    original = geometry_runs.predict_tables

    def timed(*args, **kwargs):
        t0 = time.process_time()
        try:
            return original(*args, **kwargs)
        finally:
            spent["predict"] += time.process_time() - t0

    geometry_runs.predict_tables = timed
    first = geometry_runs.geometry_run(prepared, 0)  # plan, base, check against the full path
    assert first is not None, "the fast path refused the campaign"
    fly_one(first.packed, first.y0, 0.0)
    spent["predict"] = 0.0
    build = flight = 0.0
    clock = time.process_time
    for run in range(1, runs + 1):
        t0 = clock()
        fast = geometry_runs.geometry_run(prepared, run)
        t1 = clock()
        assert fast is not None
        fly_one(fast.packed, fast.y0, 0.0)
        build, flight = build + t1 - t0, flight + clock() - t1
    geometry_runs.predict_tables = original
    pred, rest, fl = (1e3 * v / runs for v in (spent["predict"], build - spent["predict"], flight))
    total = pred + rest + fl
    print(f"  fast path (geometry_runs), {runs} runs:")
    print(
        f"  predict {pred:.2f}  rest of the run's table and packing {rest:.2f}  "
        f"flight {fl:.2f}  = {total:.2f}  -> {2e3 / total:.0f} runs/s on 2 cores"
    )
    return total


def campaign(path: Path, runs: int, nose: bool = True, boattail: bool = False) -> None:
    from sixdof.design import memo
    from sixdof.dispersion.runner import run_campaign
    from sixdof.dispersion.sampling import load_campaign

    with tempfile.TemporaryDirectory() as out:
        run_campaign(
            load_campaign(_write(path.parent, 20, nose, boattail)), out, workers=2
        )  # warm-up
    prepared = load_campaign(_write(path.parent, runs, nose, boattail))
    memo.clear()  # the workers start from what a campaign's first run remembers
    with tempfile.TemporaryDirectory() as out:
        cpu0 = _children_cpu()
        t0 = time.perf_counter()
        results = run_campaign(prepared, out, workers=2)
        elapsed = time.perf_counter() - t0
        cpu = _children_cpu() - cpu0  # the workers have exited: their CPU time is in
    ok = int((results["status"] == "ok").sum())
    print(
        f"run_campaign, {runs} runs on 2 workers: {elapsed:.2f} s = {runs / elapsed:.0f} "
        f"runs/s ({ok} ok); workers' CPU {1e3 * cpu / runs:.2f} ms per run -> "
        f"{2.0 * runs / cpu:.0f} runs/s on 2 free cores; load average "
        f"{os.getloadavg()[0]:.1f}"
    )


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=400)
    parser.add_argument(
        "--fins-only", action="store_true", help="draw fin cant and span, not the nose length"
    )
    parser.add_argument(
        "--boattail", action="store_true", help="a conical boattail behind the tube"
    )
    args = parser.parse_args()
    warnings.simplefilter("ignore", UserWarning)
    nose = not args.fins_only
    print("draws: fin cant, fin span" + (", nose length" if nose else " (the body is the base's)"))
    if args.boattail:
        print("body: the tube and a 7 deg conical boattail")
    with tempfile.TemporaryDirectory() as folder:
        path = _write(Path(folder), args.runs, nose, args.boattail)
        breakdown(path)
        fast_breakdown(path)
        campaign(path, args.runs, nose, args.boattail)


if __name__ == "__main__":
    main()
