"""Controller speed on rows: the model-based laws' RNEA (a loop of ``pinocchio.rnea`` against
``pinocchio.rneaInParallel``), and every built-in kind's ``compute`` on B rows against the same
controller run one row at a time (a :class:`~pinarm.controllers.RowLoop` of one-row copies, the
path of a user's ``ROWS = False`` controller).

Printed, per arm: for B = 1, 4, 16, 64, 1024, rows/s of the rnea loop and of rneaInParallel on
1 and 2 threads, and their ratio (where rneaInParallel overtakes the loop sets
``pinarm.controllers.base.PARALLEL_ROWS``); then for every kind at B = 1 and B = 1024, the
vectorised compute in row-steps/s and its ratio to the row loop measured in the same run (best
of 3 each). The threads used are printed.

With ``--against SRC`` (another source tree, e.g. ``git worktree add --detach /tmp/base
f9b2c64`` and ``/tmp/base/src``) it prints instead the CPU time of one ``compute`` call at B = 1
for PID, SlidingMode, ComputedTorquePD and ZeroTorque on the paper's arm, under that tree and
this one, each in child processes that alternate (5 each, the minimum of 7 × 5000 calls), and
the ratio (that tree's time / this tree's: ≥ 1 is no slower). This tree's calls get rows
(q of shape (1, nq), reference fields (1, nv)); a tree without ``Controller.ROWS`` gets 1-D.

Run: ``.venv/bin/python benchmarks/bench_controllers.py [--quick] [--against SRC]`` (about a
minute; ``--quick`` a few seconds). Wall times on a shared machine measure the neighbours too:
compare ratios.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np
import pinocchio as pin

import pinarm
from pinarm.controllers import RowLoop
from pinarm.references.base import RefSample

ARMS = {"paper": None, "ur5": "ur5", "panda (mimic finger)": "panda"}


def best_time(fn: Callable[[], Any], repeat: int = 3) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def kinds(arm: pinarm.Arm) -> dict[str, pinarm.Controller]:
    out: dict[str, pinarm.Controller] = {
        "PID": pinarm.PID(40.0, 20.0, 5.0),
        "SlidingMode": pinarm.SlidingMode(arm, 5.0, 8.0, 0.3),
        "SuperTwistingSMC": pinarm.SuperTwistingSMC(arm, 5.0, 6.0, 20.0),
        "IntegralSMC": pinarm.IntegralSMC(arm, 10.0, 25.0, 10.0, 0.2),
        "AdaptiveSMC": pinarm.AdaptiveSMC(arm, 5.0, 20.0, 0.05, 0.2, k0=1.0),
        "ComputedTorquePD": pinarm.ComputedTorquePD(arm, 25.0, 10.0),
        "ZeroTorque": pinarm.ZeroTorque(),
    }
    if arm.name == "two_link":
        points = {"home": [1.2, 0.0, 0.6], "pick": [1.0, 0.0, -0.8], "place": [-0.5, 0.0, 1.0]}
        task = pinarm.CartesianPickAndPlace(arm, "ee", points, 1.0, 0.5)
        out["OperationalSpaceController"] = pinarm.OperationalSpaceController(arm, task, 25.0, 10.0)
    return out


def rnea_rows(arm: pinarm.Arm, batches: tuple[int, ...], calls: int) -> None:
    model = arm.model
    data = model.createData()
    rng = np.random.default_rng(0)
    print(f"  inverse dynamics, rows/s (best of 3, {calls} calls each):")
    print(f"  {'B':>6} {'rnea loop':>12} {'parallel 1':>12} {'parallel 2':>12} {'par1/loop':>10}")
    for b in batches:
        q = np.array([arm.random_configuration(rng) for _ in range(b)])
        v, a = rng.normal(size=(2, b, arm.nv))
        out = np.empty((model.nv, b), order="F")

        rates = [b * calls / best_time(partial(_rnea_loop, model, data, q, v, a, calls))]
        for threads in (1, 2):
            if has_mimic(arm):
                rates.append(float("nan"))  # Pinocchio 4.1's *InParallel crash on mimic joints
                continue
            pool = pin.ModelPool(model, threads)
            job = partial(_rnea_parallel, threads, pool, q, v, a, out, calls)
            rates.append(b * calls / best_time(job))
        print(f"  {b:>6} {rates[0]:>12.3g} {rates[1]:>12.3g} {rates[2]:>12.3g} "
              f"{rates[1] / rates[0]:>10.2f}")  # fmt: skip


def _rnea_loop(model: Any, data: Any, q: Any, v: Any, a: Any, calls: int) -> None:
    for _ in range(calls):
        for k in range(len(q)):
            pin.rnea(model, data, q[k], v[k], a[k])


def _rnea_parallel(threads: int, pool: Any, q: Any, v: Any, a: Any, out: Any, calls: int) -> None:
    for _ in range(calls):
        pin.rneaInParallel(threads, pool, q.T, v.T, a.T, out)


def _steps(ctl: pinarm.Controller, q: Any, v: Any, ref: RefSample, steps: int) -> None:
    ctl.reset()
    for i in range(steps):
        ctl.compute(i * 1e-3, q, v, ref)


def has_mimic(arm: pinarm.Arm) -> bool:
    from pinarm.arm.mimic import has_mimic as mimic

    return mimic(arm.model)


def compute_rows(arm: pinarm.Arm, batches: tuple[int, ...], steps: int) -> None:
    rng = np.random.default_rng(1)
    print(f"  compute, row-steps/s (best of 3, {steps} control steps), vectorised vs row loop:")
    print(f"  {'kind':<28} {'B':>5} {'rows':>10} {'row loop':>10} {'ratio':>7}")
    for name, ctl in kinds(arm).items():
        for b in batches:
            q = np.array([arm.random_configuration(rng) for _ in range(b)])
            v = rng.normal(size=(b, arm.nv))
            ref = RefSample(np.zeros(arm.nv), np.zeros(arm.nv), np.zeros(arm.nv))
            ctl.bind(arm, np.full(arm.nv, 50.0), rows=b, threads=1)
            loop = RowLoop(_OneRowView(ctl.with_gains({})))
            loop.bind(arm, np.full(arm.nv, 50.0), rows=b)

            work = b * steps
            rows = work / best_time(partial(_steps, ctl, q, v, ref, steps))
            looped = work / best_time(partial(_steps, loop, q, v, ref, steps))
            print(f"  {name:<28} {b:>5} {rows:>10.3g} {looped:>10.3g} {rows / looped:>7.2f}")


class _OneRowView(pinarm.Controller):
    """A rows controller seen as a one-row controller (1-D in, 1-D out), so RowLoop can run it."""

    def __init__(self, inner: pinarm.Controller) -> None:
        super().__init__(inner.nq, inner.nv)
        self.inner = inner
        self.name = inner.name

    def bind(self, arm: pinarm.Arm, torque_limit: Any = None, **kwargs: Any) -> None:
        super().bind(arm, torque_limit)
        self.inner.bind(arm, torque_limit)

    def reset(self) -> None:
        super().reset()
        self.inner.reset()

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        return self.inner.compute(t, q[None], v[None], ref)[0]


PER_CALL = r"""
import json, time, numpy as np, pinarm
from pinarm.references.base import RefSample
arm = pinarm.load_arm(gravity=9.8)
rows = hasattr(pinarm.Controller, "ROWS")
shape = (1, 2) if rows else (2,)
def best(ctl):
    ctl.bind(arm, None)
    ctl.reset()
    q = np.full(shape, 0.1)
    v = q * 0.5
    ref = RefSample(np.full(shape, 0.3), np.zeros(shape), np.zeros(shape))
    b = 1e9
    for _ in range(7):
        t0 = time.process_time()
        for i in range(5000):
            ctl.compute(i * 1e-3, q, v, ref)
        b = min(b, time.process_time() - t0)
    return b / 5000 * 1e9
