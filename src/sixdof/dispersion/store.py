"""The results directory of a campaign: chunk files, ``campaign.json``, atomic writes.

Every file is written to a hidden temporary name in its own directory and renamed
(``os.replace``, atomic on POSIX), so a killed or failed write leaves either the old file
or none, never a truncated one; a write that fails stops the campaign
(:class:`CampaignWriteError`, naming the file and the OS error).
"""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd

from sixdof.dispersion.chunking import chunk_size
from sixdof.dispersion.fingerprint import campaign_root, fingerprint, mismatch
from sixdof.errors import ScenarioError

#: Files of a results directory written by ``sixdof mc run`` (and removed by --overwrite).
RESULT_FILES = (
    "results.parquet",
    "summary.json",
    "campaign.json",
    "impact_map.png",
    "histograms.png",
    "sensitivity.png",
    "impact_basemap.png",
    "impacts.kml",
    "impacts.geojson",
)


class CampaignStopped(Exception):
    """A campaign stopped before it finished (finished chunks are kept; resumable)."""


class CampaignWriteError(CampaignStopped):
    """A results file could not be written. Picklable (it crosses process boundaries)."""

    def __init__(self, path: str, reason: str) -> None:
        super().__init__(path, reason)
        self.path, self.reason = path, reason

    def __str__(self) -> str:
        return f"{self.path}: cannot write ({self.reason})"


def write_atomic(path: Path, write: Callable[[Path], Any]) -> None:
    """``write(tmp)`` to a temporary name beside ``path``, then rename it to ``path``."""
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise CampaignWriteError(str(path), exc.strerror or str(exc)) from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text_atomic(path: Path, text: str) -> None:
    write_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))


class ResultStore:
    """The chunk files of one campaign under ``out_dir``."""

    def __init__(self, out_dir: Path, prepared: Any) -> None:
        self.out_dir = out_dir
        self.chunk_dir = out_dir / "chunks"
        self.stamp = out_dir / "campaign.json"
        self.prepared = prepared

    def path(self, chunk: int) -> Path:
        return self.chunk_dir / f"chunk-{chunk:06d}.parquet"

    def done(self) -> set[int]:
        if not self.chunk_dir.is_dir():
            return set()
        return {int(p.stem.split("-")[1]) for p in self.chunk_dir.glob("chunk-*.parquet")}

    def holds_results(self) -> bool:
        return bool(self.done()) or any((self.out_dir / n).exists() for n in RESULT_FILES)

    def check(self, resume: bool = False, overwrite: bool = False) -> None:
        """Refuse a directory that cannot take these results; changes nothing."""
        where = self.out_dir
        if resume and overwrite:
            raise ScenarioError(where, None, None, "give --resume or --overwrite, not both")
        if where.exists() and not where.is_dir():
            raise ScenarioError(where, None, None, "is a file; --out names a results directory")
        if not self.holds_results() or overwrite:
            return
        if not resume:
            raise ScenarioError(
                where,
                None,
                None,
                "already holds results; pass --resume to complete them, --overwrite to "
                "replace them, or choose another --out",
            )
        try:
            recorded = json.loads(self.stamp.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            recorded = None
        why = mismatch(recorded, fingerprint(self.prepared), campaign_root(self.prepared))
        if why is not None:
            raise ScenarioError(
                self.stamp,
                None,
                None,
                f"not resuming: {why}; resuming would mix runs of different inputs: choose "
                f"another --out, or delete {where} (or pass --overwrite) to start afresh",
            )

    def recorded_chunk_size(self) -> int | None:
        """The runs per chunk ``campaign.json`` records (the size of the chunk files
        here; an "auto" campaign resumes with it), or None."""
        try:
            size = json.loads(self.stamp.read_text(encoding="utf-8")).get("chunk_size")
        except (OSError, ValueError, AttributeError):
            return None
        return size if isinstance(size, int) and not isinstance(size, bool) and size > 0 else None

    def open(self, resume: bool = False, overwrite: bool = False) -> None:
        """Check the directory, then create it (or clear it, with ``overwrite``) and write
        ``campaign.json``. A directory that cannot be written is a ScenarioError."""
        self.check(resume, overwrite)
        try:
            if overwrite:
                self._clear()
            self.chunk_dir.mkdir(parents=True, exist_ok=True)
            self.remove_partial()
            record = {**fingerprint(self.prepared), "chunk_size": chunk_size(self.prepared)}
            write_text_atomic(self.stamp, json.dumps(record, indent=2) + "\n")
        except (OSError, CampaignWriteError) as exc:
            reason = exc.reason if isinstance(exc, CampaignWriteError) else exc.strerror
            raise ScenarioError(
                self.out_dir, None, None, f"cannot write the results directory ({reason})"
            ) from None

    def _clear(self) -> None:
        """Remove what an earlier ``sixdof mc run`` wrote here (and nothing else)."""
        for name in RESULT_FILES:
            (self.out_dir / name).unlink(missing_ok=True)
        if self.chunk_dir.is_dir():
            for path in self.chunk_dir.glob("chunk-*.parquet"):
                path.unlink()
        self.remove_partial()

    def remove_partial(self) -> None:
        """Delete temporary files left by writes that did not finish."""
        if not self.out_dir.is_dir():
            return
        for name in RESULT_FILES:
            (self.out_dir / f".{name}.tmp").unlink(missing_ok=True)
        if self.chunk_dir.is_dir():  # chunk-*.tmp: in flight when an older sixdof stopped
            for pattern in (".chunk-*.parquet.tmp", "chunk-*.tmp"):
                for path in self.chunk_dir.glob(pattern):
                    path.unlink(missing_ok=True)
        shutil.rmtree(self.out_dir / ".figures.tmp", ignore_errors=True)

    def write(self, chunk: int, frame: pd.DataFrame) -> None:
        write_atomic(self.path(chunk), lambda tmp: frame.to_parquet(tmp, index=False))

    def collect(self, flown: dict[int, pd.DataFrame] | None = None) -> pd.DataFrame:
        """Every chunk's results, sorted by run: those of ``flown`` (chunk -> results of
        the chunks just flown and written) as they are, the other chunk files read."""
        flown = flown or {}
        done = self.done() | set(flown)
        frames = [flown[k] if k in flown else pd.read_parquet(self.path(k)) for k in sorted(done)]
        return pd.concat(frames, ignore_index=True).sort_values("run", ignore_index=True)
