"""pinarm.sweep on Dask: a 2-worker LocalCluster on loopback gives the in-process numbers, is torn
down afterwards; an unreachable scheduler fails fast; a chunk whose worker dies is reported."""

from __future__ import annotations

import faulthandler
import os
import time
from collections.abc import Iterator

import numpy as np
import psutil
import pytest

import pinarm
from pinarm.errors import ConfigurationError
from pinarm.sweep import Grid, Space, Uniform, sweep

pytest.importorskip("dask.distributed")

REST = np.array([-np.pi / 2, 0.0])
PICK = np.array([-0.6, 1.2])
WATCHDOG = 240.0
"""Seconds after which a hung cluster test dumps its stacks and ends the run."""


@pytest.fixture
def watchdog() -> Iterator[None]:
    faulthandler.dump_traceback_later(WATCHDOG, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()


def _children() -> set[int]:
    """Our child processes, without multiprocessing's resource tracker (it lives as long as we
    do, whoever started it first)."""
    out = set()
    for p in psutil.Process().children(recursive=True):
        try:
            if "resource_tracker" not in " ".join(p.cmdline()):
                out.add(p.pid)
        except psutil.Error:
            continue
    return out


def _settle(before: set[int], limit: float = 15.0) -> set[int]:
    """The child processes started since ``before`` still alive after up to ``limit`` s."""
    end = time.monotonic() + limit
    while (left := _children() - before) and time.monotonic() < end:
        time.sleep(0.2)
    return left


@pytest.mark.slow
def test_a_local_cluster_gives_the_in_process_numbers(watchdog: None) -> None:
    """The same space and seed on 2 loopback workers equal the in-process sweep, row for row;
    the cluster's processes are gone afterwards."""
    arm = pinarm.load_arm(gravity=9.8)
    smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2)
    space = Space({"k": Grid([10.0, 30.0]), "payload": Uniform(0.0, 1.0, step=0.25)}, n=6, seed=7)
    args = (arm, smc, pinarm.Step(PICK, initial=REST), 1.0)
    here = sweep(*args, q0=REST, space=space, chunk=4)
    before = _children()
    there = sweep(*args, q0=REST, space=space, chunk=4, scheduler="local", workers=2)
    assert there.complete and not there.lost
    a, b = here.table, there.table
    assert list(a.columns) == list(b.columns) and len(a) == 12
    for column in a.columns:
        if a[column].dtype.kind == "f":
            np.testing.assert_array_equal(a[column].to_numpy(), b[column].to_numpy(), column)
        else:
            assert a[column].tolist() == b[column].tolist(), column
    assert not _settle(before), "the LocalCluster left processes running"


def test_an_unreachable_scheduler_fails_fast_and_leaves_nothing(watchdog: None) -> None:
    """A scheduler address nobody listens on: one ConfigurationError line within a few seconds."""
    arm = pinarm.load_arm()
    before = _children()
    start = time.monotonic()
    with pytest.raises(ConfigurationError, match=r"cannot reach tcp://127\.0\.0\.1:9") as err:
        sweep(
            arm, pinarm.PID(kp=50.0, ki=0.0, kd=10.0), pinarm.Step(PICK), 0.1, q0=REST,
            scheduler="tcp://127.0.0.1:9",
        )  # fmt: skip
    assert time.monotonic() - start < 15.0
    assert "\n" not in str(err.value)
    assert not _settle(before, 5.0)


def _die_on_raised_arm(t: float, q: np.ndarray, v: np.ndarray, ref: object) -> np.ndarray:
    """A 'controller' that kills its worker process for a rollout started with q[0] > 0."""
    if q[0] > 0.0 and os.environ.get("PINARM_TEST_WORKER") == "1":
        os._exit(1)
    return np.zeros(2)


