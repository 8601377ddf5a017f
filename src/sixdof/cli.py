"""Command line: ``sixdof fly``, ``plot``, ``check``, ``mc ...``, ``identify``, ``compare``,
``datcom``
(thin: parse, load, call, write)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from sixdof.cli_aero import aero
from sixdof.cli_common import (
    FLY_RESULTS,
    cli_errors,
    exit_at_interrupt,
    fail,
    figure_columns,
    interrupted,
    prepare_out_dir,
    read_flight_output,
    remove_created,
    warning_lines,
)
from sixdof.cli_export import ExportOption, export, formats_or_fail, write_flight_maps
from sixdof.cli_identify import compare, identify
from sixdof.cli_mc import mc_app
from sixdof.cli_ork import ork
from sixdof.design.datcom_cli import datcom
from sixdof.errors import ScenarioError, ScenarioErrors

if TYPE_CHECKING:
    import pandas as pd

    from sixdof.config.models import Scenario

app = typer.Typer(
    add_completion=False, no_args_is_help=True, help="sixdof: 6-DOF rocket flight simulation."
)
app.add_typer(mc_app, name="mc")
app.command()(identify)
app.command()(compare)
app.command()(datcom)
app.command()(ork)
app.command()(aero)
app.command()(export)


def package_version() -> str:
    """The installed distribution's version, else ``sixdof.__version__`` (source tree)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("sixdof")
    except PackageNotFoundError:
        from sixdof import __version__

        return __version__


def _print_version(value: bool) -> None:
    if value:
        typer.echo(f"sixdof {package_version()}")
        raise typer.Exit()


@app.callback()
def _options(
    version: Annotated[
        bool,
        typer.Option(
            "--version", callback=_print_version, is_eager=True, help="print the version, exit"
        ),
    ] = False,
) -> None:
    """sixdof: 6-DOF rocket flight simulation."""


def load_or_fail(path: Path) -> Scenario:
    """The validated scenario, or one ``error:`` line (exit 2)."""
    import sixdof

    try:
        return sixdof.load_scenario(path)
    except (ScenarioError, ScenarioErrors) as exc:
        fail(exc)
    except UnicodeDecodeError as exc:
        fail(ScenarioError(path, None, None, f"not UTF-8 text ({exc.reason} at byte {exc.start})"))


@app.command()
def fly(
    scenario: Annotated[
        Path, typer.Argument(help="scenario TOML file, or an OpenRocket .ork design (--motors)")
    ],
    out: Annotated[Path, typer.Option("--out", "-o", help="output directory")] = Path("out"),
    plots: Annotated[bool, typer.Option("--plots", help="also write the PNG figures")] = False,
    overwrite: Annotated[
        bool, typer.Option("--overwrite", help="replace the results already in --out")
    ] = False,
    export_maps: ExportOption = "",
    motors: Annotated[
        Path | None, typer.Option("--motors", help="an .ork's motor files (.eng/.rse)")
    ] = None,
    config: Annotated[
        str | None,
        typer.Option("--config", help="an .ork's motor configuration: id, name or motor"),
    ] = None,
) -> None:
    """Fly SCENARIO; write trajectory.csv/.parquet and summary.json into --out (and
    trajectory.kml/.geojson with --export).

    An OpenRocket .ork is imported first as by `sixdof ork` (--motors, --config), into
    --out/scenario/, and that scenario flown. An --out holding earlier results is refused
    unless --overwrite is given."""
    formats = formats_or_fail(export_maps)
    with warning_lines():  # the predictions' notes as warning: lines
        if scenario.suffix.lower() == ".ork":
            from sixdof.cli_ork import import_to_fly

            scenario, created = import_to_fly(scenario, motors, config, out, overwrite)
            loaded = load_or_fail(scenario)
        else:
            for key, value in (("--motors", motors), ("--config", config)):
                if value is not None:
                    fail(
                        ScenarioError(
                            scenario, key, str(value),
                            "only for an OpenRocket .ork design; a scenario names its "
                            "motor in [vehicle.motor]",
                        )
                    )  # fmt: skip
            loaded = load_or_fail(scenario)
            created = prepare_out_dir(out, FLY_RESULTS, overwrite)
        fly_loaded(loaded, scenario, out, plots, overwrite, formats, created)


