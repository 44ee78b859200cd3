"""Chunks as Dask tasks: a given ``Client``, a ``LocalCluster`` on 127.0.0.1, or a scheduler address.

Dask is imported only here, and only when asked for. Each chunk is one task (one batch on the
worker's own model pool), carrying the :class:`~pinarm.sweep.case.Case` with it. A task whose
worker dies is retried (:data:`RETRIES`); a chunk that still cannot be run is reported
as lost, and the finished chunks are kept.
"""

from __future__ import annotations

import contextlib
import logging
import uuid
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import numpy as np

from pinarm.errors import ConfigurationError
from pinarm.sweep.case import Case, ChunkOutput, run_chunk

CONNECT_TIMEOUT = 5.0
"""How long to wait for a scheduler address to answer [s]."""

RETRIES = 2
"""How many times a chunk is resubmitted after its worker died or it failed."""

Task = tuple[np.ndarray, dict[str, np.ndarray], tuple[int, ...]]
"""One chunk: the rollouts' indices, their parameter columns, the indices to keep."""


def _dask() -> Any:
    try:
        import dask.distributed as distributed
    except ImportError as err:
        raise ConfigurationError(
            "Dask is needed for client= or scheduler=; install it with pip install 'pinarm[dask]'"
        ) from err
    return distributed


@contextlib.contextmanager
def connect(client: Any, scheduler: str | None, workers: int | None) -> Iterator[Any]:
    """The client to submit to: ``client`` as given, or one this context starts and closes.

    Args:
        client: a ``dask.distributed.Client``, or ``None``.
        scheduler: ``"local"`` (a LocalCluster bound to 127.0.0.1, one OpenMP thread per worker
            process, torn down afterwards) or a
            scheduler address such as ``"tcp://10.0.0.5:8786"``.
        workers: the LocalCluster's worker processes (default 2).
    """
    if client is not None:
        if scheduler is not None:
            raise ConfigurationError("give client= or scheduler=, not both")
        yield client
        return
    assert scheduler is not None
    distributed = _dask()
    if scheduler == "local":
        n = 2 if workers is None else int(workers)
        if n < 1:
            raise ConfigurationError(f"workers: need at least 1, got {workers!r}")
        with (
            distributed.LocalCluster(
                n_workers=n, threads_per_worker=1, host="127.0.0.1", dashboard_address=None,
                processes=True, silence_logs=logging.ERROR, env={"OMP_NUM_THREADS": "1"},
            ) as cluster,
            distributed.Client(cluster) as local,
        ):  # fmt: skip
            yield local
        return
    if "://" not in scheduler and ":" not in scheduler:
        raise ConfigurationError(
            f"scheduler: expected 'local' or an address such as tcp://host:8786, got {scheduler!r}"
        )
    try:
        remote = distributed.Client(scheduler, timeout=f"{CONNECT_TIMEOUT}s")
    except (OSError, TimeoutError) as err:
        raise ConfigurationError(
            f"scheduler: cannot reach {scheduler} within {CONNECT_TIMEOUT:g} s ({err}); start "
            "one there (dask scheduler) or use scheduler='local'"
        ) from None
    try:
        yield remote
    finally:
        remote.close()


def run_on_dask(
    client: Any,
    case: Case,
    tasks: Sequence[Task],
    done: Callable[[ChunkOutput], None],
) -> list[str]:
    """Run every chunk on the cluster; ``done`` gets each finished chunk as it arrives.

    Returns:
        One line per chunk that was lost (its worker died more than :data:`RETRIES` times, or it
        raised); the others were all passed to ``done``.
    """
    distributed = _dask()
    tag = uuid.uuid4().hex[:8]
    # the case goes into every task (not scattered): a dying worker loses scattered data for
    # good, while a task's arguments stay with the scheduler and its result can be recomputed
    futures = {
        client.submit(
            run_chunk, case, idx, cols, keep, key=f"pinarm-sweep-{tag}-{k}", retries=RETRIES
        ): (k, idx)
        for k, (idx, cols, keep) in enumerate(tasks)
    }
    lost = []
    try:
        for future in distributed.as_completed(futures):
            k, idx = futures[future]
            try:
                done(future.result())
            except Exception as err:  # a dead worker (KilledWorker) or a failing chunk
                lost.append(
                    f"chunk {k} (rollouts {int(idx[0])}–{int(idx[-1])}) lost: "
                    f"{type(err).__name__}: {err}"
                )
    finally:
        client.cancel(list(futures))
    return lost
