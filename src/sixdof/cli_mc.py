"""``sixdof mc``: Monte Carlo campaigns (run, stats, replay)."""

from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import time
from collections import Counter
from pathlib import Path
from typing import Annotated, Any

import typer

from sixdof.cli_export import (
    BasemapOption,
    BoundsOption,
    ExportOption,
    basemap_or_fail,
    formats_or_fail,
    write_campaign_maps,
)
from sixdof.errors import ScenarioError, ScenarioErrors

mc_app = typer.Typer(
    add_completion=False, no_args_is_help=True, help="Monte Carlo impact-dispersion campaigns."
)


def _fail(exc: Exception) -> None:
    from sixdof.cli_common import fail

    fail(exc)


def _load(campaign: Path) -> Any:
    from sixdof.cli_common import warning_lines
    from sixdof.dispersion.sampling import load_campaign

    try:
        with warning_lines():  # the nominal prediction's notes as warning: lines
            return load_campaign(campaign)
    except (ScenarioError, ScenarioErrors) as exc:
        _fail(exc)


@mc_app.command("run")
def run(
    campaign: Annotated[Path, typer.Argument(help="campaign TOML file")],
    out: Annotated[Path, typer.Option("--out", "-o", help="results directory")] = Path("mc"),
    workers: Annotated[int, typer.Option(help="local processes (default: all cores)")] = 0,
    scheduler: Annotated[str, typer.Option(help="Dask scheduler, tcp://HOST:PORT")] = "",
    scheduler_timeout: Annotated[
        float, typer.Option(min=0.1, help="seconds to wait for the Dask scheduler")
    ] = 10.0,
    resume: Annotated[bool, typer.Option("--resume", help="complete an interrupted run")] = False,
    overwrite: Annotated[
        bool, typer.Option("--overwrite", help="replace the results already in --out")
    ] = False,
    plots: Annotated[bool, typer.Option("--plots/--no-plots", help="write the figures")] = True,
    export_maps: ExportOption = "",
    basemap: BasemapOption = None,
    basemap_bounds: BoundsOption = None,
) -> None:
    """Fly every run of CAMPAIGN; write OUT/results.parquet, summary.json and figures
    (and impacts.kml/.geojson with --export, impact_basemap.png with --basemap).

    Exit status: 0 done; 1 every run failed, or the campaign stopped (a failed write, a
    lost scheduler; finished chunks kept for --resume); 2 bad input; 130 Ctrl-C."""
    from sixdof.cli_common import cli_errors
    from sixdof.compile_notice import warn_if_compiling
    from sixdof.dispersion.runner import CampaignStopped, run_campaign

    formats = formats_or_fail(export_maps)
    image = basemap_or_fail(basemap, basemap_bounds)
    prepared = _load(campaign)
    warn_if_compiling()
    maps = ["--export", export_maps] if formats else []
    if basemap is not None:
        maps += ["--basemap", str(basemap)]
        maps += ["--basemap-bounds", basemap_bounds] if basemap_bounds is not None else []
    again = _resume_command(campaign, out, workers, scheduler, plots, maps)
    bar = _CampaignBar(prepared.campaign.name, prepared.campaign.runs)
    try:
        with bar:
            results = run_campaign(
                prepared,
                out,
                workers=workers or None,
                scheduler=scheduler or None,
                resume=resume,
                progress=bar.advance,
                overwrite=overwrite,
                on_start=bar.start,
                connect_timeout_s=scheduler_timeout,
            )
        summary = _finish(prepared, results, out, plots)
    except (ScenarioError, ScenarioErrors) as exc:
        _fail(exc)
    except CampaignStopped as exc:
        _stop(f"error: {exc}; {_runs_done(prepared, out)}; complete it with: {again}", 1)
    except KeyboardInterrupt:
        _stop(f"interrupted: {_runs_done(prepared, out)}; complete it with: {again}", 130)
    typer.echo(_stats_line(summary) + f" ({bar.flown} runs flown in {bar.elapsed():.1f} s)")
    for text in summary.get("warnings", []):
        typer.echo(f"warning: {text}", err=True)
    with cli_errors():
        for path in write_campaign_maps(out, results, summary, formats, image):
            typer.echo(f"wrote {path}")
    if summary["ok"] == 0:
        failures = _common_failures(results)
        _stop(f"error: all {summary['runs']} runs failed ({failures}); results in {out}", 1)


