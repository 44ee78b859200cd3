"""Chunks as Dask tasks: a given ``Client``, a ``LocalCluster`` on 127.0.0.1, or a scheduler address.

Dask is imported only here, and only when asked for. Each chunk is one task (one batch on the
worker's own model pool), carrying the :class:`~pinarm.sweep.case.Case` with it. A task whose
worker dies is retried (:data:`RETRIES`); a chunk that still cannot be run is reported
as lost, and the finished chunks are kept.
"""

from __future__ import annotations

import contextlib
import logging
import signal
import socket
import struct
import threading
import uuid
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import numpy as np

from pinarm.errors import ConfigurationError
from pinarm.sweep.case import Case, ChunkOutput, run_chunk

CONNECT_TIMEOUT = 5.0
"""How long to wait for a scheduler address to answer [s]."""

WORKER_TIMEOUT = 10.0
"""How long to wait for a scheduler to have at least one worker [s]."""

CHUNK_TIMEOUT = 300.0
"""The longest wait for the next chunk to finish [s] (at least; 50 times the measured time of a
chunk when that is longer); past it the chunks still running are reported lost."""

MAX_HANDSHAKE = 1 << 20
"""A Dask scheduler opens with a handshake frame of a few hundred bytes; a peer whose first
8 bytes announce more than this is not one."""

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
        with ignoring_sigint():
            cluster = distributed.LocalCluster(
                n_workers=n, threads_per_worker=1, host="127.0.0.1", dashboard_address=None,
                processes=True, silence_logs=logging.ERROR, env={"OMP_NUM_THREADS": "1"},
            )  # fmt: skip
        try:
            with distributed.Client(cluster) as local:
                yield local
        finally:
            with quiet_dask():
                cluster.close(timeout=10)
        return
    if "://" not in scheduler and ":" not in scheduler:
        raise ConfigurationError(
            f"scheduler: expected 'local' or an address such as tcp://host:8786, got {scheduler!r}"
        )
    probe_scheduler(scheduler)
    remote = _in_time(
        lambda: distributed.Client(scheduler, timeout=f"{CONNECT_TIMEOUT}s"),
        CONNECT_TIMEOUT + 2,
        f"scheduler: {scheduler} did not complete Dask's handshake within {CONNECT_TIMEOUT:g} s; "
        "check the address (dask scheduler prints it) or use scheduler='local'",
    )
    try:
        try:
            remote.wait_for_workers(1, timeout=WORKER_TIMEOUT)
        except (TimeoutError, OSError):
            raise ConfigurationError(
                f"scheduler: {scheduler} has no worker after {WORKER_TIMEOUT:g} s "
                "(pinarm.sweep.distributed.WORKER_TIMEOUT); start one with "
                f"dask worker {scheduler}"
            ) from None
        yield remote
    finally:
        with quiet_dask():
            remote.close(timeout=CONNECT_TIMEOUT)


def probe_scheduler(address: str) -> None:
    """Refuse an address that is not a Dask scheduler before Dask reads from it: nothing
    listening, no answer within :data:`CONNECT_TIMEOUT`, or a first frame no scheduler sends
    (an HTTP or SSH server's bytes, which Dask would take for a frame of exabytes)."""
    url = address if "://" in address else f"tcp://{address}"
    scheme, _, rest = url.partition("://")
    if scheme not in ("tcp", "tls"):
        raise ConfigurationError(
            f"scheduler: pinarm connects over tcp:// (or tls://), got {address!r}"
        )
    host, _, port_text = rest.rstrip("/").rpartition(":")
    host = host.strip("[]")
    if not host or not port_text.isdigit() or not 0 < int(port_text) < 65536:
        raise ConfigurationError(
            f"scheduler: expected an address such as tcp://host:8786, got {address!r}"
        )
    if scheme == "tls":
        return  # the TLS handshake comes first: left to Dask's timeout
    try:
        with socket.create_connection((host, int(port_text)), timeout=CONNECT_TIMEOUT) as sock:
            sock.settimeout(CONNECT_TIMEOUT)
            head = b""
            while len(head) < 8:
                more = sock.recv(8 - len(head))
                if not more:
                    break
                head += more
    except (OSError, TimeoutError) as err:
        reason = "no answer" if isinstance(err, TimeoutError) else (err.strerror or str(err))
        raise ConfigurationError(
            f"scheduler: cannot reach {address} within {CONNECT_TIMEOUT:g} s ({reason}); start "
            "one there (dask scheduler) or use scheduler='local'"
        ) from None
    if len(head) < 8 or not 0 < struct.unpack("<Q", head)[0] <= MAX_HANDSHAKE:
        raise ConfigurationError(
            f"scheduler: {address} answers, but not as a Dask scheduler (its first bytes are "
            f"{head[:8]!r}); check the address and port"
        )


