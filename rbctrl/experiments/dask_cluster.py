"""Campaigns on a Dask cluster: an executor from a scheduler address.

:func:`rbctrl.experiments.campaign.run_campaign` takes any ``concurrent.futures.Executor``; this
gives the one of a running Dask scheduler, so a campaign moves to a cluster by its address alone
(``dask scheduler`` prints it, e.g. ``tcp://10.0.0.5:8786``; start ``dask worker ADDRESS``
on each machine with rbctrl installed and the robot's files at the same paths). Results
equal a serial run's: every job carries its own seed.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from concurrent.futures import Executor

from rbctrl.errors import InvalidInputError

__all__ = ["dask_executor"]


@contextlib.contextmanager
def dask_executor(address: str, *, timeout: float = 30.0) -> Iterator[Executor]:
    """Connect to the Dask scheduler at ``address``; yield its executor; disconnect.

    Args:
        address: Scheduler address (``tcp://host:8786``, or a ``LocalCluster``'s
            ``scheduler_address``).
        timeout: Seconds to wait for the connection [s].

    Raises:
        InvalidInputError: ``distributed`` is not installed (``pip install distributed``),
            or no scheduler answers at ``address`` within ``timeout``.
    """
    try:
        import distributed
    except ImportError as exc:  # pragma: no cover - distributed is a test dependency
        raise InvalidInputError(
            "a Dask scheduler needs the 'distributed' package (pip install distributed)",
            value=address,
        ) from exc
    try:
        client = distributed.Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InvalidInputError(
            f"cannot reach a Dask scheduler at {address!r}: {exc}", value=address
        ) from exc
    try:
        yield client.get_executor()
    finally:
        client.close()