class _CampaignBar:
    """The rich progress bar, shown only once the campaign has started (so an error about
    the directory or the scheduler is not preceded by an empty bar), starting at the runs
    already done."""

    def __init__(self, name: str, total: int) -> None:
        self.name, self.total = name, total
        self.already = self.flown = 0
        self.started = time.perf_counter()
        self.stopped: float | None = None
        self._bar: Any = None
        self._task: Any = None

    def __enter__(self) -> _CampaignBar:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stopped = time.perf_counter()
        if self._bar is not None:
            self._bar.stop()

    def start(self, already: int) -> None:
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeRemainingColumn,
        )

        self.already = already
        self.started = time.perf_counter()
        if already >= self.total:
            typer.echo(f"{self.name}: all {self.total} runs already done")
            return
        columns = (
            TextColumn("{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.fields[rate]:.0f} runs/s"),
            TimeRemainingColumn(),
        )
        self._bar = Progress(*columns, transient=False)
        self._bar.start()
        self._task = self._bar.add_task(self.name, total=self.total, completed=already, rate=0.0)

    def advance(self, n: int) -> None:
        self.flown += n
        if self._bar is not None:
            self._bar.update(self._task, advance=n, rate=self.flown / max(self.elapsed(), 1e-9))

    def elapsed(self) -> float:
        """Seconds flying (until the bar stopped, if it has)."""
        return (self.stopped or time.perf_counter()) - self.started


def _runs_done(prepared: Any, out: Path) -> str:
    """How many runs have their chunk file in ``out`` (what --resume will not fly again)."""
    from sixdof.dispersion.chunking import resolved
    from sixdof.dispersion.runner import ResultStore, chunk_runs

    store = ResultStore(out, prepared)
    prepared = resolved(prepared, store.recorded_chunk_size(), 1, False)  # "auto": its size
    done = sum(len(chunk_runs(prepared, k)) for k in store.done())
    return f"{done} of {prepared.campaign.runs} runs done"


def _stop(message: str, code: int) -> None:
    typer.echo(message, err=True)
    raise typer.Exit(code=code)


def _resume_command(
    campaign: Path,
    out: Path,
    workers: int,
    scheduler: str,
    plots: bool,
    maps: list[str] | None = None,
) -> str:
    """The command that completes this campaign (``maps``: its map options)."""
    words = ["sixdof", "mc", "run", str(campaign), "--out", str(out), "--resume"]
    if workers:
        words += ["--workers", str(workers)]
    if scheduler:
        words += ["--scheduler", scheduler]
    if not plots:
        words.append("--no-plots")
    return shlex.join(words + (maps or []))


def _failure_kind(reason: str) -> str:
    """A failure reason without what is particular to the run (its number, the value)."""
    first = reason.splitlines()[0] if reason else "unknown"
    return re.sub(r" = .*?: ", ": ", re.sub(r" \(run \d+\)", "", first), count=1)


def _common_failures(results: Any, top: int = 2) -> str:
    kinds = Counter(_failure_kind(str(r)) for r in results["reason"])
    return "; ".join(f"{n} x {kind}" for kind, n in kinds.most_common(top))


RESULT_COLUMNS = ("run", "status", "impact_x_m", "impact_y_m")


@mc_app.command("stats")
def stats(
    results: Annotated[Path, typer.Argument(help="results.parquet or a results directory")],
    aim: Annotated[tuple[float, float] | None, typer.Option(help="aim point x y, m")] = None,
) -> None:
    """Print the dispersion statistics of a results table as JSON."""
    path = results / "results.parquet" if results.is_dir() else results
    if not path.is_file():
        _fail(ScenarioError(path, None, None, "no such results file"))
    frame = _read_results(path)
    if aim is None:
        aim = _saved_aim(path.parent / "summary.json")
    typer.echo(json.dumps(campaign_statistics(frame, aim), indent=2))