@pytest.mark.slow
def test_a_dead_worker_loses_only_its_chunk(watchdog: None) -> None:
    """The chunk whose worker dies (every time) is reported lost; the finished chunks are kept.

    A dying worker can take a chunk queued on it down too (Dask counts it against that chunk),
    so the test asserts that every rollout is either a kept row or in a lost chunk, never both,
    and that the killer's chunk is lost."""
    import cloudpickle
    import dask
    import tests.test_sweep_dask as me
    from dask.distributed import Client, LocalCluster

    cloudpickle.register_pickle_by_value(me)
    arm = pinarm.load_arm()
    q0 = np.array([[-1.0, 0.0], [-0.5, 0.0], [0.5, 0.0], [-0.2, 0.0]])
    before = _children()
    with (
        dask.config.set({"distributed.scheduler.allowed-failures": 1}),
        LocalCluster(
            n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None,
            env={"PINARM_TEST_WORKER": "1"},
        ) as cluster,
        Client(cluster) as client,
    ):  # fmt: skip
        result = sweep(
            arm, pinarm.FunctionController(_die_on_raised_arm), pinarm.Step(PICK), 0.05,
            q0=q0, chunk=1, client=client, metrics=["peak_torque"],
        )  # fmt: skip
    kept = result.table.index.tolist()
    lost = [int(line.split("rollouts ")[1].split("–")[0]) for line in result.lost]
    assert not result.complete and 2 in lost and 2 not in kept
    assert sorted(kept + lost) == [0, 1, 2, 3]
    assert result.table["success"].all()
    assert not _settle(before)


class _Peer:
    """A TCP server on 127.0.0.1 that accepts and then says ``banner`` (or nothing), for at most
    ``life`` seconds; torn down on exit."""

    def __init__(self, banner: bytes | None, life: float = 30.0) -> None:
        import socket
        import threading

        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(4)
        self.sock.settimeout(life)
        self.address = f"tcp://127.0.0.1:{self.sock.getsockname()[1]}"
        self.banner = banner
        self.conns: list[socket.socket] = []
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    def _serve(self) -> None:
        try:
            while True:
                conn, _ = self.sock.accept()
                self.conns.append(conn)
                if self.banner is not None:
                    conn.sendall(self.banner)
        except OSError:
            return

    def __enter__(self) -> _Peer:
        return self

    def __exit__(self, *exc: object) -> None:
        for conn in self.conns:
            conn.close()
        self.sock.close()
        self.thread.join(5)


@pytest.mark.parametrize(
    ("banner", "words"),
    [
        (None, "no answer"),
        (b"SSH-2.0-OpenSSH_9.2\r\n", "not as a Dask scheduler"),
        (b"HTTP/1.1 400 Bad Request\r\n\r\n", "not as a Dask scheduler"),
    ],
    ids=["silent", "ssh", "http"],
)
def test_a_peer_that_is_not_a_scheduler_is_one_line_within_seconds(
    watchdog: None, banner: bytes | None, words: str
) -> None:
    """A peer that accepts and stays silent, or answers with another protocol's bytes (which
    Dask read as a frame of exabytes): one ConfigurationError within the connect timeout."""
    from pinarm.sweep.distributed import CONNECT_TIMEOUT

    arm = pinarm.load_arm()
    with _Peer(banner) as peer:
        start = time.monotonic()
        with pytest.raises(ConfigurationError, match=words) as err:
            sweep(
                arm, pinarm.PID(kp=50.0, ki=0.0, kd=10.0), pinarm.Step(PICK), 0.1, q0=REST,
                scheduler=peer.address,
            )  # fmt: skip
        assert time.monotonic() - start < CONNECT_TIMEOUT + 5
    assert "\n" not in str(err.value)


@pytest.mark.slow
def test_a_scheduler_without_workers_is_one_line(
    watchdog: None, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A scheduler with no worker: a ConfigurationError after WORKER_TIMEOUT, not a wait for
    ever; the sweep never ran a rollout there."""
    import dask.distributed as dd

    from pinarm.sweep import distributed

    monkeypatch.setattr(distributed, "WORKER_TIMEOUT", 2.0)
    arm = pinarm.load_arm()
    with dd.LocalCluster(
        n_workers=0, host="127.0.0.1", dashboard_address=None, processes=False, protocol="tcp"
    ) as cluster:
        start = time.monotonic()
        with pytest.raises(ConfigurationError, match="has no worker after 2 s"):
            sweep(
                arm, pinarm.PID(kp=50.0, ki=0.0, kd=10.0), pinarm.Step(PICK), 0.1, q0=REST,
                scheduler=cluster.scheduler_address,
            )  # fmt: skip
        assert time.monotonic() - start < 30
