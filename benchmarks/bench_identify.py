"""How long ``pinarm.identify`` takes on UR5 from 60 s at 1 kHz, and what dominates.

The run: UR5 with masses off by up to ±30 % and a 1 kg payload, friction (0.15 N·m·s/rad,
0.25 N·m), position noise σ = 1e-4 rad, a CTC with the wrong model tracking a 4-harmonic Fourier
series (simulated once, not timed). Then, timed, best of ``REPEATS``:

- baseline: Pinocchio's ``computeJointTorqueRegressor`` at every one of the 60 001 samples (the
  regressor at the raw rate, a floor any regression on this record pays at full rate);
- the steps of ``identify``: reading and preprocessing, the regressor on the kept samples,
  the WLS solve, the consistent (PSD) step;
- ``identify(consistent=False)`` and ``identify(consistent=True)`` end to end.

Figures print in seconds and as ratios to the baseline (the machine is shared: compare ratios).

Run: ``PYTHONPATH=src .venv/bin/python benchmarks/bench_identify.py [DURATION_S]`` (default 60).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable

import numpy as np
import pinocchio as pin

import pinarm
from pinarm.identify.base import base_map
from pinarm.identify.data import prepare, read
from pinarm.identify.regressor import V_S, Regressor, friction_terms
from pinarm.references import FourierSeries

REPEATS = 3
"""Timings are the best of this many runs (1 for a record shorter than 30 s, the README's smoke
run)."""


def best(f: Callable[[], object]) -> float:
    """The shortest of :data:`REPEATS` wall-clock times of ``f()`` [s]."""
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main(duration: float = 60.0) -> None:
    """Simulate the record, then time the baseline and identify's steps."""
    global REPEATS
    if duration < 30:
        REPEATS = 1
    arm = pinarm.load_arm("ur5")
    rng = np.random.default_rng(4)
    truth = arm.with_scaled_masses(rng.uniform(0.7, 1.3, 6)).with_payload(1.0)
    ref = FourierSeries(np.zeros(6), rng.normal(0, 0.3, (6, 4)), rng.normal(0, 0.3, (6, 4)), 10.0)
    run = pinarm.simulate(
        truth,
        pinarm.ComputedTorquePD(arm, kp=100.0, kd=20.0),
        ref,
        duration,
        friction=pinarm.Friction(viscous=0.15, coulomb=0.25),
        sensor=pinarm.Sensor(noise=1e-4, seed=4),
    )
    model, data = arm.model, arm.model.createData()
    q, v, a = run.q, run.v, run.a

    def baseline() -> None:
        for k in range(q.shape[0]):
            pin.computeJointTorqueRegressor(model, data, q[k], v[k], a[k])

    reg = Regressor(arm, friction_terms("viscous+coulomb"), False)
    samples = prepare(read(run, arm), None, None, None, V_S)
    figures = {
        "baseline: regressor at every raw sample": best(baseline),
        "read + filter + differentiate + decimate": best(
            lambda: prepare(read(run, arm), None, None, None, V_S)
        ),
        "base parameters (QR at random states)": best(lambda: base_map(reg)),
        f"regressor at the {samples.t.shape[0]} kept samples": best(
            lambda: reg.matrix(samples.q, samples.v, samples.a, samples.coulomb)
        ),
        "identify(consistent=False), end to end": best(
            lambda: pinarm.identify(arm, run, consistent=False)
        ),
        "identify(consistent=True), end to end": best(lambda: pinarm.identify(arm, run)),
    }
    base = figures["baseline: regressor at every raw sample"]
    print(f"UR5, {duration:g} s at 1 kHz ({q.shape[0]} samples), best of {REPEATS}:")
    for name, seconds in figures.items():
        print(f"  {name:48s} {seconds:8.3f} s   {seconds / base:7.2f} × baseline")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 60.0)
