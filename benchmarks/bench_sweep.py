"""Sweep throughput, in one run: pinarm.sweep (chunked batches + vectorised metrics) against a
Python loop of pinarm.simulate + pinarm.metrics on the same rollouts; shared vs distinct plants;
Dask's LocalCluster against in-process (same numbers?); the memory a long sweep holds.

    python benchmarks/bench_sweep.py [--rollouts 512] [--threads 1] [--dask] [--memory 1024]

SMC on the paper's arm, RK4 at 1 kHz, a step rest → pick, 1 s per rollout (10 s for --memory).
"""

from __future__ import annotations

import argparse
import time
import tracemalloc

import numpy as np

import pinarm
from pinarm import metrics
from pinarm.sweep import Space, Uniform, run, sweep

REST = np.array([-np.pi / 2, 0.0])
PICK = np.array([-0.6, 1.2])


def _loop(
    arm: pinarm.Arm, smc: pinarm.SlidingMode, step: pinarm.Step, table: object, n: int
) -> float:
    """Seconds per rollout of simulate + the single-run metrics, over the first n rows."""
    start = time.perf_counter()
    for i in range(n):
        row = table.loc[i]  # type: ignore[attr-defined]
        plant = arm.with_payload(float(row["payload"]))
        run = pinarm.simulate(plant, smc, step, 1.0)
        metrics.step_info(run.t, run.q, REST, PICK)
        metrics.tracking_metrics(run.t, run.e)
        metrics.chattering_index(run.t, run.tau)
    return (time.perf_counter() - start) / n


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--rollouts", type=int, default=512)
    p.add_argument("--threads", type=int, default=None)
    p.add_argument("--dask", action="store_true", help="also a 2-worker LocalCluster")
    p.add_argument(
        "--memory", type=int, default=0, metavar="N", help="also the memory of N 10 s rollouts"
    )
    args = p.parse_args()
    arm = pinarm.load_arm(gravity=9.8)
    smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2)
    step = pinarm.Step(PICK, initial=REST)
    b = args.rollouts
    quantised = Space({"payload": Uniform(0.0, 1.0, step=0.25)}, n=max(b, 1), seed=0)
    distinct = Space({"payload": Uniform(0.0, 1.0)}, n=max(b, 1), seed=0)
    opts = {"num_threads": args.threads}
    for name, space in (("5 plants (quantised)", quantised), (f"{b} plants (distinct)", distinct))[
        : 2 if b else 0
    ]:
        start = time.perf_counter()
        result = sweep(arm, smc, step, 1.0, q0=REST, space=space, **opts)
        elapsed = time.perf_counter() - start
        per = elapsed / b
        loop = _loop(arm, smc, step, result.table, min(b, 32))
        print(
            f"sweep, {name:>22}: {b / elapsed:8.1f} rollouts/s ({1000 * b / elapsed:9.0f} "
            f"rollout-steps/s); simulate+metrics loop {1 / loop:6.1f} rollouts/s; "
            f"ratio {loop / per:5.1f}x"
        )
    if args.dask:
        space = Space({"payload": Uniform(0.0, 1.0, step=0.25)}, n=b, seed=0)
        start = time.perf_counter()
        here = sweep(arm, smc, step, 1.0, q0=REST, space=space, chunk=max(b // 8, 1), **opts)
        t_here = time.perf_counter() - start
        start = time.perf_counter()
        there = sweep(
            arm,
            smc,
            step,
            1.0,
            q0=REST,
            space=space,
            chunk=max(b // 8, 1),
            scheduler="local",
            workers=2,
        )
        t_there = time.perf_counter() - start
        same = here.table.drop(columns="message").equals(there.table.drop(columns="message"))
        print(
            f"dask LocalCluster (2 workers, incl. start-up): {t_there:.1f} s vs in-process "
            f"{t_here:.1f} s; tables identical: {same}"
        )
    if args.memory:
        m = args.memory
        space = Space({"payload": Uniform(0.0, 1.0, step=0.25)}, n=m, seed=0)
        tracemalloc.start()
        result = sweep(arm, smc, step, 10.0, q0=REST, space=space, metrics=["peak_torque"], **opts)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        whole = m * 10001 * (arm.nq + 6 * arm.nv) * 8
        print(
            f"{m} rollouts x 10 s (chunks of {run.chunk_size(None, arm, 10.0, 1e-3)}): peak traced memory {peak / 2**20:.0f} MiB; all trajectories "
            f"would be {whole / 2**20:.0f} MiB ({len(result)} rows kept)"
        )


if __name__ == "__main__":
    main()
