"""What the ``sixdof`` commands share: one-line errors, the output directory, and reading
back a flight written by ``sixdof fly``.

Exit codes: 0 done; 1 the flight itself failed; 2 an ``error:`` line (bad input, an output
location that cannot be used or written, a corrupt results file); 130 interrupted.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import sys
import tempfile
import warnings
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

import typer

from sixdof import entry
from sixdof.entry import EXIT_INTERRUPTED
from sixdof.errors import ScenarioError

if TYPE_CHECKING:
    import pandas as pd

EXIT_ERROR = 2

#: The files of ``sixdof fly`` whose presence marks a directory as holding results.
FLY_RESULTS = ("summary.json", "trajectory.csv", "trajectory.parquet")

_FLY_OUTPUT = "written by `sixdof fly`"


def fail(exc: Exception | str) -> NoReturn:
    """Print ``error: EXC`` on stderr (one ``error:`` line per problem) and exit 2."""
    for line in str(exc).splitlines() or [""]:  # several problems: one error line each
        typer.echo(f"error: {line}", err=True)
    raise typer.Exit(code=EXIT_ERROR)


def interrupted() -> NoReturn:
    """Print ``interrupted`` on stderr and exit 130 (128 + SIGINT, as shells do)."""
    typer.echo("interrupted", err=True)
    entry.interrupt_reported = True  # so the entry point does not print it again
    raise typer.Exit(code=EXIT_INTERRUPTED)


@contextlib.contextmanager
def exit_at_interrupt(created: Sequence[Path]) -> Iterator[None]:
    """While nothing is being written: Ctrl-C removes the directories made for the output,
    prints ``interrupted`` and exits 130 at once. A KeyboardInterrupt in its stead can be
    swallowed by CPython when it lands in a finaliser ("Exception ignored in ..."), which
    was seen during numba's first compile; an exit from the handler cannot be."""

    def leave(signum: int, frame: object) -> None:
        remove_created(created)
        sys.stderr.write("interrupted\n")
        sys.stderr.flush()
        os._exit(EXIT_INTERRUPTED)

    previous = signal.signal(signal.SIGINT, leave)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


@contextlib.contextmanager
def warning_lines() -> Iterator[None]:
    """Every UserWarning raised inside (a geometry prediction's ``Prediction.warnings``:
    ``design.fin_limits``, ``design.boattail_limits``, ...; a DATCOM import's) printed on
    stderr as a ``warning: TEXT`` line when it is raised, once per text, as
    ``sixdof.recovery.print_warnings`` prints a flight's; other warnings as before."""
    seen: set[str] = set()
    shown = warnings.showwarning

    def show(message: Warning | str, category: type[Warning], *args: Any, **kw: Any) -> None:
        if not issubclass(category, UserWarning):
            shown(message, category, *args, **kw)
        elif str(message) not in seen:
            seen.add(str(message))
            typer.echo(f"warning: {message}", err=True)

    with warnings.catch_warnings():
        warnings.simplefilter("always", UserWarning)  # dedup by text here, not by location
        warnings.showwarning = show
        yield


def os_error(exc: OSError, path: str | Path | None = None, doing: str = "cannot write") -> str:
    """``PATH: DOING (STRERROR)`` for an OSError (its own file name where it has one)."""
    where = exc.filename if exc.filename is not None else path
    return str(ScenarioError(where, None, None, f"{doing} ({exc.strerror or exc})"))


@contextlib.contextmanager
def cli_errors(doing: str = "cannot write") -> Iterator[None]:
    """Turn an OSError into one ``error:`` line (exit 2) and Ctrl-C into ``interrupted``
    (exit 130), with no traceback."""
    try:
        yield
    except OSError as exc:
        fail(os_error(exc, doing=doing))
    except KeyboardInterrupt:
        interrupted()