def fly_loaded(
    loaded: Scenario,
    scenario: Path,
    out: Path,
    plots: bool,
    overwrite: bool,
    formats: tuple[str, ...],
    created: list[Path],
) -> None:
    """Fly the loaded ``scenario`` into ``out`` (checked by ``prepare_out_dir``, which
    created ``created``): the results, the summary line, the flight's warnings, the exit
    code of a failed or incomplete flight."""
    import sixdof
    from sixdof.compile_notice import warn_if_compiling
    from sixdof.recovery import print_warnings

    if loaded.stages is not None:  # a multi-stage vehicle: every body (docs/stages.md)
        from sixdof.cli_stages import fly_staged

        return fly_staged(loaded, scenario, out, plots, formats, created)
    try:
        with exit_at_interrupt(created):
            warn_if_compiling()
            trajectory = sixdof.fly(loaded, source=scenario)
    except (ScenarioError, ScenarioErrors) as exc:
        remove_created(created)
        fail(exc)
    except KeyboardInterrupt:  # raised by code, not by the signal (exit_at_interrupt)
        remove_created(created)
        interrupted()
    s = trajectory.summary
    with cli_errors():
        written = trajectory.write(out)
        if plots:
            written += write_figures(out, trajectory.to_dataframe(), s)
        elif overwrite:
            remove_stale_figures(out)
        if formats:
            site = {**s, "launch": trajectory.launch_site}
            written += write_flight_maps(out, trajectory.to_dataframe(), site, formats)
        elif overwrite:
            remove_stale_maps(out)
    typer.echo(_summary_line(s))
    for path in written:
        typer.echo(f"wrote {path}")
    print_warnings(s)
    if s["status"] == "failed":
        typer.echo(f"flight failed: {s['status_message']}", err=True)
        raise typer.Exit(code=1)
    if s["status"] == "max_time" and loaded.simulation.stop_at_impact:
        typer.echo(
            f"flight incomplete: {s['status_message']}; the figures above are at the end, "
            "not at impact (raise simulation.max_time_s)",
            err=True,
        )
        raise typer.Exit(code=1)


@app.command()
def plot(out: Annotated[Path, typer.Argument(help="directory written by `sixdof fly`")]) -> None:
    """Write the figures for a flight already in OUT (trajectory.parquet, summary.json)."""
    from sixdof.cli_stages import plot_staged

    for path in plot_staged(out) or write_plots(out):
        typer.echo(f"wrote {path}")


@app.command()
def check(scenario: Annotated[Path, typer.Argument(help="scenario TOML file")]) -> None:
    """Validate SCENARIO without flying it (the pre-flight checks of `fly` included);
    warn of guidance that the configuration shows can never act before its first
    recovery deployment (sixdof.guidance_window)."""
    from sixdof.config.preflight import check_before_flight
    from sixdof.guidance_window import preflight_warnings

    with warning_lines():
        loaded = load_or_fail(scenario)
    try:
        check_before_flight(loaded, record=True, source=scenario)
    except (ScenarioError, ScenarioErrors) as exc:
        fail(exc)
    if loaded.stages is None:
        for text in preflight_warnings(loaded):
            typer.echo(f"warning: {text}", err=True)
    typer.echo(f"{scenario}: ok")


def write_plots(out: Path) -> list[Path]:
    """Figures of the flight in ``out`` (trajectory.parquet, summary.json); a missing or
    corrupt file, or an unwritable ``out``, is one ``error:`` line (exit 2)."""
    frame, summary = read_flight_output(out, figure_columns())
    with cli_errors():
        return write_figures(out, frame, summary)


def remove_stale_figures(out: Path) -> None:
    """Remove the flight figures an earlier run left in ``out``: once its data are
    replaced they describe another flight."""
    from sixdof.plots.trajectory_plots import FIGURES

    for stem in FIGURES:
        (out / f"{stem}.png").unlink(missing_ok=True)


def remove_stale_maps(out: Path) -> None:
    """Remove the maps an earlier run left in ``out`` (they describe another flight)."""
    from sixdof.cli_export import FLIGHT_STEM
    from sixdof.io.export import WRITERS

    for suffix, _ in WRITERS.values():
        (out / f"{FLIGHT_STEM}{suffix}").unlink(missing_ok=True)


def write_figures(out: Path, frame: pd.DataFrame, summary: dict[str, Any]) -> list[Path]:
    """The flight figures of one trajectory, each written whole or not at all
    (:func:`sixdof.io.atomic.write_files_atomic`)."""
    from sixdof.io.atomic import write_files_atomic
    from sixdof.plots import write_flight_plots

    label = summary.get("name") or "flight"
    return write_files_atomic(
        out, lambda staging: write_flight_plots({label: frame}, staging, {label: summary})
    )


def _summary_line(s: dict) -> str:
    apogee = s["apogee_m"]
    at = "range" if s["status"] in ("impact", "landing") else "ground distance at the end"
    parts = [
        f"{s['name']}: {s['status']}",
        f"flight time {s['flight_time_s']:.2f} s",
        f"{at} {s['range_m']:.1f} m",
        f"cross-range {s['cross_range_m']:.1f} m ({s['dispersion_angle_deg']:.2f} deg)",
        f"apogee {apogee:.1f} m" if apogee is not None else "no apogee",
        f"max Mach {s['max_mach']:.3f}",
        f"max load factor {s['max_load_factor_g']:.2f} g",
    ]
    return ", ".join(parts)


def main() -> None:  # pragma: no cover - console entry point
    sys.exit(app())


if __name__ == "__main__":  # pragma: no cover - `python -m sixdof.cli`
    main()