print(json.dumps({
    "PID": best(pinarm.PID(100.0, 1.0, 20.0)),
    "SlidingMode": best(pinarm.SlidingMode(arm, 5.0, 10.0, 0.05)),
    "ComputedTorquePD": best(pinarm.ComputedTorquePD(arm, 100.0, 20.0)),
    "ZeroTorque": best(pinarm.ZeroTorque()),
}))
"""


def against(src: str, rounds: int) -> None:
    import json
    import subprocess
    import sys
    from pathlib import Path

    here = str(Path(__file__).resolve().parents[1] / "src")
    best: dict[tuple[str, str], float] = {}
    for _ in range(rounds):
        for tag, path in (("that", src), ("this", here)):
            out = subprocess.run(
                [sys.executable, "-c", PER_CALL], env={"PYTHONPATH": path, "PATH": "/usr/bin"},
                check=True, capture_output=True, text=True,
            ).stdout  # fmt: skip
            for kind, ns in json.loads(out).items():
                best[tag, kind] = min(best.get((tag, kind), float("inf")), ns)
    print(f"one compute call at B = 1, paper's arm, CPU ns (min of {rounds} processes each):")
    print(f"  {'kind':<18} {'that tree':>10} {'this tree':>10} {'that/this':>10}")
    for kind in ("PID", "SlidingMode", "ComputedTorquePD", "ZeroTorque"):
        a, b = best["that", kind], best["this", kind]
        print(f"  {kind:<18} {a:>10.0f} {b:>10.0f} {a / b:>10.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer calls (a smoke run)")
    parser.add_argument("--against", metavar="SRC", help="per-call time against another tree")
    args = parser.parse_args()
    if args.against:
        against(args.against, 2 if args.quick else 5)
        return
    calls, steps = (5, 5) if args.quick else (50, 40)
    print(f"pinocchio {pin.__version__}, OpenMP max threads {pin.omp_get_max_threads()}; "
          f"threads used: rneaInParallel 1 and 2, controllers' bind(threads=1)")  # fmt: skip
    for label, source in ARMS.items():
        arm = pinarm.load_arm(source) if source else pinarm.load_arm(gravity=9.8)
        print(f"\n{label}: nq = {arm.nq}, nv = {arm.nv}")
        rnea_rows(arm, (1, 4, 16, 64, 1024), calls)
        compute_rows(arm, (1, 1024), steps)


if __name__ == "__main__":
    main()