def prepare_out_dir(out: Path, results: Sequence[str] = (), overwrite: bool = True) -> list[Path]:
    """Check ``out`` before anything is computed: it must be (or become) a directory that
    takes a new file, and must not hold any of ``results`` unless ``overwrite``. Creates
    it; returns the directories created, innermost first (see :func:`remove_created`)."""
    if out.exists() and not out.is_dir():
        fail(ScenarioError(out, None, None, "is a file; expected a directory for the results"))
    held = [name for name in results if (out / name).exists()] if out.is_dir() else []
    if held and not overwrite:
        fail(
            ScenarioError(
                out,
                None,
                None,
                f"holds earlier results ({', '.join(held)}); expected a new or empty "
                "directory, or --overwrite to replace them",
            )
        )
    created = [p for p in (out, *out.parents) if not p.exists()]
    try:
        out.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=out).close()  # read-only file system, permissions
    except OSError as exc:
        fail(os_error(exc, out, "cannot write the results here"))
    return created


def remove_created(created: Sequence[Path]) -> None:
    """Remove the directories :func:`prepare_out_dir` created, if still empty."""
    for directory in created:
        try:
            directory.rmdir()
        except OSError:
            return


def figure_columns() -> list[str]:
    """Trajectory columns the flight figures need (the union over the figures)."""
    from sixdof.plots.trajectory_plots import FIGURES

    return list(dict.fromkeys(c for _, columns in FIGURES.values() for c in columns))


def read_flight_output(directory: Path, columns: Sequence[str]) -> tuple[pd.DataFrame, dict]:
    """``trajectory.parquet`` (with at least ``columns``) and ``summary.json`` of a flight
    in ``directory``; a missing or corrupt file is one ``error:`` line naming it."""
    table, summary = directory / "trajectory.parquet", directory / "summary.json"
    if not table.is_file() or not summary.is_file():
        fail(
            ScenarioError(
                directory, None, None, f"expected trajectory.parquet and summary.json {_FLY_OUTPUT}"
            )
        )
    return _read_table(table, columns), read_summary(summary)


def _read_table(path: Path, columns: Sequence[str]) -> pd.DataFrame:
    import pandas as pd
    import pyarrow as pa

    try:
        frame = pd.read_parquet(path)
    except (OSError, ValueError, pa.ArrowException) as exc:
        fail(
            ScenarioError(
                path,
                None,
                None,
                f"unreadable ({_first_line(exc)}); expected the Parquet table {_FLY_OUTPUT}",
            )
        )
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        fail(ScenarioError(path, "missing columns", missing, f"expected the columns {_FLY_OUTPUT}"))
    if frame.empty:
        fail(ScenarioError(path, None, None, f"no rows; expected the trajectory {_FLY_OUTPUT}"))
    return frame


def read_summary(path: Path) -> dict[str, Any]:
    """``summary.json`` of ``sixdof fly``, checked for the keys every summary has."""
    doc = f"the summary.json {_FLY_OUTPUT}"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        fail(os_error(exc, path, "cannot read the file"))
    except ValueError as exc:  # JSONDecodeError, UnicodeDecodeError
        fail(ScenarioError(path, None, None, f"not JSON ({_first_line(exc)}); expected {doc}"))
    if not isinstance(data, dict):
        fail(
            ScenarioError(
                path, None, None, f"a JSON {type(data).__name__}; expected an object, {doc}"
            )
        )
    checks: dict[str, type | tuple[type, ...]] = {
        "name": str,
        "status": str,
        "flight_time_s": (int, float),
    }
    for key, kind in checks.items():
        value = data.get(key)
        if not isinstance(value, kind) or isinstance(value, bool):
            what = "text" if kind is str else "a number"
            fail(ScenarioError(path, key, value, f"expected {what}, as in {doc}"))
    for event in ("rail_exit", "burnout", "apogee", "impact"):
        if data.get(event) is not None and not isinstance(data[event], dict):
            fail(
                ScenarioError(path, event, data[event], f"expected an object or null, as in {doc}")
            )
    return data


def _first_line(exc: Exception) -> str:
    lines = str(exc).strip().splitlines()
    return lines[0] if lines else type(exc).__name__