def _in_time(make: Callable[[], Any], seconds: float, message: str) -> Any:
    """``make()``, run in a helper thread; past ``seconds`` a :class:`ConfigurationError`."""
    box: list[Any] = []

    def target() -> None:
        try:
            box.append(("ok", make()))
        except BaseException as err:  # handed to the caller's thread
            box.append(("err", err))

    thread = threading.Thread(target=target, daemon=True, name="pinarm-dask-connect")
    thread.start()
    thread.join(seconds)
    if not box:
        raise ConfigurationError(message)
    kind, value = box[0]
    if kind == "err":
        if isinstance(value, (OSError, TimeoutError)):
            raise ConfigurationError(f"{message} ({type(value).__name__}: {value})") from None
        raise value
    return value


@contextlib.contextmanager
def quiet_dask() -> Iterator[None]:
    """Within the block, Dask's loggers say nothing below CRITICAL (its shutdown after Ctrl-C
    logs tracebacks of cancelled tasks and closed comms; pinarm prints one line instead)."""
    loggers = [logging.getLogger(n) for n in ("distributed", "tornado", "asyncio")]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)


@contextlib.contextmanager
def ignoring_sigint() -> Iterator[None]:
    """Start processes that ignore SIGINT (Ctrl-C reaches the whole terminal's process group: the
    workers would die printing tracebacks while the sweep keeps their finished chunks)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def run_on_dask(
    client: Any,
    case: Case,
    tasks: Sequence[Task],
    done: Callable[[ChunkOutput], None],
    seconds: float | None = None,
) -> list[str]:
    """Run every chunk on the cluster; ``done`` gets each finished chunk as it arrives.

    Args:
        seconds: the measured time of one chunk [s], if known (for the per-chunk timeout,
            :data:`CHUNK_TIMEOUT`).

    Returns:
        One line per chunk that was lost (its worker died more than :data:`RETRIES` times, it
        raised, or no chunk finished within the timeout); the others were all passed to ``done``.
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
    limit = max(CHUNK_TIMEOUT, 50 * seconds) if seconds is not None else CHUNK_TIMEOUT
    pending = set(futures)
    try:
        while pending:
            finished, pending = distributed.wait(
                pending, timeout=limit, return_when="FIRST_COMPLETED"
            )
            if not finished:  # nothing came back in time: a hung worker or a lost scheduler
                for future in pending:
                    k, idx = futures[future]
                    lost.append(
                        f"chunk {k} (rollouts {int(idx[0])}–{int(idx[-1])}) lost: no chunk "
                        f"finished within {limit:g} s (pinarm.sweep.distributed.CHUNK_TIMEOUT)"
                    )
                break
            for future in finished:
                k, idx = futures[future]
                try:
                    done(future.result())
                except Exception as err:  # a dead worker (KilledWorker) or a failing chunk
                    lost.append(
                        f"chunk {k} (rollouts {int(idx[0])}–{int(idx[-1])}) lost: "
                        f"{type(err).__name__}: {err}"
                    )
    finally:
        with quiet_dask(), contextlib.suppress(Exception):
            client.cancel(list(futures))
    return lost
