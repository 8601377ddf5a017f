"""``sixdof mc``: Monte Carlo campaigns (run, stats, replay)."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Annotated, Any

import typer

from sixdof.errors import ScenarioError, ScenarioErrors

mc_app = typer.Typer(
    add_completion=False, no_args_is_help=True, help="Monte Carlo impact-dispersion campaigns."
)


def _fail(exc: Exception) -> None:
    typer.echo(f"error: {exc}", err=True)
    raise typer.Exit(code=2)


def _load(campaign: Path) -> Any:
    from sixdof.dispersion.sampling import load_campaign

    try:
        return load_campaign(campaign)
    except (ScenarioError, ScenarioErrors) as exc:
        _fail(exc)


@mc_app.command("run")
def run(
    campaign: Annotated[Path, typer.Argument(help="campaign TOML file")],
    out: Annotated[Path, typer.Option("--out", "-o", help="results directory")] = Path("mc"),
    workers: Annotated[int, typer.Option(help="local processes (default: all cores)")] = 0,
    scheduler: Annotated[str, typer.Option(help="Dask scheduler, tcp://HOST:PORT")] = "",
    resume: Annotated[bool, typer.Option("--resume", help="complete an interrupted run")] = False,
    plots: Annotated[bool, typer.Option("--plots/--no-plots", help="write the figures")] = True,
) -> None:
    """Fly every run of CAMPAIGN; write OUT/results.parquet, summary.json and figures."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeRemainingColumn,
    )

    from sixdof.dispersion.runner import run_campaign

    prepared = _load(campaign)
    start = time.perf_counter()
    columns = (
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[rate]:.0f} runs/s"),
        TimeRemainingColumn(),
    )
    with Progress(*columns, transient=False) as bar:
        task = bar.add_task(prepared.campaign.name, total=prepared.campaign.runs, rate=0.0)
        done = [0]

        def advance(n: int) -> None:
            done[0] += n
            rate = done[0] / max(time.perf_counter() - start, 1e-9)
            bar.update(task, advance=n, rate=rate)

        try:
            results = run_campaign(
                prepared,
                out,
                workers=workers or None,
                scheduler=scheduler or None,
                resume=resume,
                progress=advance,
            )
        except (ScenarioError, ScenarioErrors) as exc:
            _fail(exc)
    elapsed = time.perf_counter() - start
    summary = _finish(prepared, results, out, plots)
    typer.echo(_stats_line(summary) + f" ({done[0]} runs flown in {elapsed:.1f} s)")


@mc_app.command("stats")
def stats(
    results: Annotated[Path, typer.Argument(help="results.parquet or a results directory")],
    aim: Annotated[tuple[float, float] | None, typer.Option(help="aim point x y, m")] = None,
) -> None:
    """Print the dispersion statistics of a results table as JSON."""
    import pandas as pd

    path = results / "results.parquet" if results.is_dir() else results
    if not path.is_file():
        _fail(ScenarioError(path, None, None, "no such results file"))
    frame = pd.read_parquet(path)
    if aim is None:
        saved = path.parent / "summary.json"
        aim = tuple(json.loads(saved.read_text())["aim_m"]) if saved.is_file() else (0.0, 0.0)
    typer.echo(json.dumps(campaign_statistics(frame, aim), indent=2))


@mc_app.command("replay")
def replay(
    campaign: Annotated[Path, typer.Argument(help="campaign TOML file")],
    run_number: Annotated[int, typer.Option("--run", help="run number to fly again")],
    out: Annotated[Path, typer.Option("--out", "-o")] = Path("replay"),
    plots: Annotated[bool, typer.Option("--plots", help="also write the figures")] = False,
) -> None:
    """Fly one run of CAMPAIGN again with its full trajectory (and its scenario file)."""
    import tomli_w

    from sixdof.dispersion.sampling import run_scenario, sample_run
    from sixdof.simulate import fly

    prepared = _load(campaign)
    if not 0 <= run_number < prepared.campaign.runs:
        _fail(
            ScenarioError(
                campaign, "--run", run_number, f"expected 0 <= run < {prepared.campaign.runs}"
            )
        )
    try:
        scenario, inputs = run_scenario(prepared, run_number)
    except (ScenarioError, ScenarioErrors) as exc:
        _fail(exc)
    trajectory = fly(scenario)
    written = trajectory.write(out)
    raw, _ = sample_run(prepared, run_number)
    (out / "scenario.toml").write_text(tomli_w.dumps(_toml_ready(raw)), encoding="utf-8")
    (out / "inputs.json").write_text(json.dumps(inputs, indent=2) + "\n", encoding="utf-8")
    if plots:
        from sixdof.cli import write_plots

        written += write_plots(out)
    typer.echo(
        f"run {run_number}: range {trajectory.summary['range_m']:.1f} m, "
        f"cross-range {trajectory.summary['cross_range_m']:.1f} m"
    )
    for path in [*written, out / "scenario.toml", out / "inputs.json"]:
        typer.echo(f"wrote {path}")


def _toml_ready(data: Any) -> Any:
    if isinstance(data, dict):
        return {k: _toml_ready(v) for k, v in data.items() if v is not None}
    if isinstance(data, (list, tuple)):
        return [_toml_ready(v) for v in data]
    return data


def campaign_statistics(results: Any, aim: Any) -> dict[str, Any]:
    """Dispersion statistics (``dispersion.statistics``) and input sensitivities
    (``dispersion.sensitivity``) of a results table."""
    from sixdof.dispersion.sensitivity import input_sensitivity
    from sixdof.dispersion.statistics import dispersion_summary

    return {**dispersion_summary(results, aim), "sensitivity": input_sensitivity(results)}


def _finish(prepared: Any, results: Any, out: Path, plots: bool) -> dict[str, Any]:
    from sixdof.dispersion.runner import nominal_impact

    aim = prepared.campaign.aim_m or nominal_impact(prepared)
    results.to_parquet(out / "results.parquet", index=False)
    summary = {
        "campaign": prepared.campaign.name,
        "aim_m": list(aim),
        **campaign_statistics(results, aim),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    if plots:
        from sixdof.plots.dispersion_plots import write_dispersion_plots

        write_dispersion_plots(results, summary, aim, out)
    return summary


def _stats_line(summary: dict[str, Any]) -> str:
    parts = [f"{summary['campaign']}:"]
    for key in ("runs", "ok", "failed"):
        if key in summary:
            parts.append(f"{key} {summary[key]}")
    for key in ("cep_about_aim_m", "cep_about_mean_m"):
        if key in summary:
            parts.append(f"{key} {summary[key]:.2f}")
    return ", ".join(parts)