def _read_results(path: Path) -> Any:
    import pandas as pd

    try:
        frame = pd.read_parquet(path)
    except Exception as exc:  # pyarrow raises several kinds for a file that is not Parquet
        why = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        _fail(
            ScenarioError(path, None, None, f"not a results table written by sixdof mc run ({why})")
        )
    missing = [c for c in RESULT_COLUMNS if c not in frame.columns]
    if missing:
        _fail(
            ScenarioError(
                path,
                None,
                None,
                f"not a results table written by sixdof mc run (no column(s) {missing})",
            )
        )
    return frame


def _saved_aim(saved: Path) -> tuple[float, float]:
    """The aim point recorded in summary.json beside the results, or (0, 0) if none."""
    if not saved.is_file():
        return (0.0, 0.0)
    try:
        x, y = json.loads(saved.read_text(encoding="utf-8"))["aim_m"]
        return (float(x), float(y))
    except (OSError, ValueError, KeyError, TypeError) as exc:
        why = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        _fail(ScenarioError(saved, None, None, f"not a summary written by sixdof mc run ({why})"))
    raise AssertionError("unreachable")


@mc_app.command("replay")
def replay(
    campaign: Annotated[Path, typer.Argument(help="campaign TOML file")],
    run_number: Annotated[int, typer.Option("--run", help="run number to fly again")],
    out: Annotated[Path, typer.Option("--out", "-o")] = Path("replay"),
    plots: Annotated[bool, typer.Option("--plots", help="also write the figures")] = False,
    overwrite: Annotated[
        bool, typer.Option("--overwrite", help="replace the results already in --out")
    ] = False,
) -> None:
    """Fly one run of CAMPAIGN again with its full trajectory (and its scenario file).

    Exit status as `sixdof fly`: 0 done, 1 the flight failed, 2 bad input, 130 Ctrl-C."""
    import tomli_w

    from sixdof.cli import write_figures
    from sixdof.cli_common import FLY_RESULTS, cli_errors, interrupted, prepare_out_dir
    from sixdof.compile_notice import warn_if_compiling
    from sixdof.dispersion.guided_runs import replay_data, run_blocks
    from sixdof.dispersion.sampling import run_scenario, sample_run
    from sixdof.io.atomic import write_text_atomic
    from sixdof.recovery import print_warnings
    from sixdof.simulate import fly

    prepared = _load(campaign)
    if not 0 <= run_number < prepared.campaign.runs:
        _fail(
            ScenarioError(
                campaign, "--run", run_number, f"expected 0 <= run < {prepared.campaign.runs}"
            )
        )
    source = f"{campaign} (run {run_number})"
    try:
        scenario, inputs = run_scenario(prepared, run_number)
        created = prepare_out_dir(out, (*FLY_RESULTS, "scenario.toml", "inputs.json"), overwrite)
        if scenario.stages is not None:  # every body of a multi-stage vehicle
            from sixdof.cli_stages import replay_staged

            raw, _ = sample_run(prepared, run_number)
            files = {"scenario.toml": tomli_w.dumps(_toml_ready(raw)), "inputs.json": inputs}
            return replay_staged(scenario, Path(source), out, plots, files, created)
        warn_if_compiling()
        onboard = run_blocks(prepared, scenario, run_number)  # a guided run's IMU draw
        trajectory = fly(scenario, source=source, onboard=onboard)
    except (ScenarioError, ScenarioErrors) as exc:
        _fail(exc)
    except KeyboardInterrupt:
        interrupted()
    raw, _ = sample_run(prepared, run_number)
    raw = replay_data(raw, prepared.campaign.seed, run_number)  # the run's IMU draw
    with cli_errors():
        written = trajectory.write(out)
        for name, text in (
            ("scenario.toml", tomli_w.dumps(_toml_ready(raw))),
            ("inputs.json", json.dumps(inputs, indent=2) + "\n"),
        ):
            write_text_atomic(out / name, text)
            written.append(out / name)
        if plots:
            written += write_figures(out, trajectory.to_dataframe(), trajectory.summary)
    s = trajectory.summary
    typer.echo(
        f"run {run_number}: range {s['range_m']:.1f} m, cross-range {s['cross_range_m']:.1f} m"
    )
    for path in written:
        typer.echo(f"wrote {path}")
    print_warnings(s)  # as `sixdof fly` does: summary.json alone was easy to miss
    if s["status"] not in ("impact", "landing"):
        typer.echo(f"flight failed: {s['status_message']}", err=True)
        raise typer.Exit(code=1)


