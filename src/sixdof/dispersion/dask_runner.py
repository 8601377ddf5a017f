"""Campaign chunks on a Dask cluster: the address checked before anything, the scheduler
reached (within a timeout) before the results directory is touched, a lost scheduler
reported in one line."""

from __future__ import annotations

import logging
import re
from collections.abc import Callable, Generator, Iterator
from concurrent.futures import CancelledError
from contextlib import contextmanager, suppress
from pathlib import Path
from typing import Any

import pandas as pd

from sixdof.dispersion.store import CampaignStopped, ResultStore
from sixdof.errors import ScenarioError

#: The transports of ``distributed``; HOST a name, IPv4 or [IPv6]; PORT 1..65535.
ADDRESS = re.compile(r"(tcp|tls|ws|wss|ucx)://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):(\d{1,5})")
CONNECT_TIMEOUT_S = 10.0


def check_address(address: str, source: Path) -> None:
    """A ScenarioError unless ``address`` reads PROTOCOL://HOST:PORT."""
    match = ADDRESS.fullmatch(address)
    if match is None or not 1 <= int(match.group(3)) <= 65535:
        raise ScenarioError(
            source, "--scheduler", address, "expected a Dask scheduler address tcp://HOST:PORT"
        )


@contextmanager
def _quiet_distributed() -> Iterator[None]:
    """distributed logs connection trouble itself (tracebacks included, on loggers with
    levels of their own); we report it in one line instead."""
    names = [n for n in logging.root.manager.loggerDict if n.split(".")[0] == "distributed"]
    loggers = [logging.getLogger(n) for n in ["distributed", *names]]
    levels = [logger.level for logger in loggers]
    for logger in loggers:
        logger.setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for logger, level in zip(loggers, levels, strict=True):
            logger.setLevel(level)


def connect(address: str, source: Path, timeout_s: float = CONNECT_TIMEOUT_S) -> Any:
    """A ``distributed.Client`` of the scheduler at ``address``, or a one-line
    ScenarioError naming it if it cannot be reached within ``timeout_s``."""
    check_address(address, source)
    from distributed import Client

    with _quiet_distributed():
        try:
            return Client(address, timeout=timeout_s)
        except (OSError, TimeoutError, ValueError) as exc:
            raise ScenarioError(
                source,
                "--scheduler",
                address,
                f"cannot reach the Dask scheduler within {timeout_s:g} s ({_why(exc)})",
            ) from None


def close(client: Any) -> None:
    # A lost scheduler: nothing left to close cleanly.
    with _quiet_distributed(), suppress(Exception):
        client.close(timeout=2)


def dask_results(
    client: Any,
    store: ResultStore,
    chunks: list[int],
    run_chunk: Callable[[Any, int], pd.DataFrame],
) -> Generator[tuple[int, pd.DataFrame], None, None]:
    """Fly the chunks on the cluster (whose workers need not share our disk); the chunks
    come back here to be written, and are yielded (chunk, results). Stops at the first
    failed write or if the scheduler is lost (:class:`CampaignStopped`); cancels the
    remaining chunks whatever stops it."""
    from distributed import as_completed

    address = getattr(client.scheduler, "address", None) or "?"
    futures: dict[Any, int] = {}
    try:
        with _quiet_distributed():
            remote = client.scatter(store.prepared, broadcast=True)
            futures = {client.submit(run_chunk, remote, k, pure=False): k for k in chunks}
            for future in as_completed(futures):
                frame = future.result()
                chunk = futures.pop(future)
                store.write(chunk, frame)
                yield chunk, frame
    except (CancelledError, OSError, TimeoutError) as exc:
        raise CampaignStopped(f"lost the Dask scheduler at {address} ({_why(exc)})") from None
    finally:
        if futures:  # stopped early: leave nothing queued on the cluster
            with _quiet_distributed(), suppress(Exception):  # a lost scheduler
                client.cancel(list(futures), force=True)


def _why(exc: BaseException) -> str:
    """The exception's message on one line."""
    return " ".join(str(exc).split()) or type(exc).__name__
