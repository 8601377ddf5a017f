"""``sixdof ork DESIGN.ork --motors DIR --out DIR``: an OpenRocket design -> a scenario
that ``sixdof fly`` flies; and the import of ``sixdof fly DESIGN.ork`` (docs/openrocket.md)."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Annotated

import typer

from sixdof.cli_common import cli_errors, fail, prepare_out_dir
from sixdof.errors import ScenarioError, ScenarioErrors

#: The files of ``sixdof ork`` whose presence marks a directory as holding an import.
ORK_RESULTS = ("scenario.toml", "stack_0.toml")


def ork(
    design: Annotated[Path, typer.Argument(help="OpenRocket .ork design")],
    motors: Annotated[
        Path | None, typer.Option("--motors", help="directory of .eng/.rse motor files")
    ] = None,
    out: Annotated[Path, typer.Option("--out", "-o", help="output directory")] = Path("out"),
    config: Annotated[
        str | None,
        typer.Option("--config", help="motor configuration: id (8+ characters), name or motor"),
    ] = None,
    overwrite: Annotated[
        bool, typer.Option("--overwrite", help="replace an earlier import in --out")
    ] = False,
) -> None:
    """Import DESIGN: write --out/scenario.toml (+ the motor's .eng) for `sixdof fly`, and
    --out/stack_K.toml (geometry and dry mass of stages 0..K)."""
    from sixdof.design.openrocket_flight import import_design

    prepare_out_dir(out, ORK_RESULTS, overwrite)
    try:
        with cli_errors():
            written, notes = import_design(design, motors, out, config)
    except (ScenarioError, ScenarioErrors) as exc:
        fail(exc)
    for note in notes:
        typer.echo(f"note: {note}")
    for path in written:
        typer.echo(f"wrote {path}")


#: The directory of ``sixdof fly DESIGN.ork --out OUT`` that holds the imported scenario.
FLY_SCENARIO_DIR = "scenario"


def import_to_fly(
    design: Path, motors: Path | None, config: str | None, out: Path, overwrite: bool
) -> tuple[Path, list[Path]]:
    """``sixdof fly DESIGN.ork``'s import: ``import_design`` (as ``sixdof ork``) into
    OUT/scenario/, to be flown as ``sixdof fly OUT/scenario/scenario.toml``. OUT is checked
    first (``prepare_out_dir``: earlier flight results or an earlier import there are kept
    unless ``overwrite``); the import is staged in a directory inside OUT and its files
    moved into OUT/scenario/ only once it is whole, so an import that fails or is
    interrupted leaves nothing behind. Returns (the scenario file, directories created)."""
    from sixdof.cli_common import FLY_RESULTS, remove_created
    from sixdof.design.openrocket_flight import import_design

    if motors is None:
        fail(
            ScenarioError(
                design, "--motors", None,
                "expected the directory of the design's motor files (.eng/.rse) to fly it: "
                "sixdof fly DESIGN.ork --motors DIR --out OUT",
            )
        )  # fmt: skip
    target = out / FLY_SCENARIO_DIR
    held = (*FLY_RESULTS, *(f"{FLY_SCENARIO_DIR}/{name}" for name in ORK_RESULTS))
    created = prepare_out_dir(out, held, overwrite)
    made_target = not target.exists()
    staging = Path(tempfile.mkdtemp(prefix=".import-", dir=out))
    try:
        with cli_errors():
            try:
                written, notes = import_design(design, motors, staging, config, shown=target)
            except (ScenarioError, ScenarioErrors) as exc:
                fail(exc)
            if target.exists() and not target.is_dir():
                fail(ScenarioError(target, None, None, "is a file; expected a directory"))
            target.mkdir(exist_ok=True)
            moved = [target / p.name for p in written]
            for source, dest in zip(written, moved, strict=True):
                os.replace(source, dest)
    except BaseException:  # typer.Exit of an error line or of Ctrl-C (cli_errors)
        shutil.rmtree(staging, ignore_errors=True)
        if made_target:
            shutil.rmtree(target, ignore_errors=True)
        remove_created(created)
        raise
    staging.rmdir()
    for note in notes:
        typer.echo(f"note: {note}")
    for path in moved:
        typer.echo(f"wrote {path}")
    scenario = target / "scenario.toml"
    typer.echo(
        f"imported {design.name} into {target}; to edit it and fly it again: "
        f"sixdof fly {scenario} --out DIR"
    )
    return scenario, created