def _toml_ready(data: Any) -> Any:
    if isinstance(data, dict):
        if data.get("stages"):  # the stack (vehicle) is made from the stages when loaded
            data = {k: v for k, v in data.items() if k != "vehicle"}
        return {k: _toml_ready(v) for k, v in data.items() if v is not None}
    if isinstance(data, (list, tuple)):
        return [_toml_ready(v) for v in data]
    return data


def campaign_statistics(results: Any, aim: Any) -> dict[str, Any]:
    """Dispersion statistics (``dispersion.statistics``) and input sensitivities
    (``dispersion.sensitivity``) of a results table."""
    from sixdof.dispersion.sensitivity import input_sensitivity
    from sixdof.dispersion.statistics import dispersion_summary

    out = {**dispersion_summary(results, aim), "sensitivity": input_sensitivity(results)}
    if "guidance_warning" in results.columns:  # a guided campaign's runs unguided by it
        from sixdof.guidance_window import campaign_warnings

        out["warnings"] = campaign_warnings([str(k) for k in results["guidance_warning"]])
    return out


def _finish(prepared: Any, results: Any, out: Path, plots: bool) -> dict[str, Any]:
    """Write results.parquet, summary.json and the figures (each atomically)."""
    from sixdof.dispersion.runner import nominal_impact
    from sixdof.dispersion.store import write_atomic, write_text_atomic

    aim = prepared.campaign.aim_m or nominal_impact(prepared)
    write_atomic(out / "results.parquet", lambda tmp: results.to_parquet(tmp, index=False))
    summary = {
        "campaign": prepared.campaign.name,
        "launch": _launch_site(prepared.base),
        "aim_m": list(aim),
        **campaign_statistics(results, aim),
        **_body_statistics(prepared, results, aim),
    }
    write_text_atomic(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    if plots and summary["ok"] > 0:
        _write_figures(results, summary, aim, out)
    return summary


def _body_statistics(prepared: Any, results: Any, aim: Any) -> dict[str, Any]:
    """``bodies``: one dispersion block per body of a multi-stage vehicle, else {}."""
    if not prepared.base.get("stages"):
        return {}
    from sixdof.mission.campaign import body_statistics

    return body_statistics(results, prepared.base, prepared.source, aim)


def _launch_site(base: dict[str, Any]) -> dict[str, Any]:
    """Launch point, azimuth and Earth model of the base scenario (for the maps)."""
    launch = base.get("launch") or {}
    site: dict[str, Any] = {k: float(launch.get(k, 0.0)) for k in ("latitude_deg", "longitude_deg")}
    site["azimuth_deg"] = float(launch.get("azimuth_deg", 0.0))
    site["altitude_m"] = float(launch.get("altitude_m", 0.0))
    site["earth"] = str((base.get("earth") or {}).get("model", "flat"))
    return site


def _write_figures(results: Any, summary: dict[str, Any], aim: Any, out: Path) -> None:
    """The figures, drawn into a temporary folder and renamed into ``out`` one by one."""
    from sixdof.dispersion.store import CampaignWriteError
    from sixdof.plots.dispersion_plots import write_dispersion_plots

    scratch = out / ".figures.tmp"
    try:
        for path in write_dispersion_plots(results, summary, aim, scratch):
            os.replace(path, out / path.name)
    except OSError as exc:
        raise CampaignWriteError(str(out), exc.strerror or str(exc)) from None
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _stats_line(summary: dict[str, Any]) -> str:
    parts = []
    for key in ("runs", "ok", "failed"):
        if key in summary:
            parts.append(f"{key} {summary[key]}")
    for key in ("cep_about_aim_m", "cep_about_mean_m"):
        if summary.get(key) is not None:
            parts.append(f"{key} {summary[key]:.2f}")
    return f"{summary['campaign']}: " + ", ".join(parts)
