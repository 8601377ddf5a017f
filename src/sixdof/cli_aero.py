"""``sixdof aero DESIGN --out DIR``: the aerodynamic table of a design, its static margin
and figures of every coefficient, to check before flying (docs/aerodynamics.md §7)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from sixdof.cli_common import cli_errors, fail, prepare_out_dir, remove_created, warning_lines
from sixdof.errors import ScenarioError, ScenarioErrors

if TYPE_CHECKING:
    from sixdof.design.overview import DesignTable

#: The files ``sixdof aero`` may write into --out.
AERO_RESULTS = (
    "aerodynamics.toml",
    "static_margin_mach.csv",
    "static_margin_time.csv",
    "coefficients_vs_mach.png",
    "coefficients_vs_alpha.png",
    "static_margin.png",
)


def aero(
    design: Annotated[
        Path, typer.Argument(help="scenario .toml, Missile DATCOM for006.dat or OpenRocket .ork")
    ],
    out: Annotated[Path, typer.Option("--out", "-o", help="output directory")] = Path("out"),
    motors: Annotated[
        Path | None, typer.Option("--motors", help="motor files of an .ork (.eng/.rse)")
    ] = None,
    config: Annotated[
        str | None,
        typer.Option("--config", help="an .ork's motor configuration (id, name or motor)"),
    ] = None,
    overwrite: Annotated[bool, typer.Option("--overwrite", help="replace earlier results")] = False,
) -> None:
    """Write DESIGN's coefficient table (aerodynamics.toml), its static margin against Mach
    (static_margin_mach.csv) and, with a motor, along the flight to apogee
    (static_margin_time.csv), and figures of every coefficient against Mach and incidence."""
    from sixdof.design.overview import load_design, margin_vs_mach, margin_vs_time

    try:
        with warning_lines():
            table = load_design(design, motors, config)
    except (ScenarioError, ScenarioErrors) as exc:
        fail(exc)
    except OSError as exc:
        fail(ScenarioError(design, None, None, f"cannot read ({exc.strerror or exc})"))
    created = prepare_out_dir(out, AERO_RESULTS, overwrite)
    by_mach = margin_vs_mach(table)
    by_time = None
    if table.scenario is not None:
        from sixdof.compile_notice import warn_if_compiling

        try:
            warn_if_compiling()
            by_time = margin_vs_time(table)
        except (ScenarioError, ScenarioErrors) as exc:
            remove_created(created)
            fail(exc)
    try:
        with cli_errors():
            written = _write(table, by_mach, by_time, out, overwrite)
    except typer.Exit:
        remove_created(created)
        raise
    _echo_summary(table, by_mach, by_time)
    for path in written:
        typer.echo(f"wrote {path}")


def _write(
    table: DesignTable,
    by_mach: dict[str, list[float]],
    by_time: dict[str, list[float]] | None,
    out: Path,
    overwrite: bool,
) -> list[Path]:
    from sixdof.design.overview import csv_text, table_toml
    from sixdof.io.atomic import write_text_atomic
    from sixdof.plots import aero_plots

    written = [
        write_text_atomic(out / "aerodynamics.toml", table_toml(table)),
        write_text_atomic(out / "static_margin_mach.csv", csv_text(by_mach)),
    ]
    if by_time is not None:
        written.append(write_text_atomic(out / "static_margin_time.csv", csv_text(by_time)))
    written.append(aero_plots.coefficients_vs_mach(table.aero, out / "coefficients_vs_mach.png"))
    alpha = aero_plots.coefficients_vs_incidence(table.aero, out / "coefficients_vs_alpha.png")
    written += [alpha] if alpha is not None else []
    written.append(aero_plots.static_margin(by_mach, by_time, out / "static_margin.png"))
    if overwrite:  # an earlier run's files this design does not produce
        for name in set(AERO_RESULTS) - {p.name for p in written}:
            (out / name).unlink(missing_ok=True)
    return written


def _echo_summary(
    table: DesignTable, by_mach: dict[str, list[float]], by_time: dict[str, list[float]] | None
) -> None:
    import math

    a = table.aero
    margins = [v for k, col in by_mach.items() if k.startswith("margin") for v in col]
    finite = [v for v in margins if math.isfinite(v)]
    span = f"{min(finite):.2f} to {max(finite):.2f} cal" if finite else "undefined (no cz_alpha)"
    typer.echo(
        f"{table.source}: {table.kind}, {len(a['mach'])} Mach x "
        f"{len(a.get('alpha_deg', [0.0]))} alpha, {len(a['coefficients'])} coefficients, "
        f"Mach {min(a['mach']):g}-{max(a['mach']):g}; static margin {span}"
    )
    if by_time is not None:
        t, m = by_time["time_s"], by_time["margin_cal"]
        low = min(range(len(m)), key=lambda i: m[i])
        typer.echo(
            f"along the flight to apogee ({t[-1]:.2f} s): lowest margin {m[low]:.2f} cal "
            f"at {t[low]:.2f} s (Mach {by_time['mach'][low]:.2f})"
        )
    for note in table.notes:
        typer.echo(f"note: {note}")
