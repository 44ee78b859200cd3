"""Batch speed: pinarm.simulate_batch against a bare rneaInParallel + abaInParallel loop and
against pinarm.simulate in a Python loop.

The run: sliding mode control (boundary layer, exact model) holding a step, RK4 at 1 kHz, on the
paper's arm, UR5 and Panda. Printed, in rollout-steps/s (B rollouts × steps / wall time, best of
3): ``simulate_batch`` (keep="all") for B = 1, 64, 1024; the same closed loop written bare in
the benchmark (numpy law + ``rneaInParallel`` + 4 ``abaInParallel`` per step); the Pinocchio
calls alone (the floor); and ``pinarm.simulate`` one rollout after the other. Then the ratios
(targets: batch ≥ 0.8 × bare at B = 1024 on every arm, ≥ 10 × sequential simulate on the
paper's arm), keep="final", grouped and all-distinct plants (a Monte-Carlo over payloads), and
the effect of OpenMP's thread count and wait policy (each policy in its own process, since
OpenMP reads ``OMP_WAIT_POLICY`` once at start-up).

Then, in the same run, today's one loop against the baseline (``--baseline SRC``, default
``/tmp/base17/src``: commit f9b2c64, before issue 17): ``simulate_batch`` at B = 1 and B = 1024 on
one thread by CPU time (targets: ≥ 0.95 × the baseline), the sensor and friction options at
B = 1024 against the batch without them (target: ≤ 1.3 × its time), and both trees' default thread
count by wall time on this machine (the default must not collapse under load).

Run: ``.venv/bin/python benchmarks/bench_batch.py [--quick] [--threads N] [--cpu-time]``
(a few minutes on a quiet machine; ``--quick`` about one). On a machine whose cores are shared
with other work, wall times measure the neighbours: compare with ``--threads 1 --cpu-time``.
"""

from __future__ import annotations

import argparse
import inspect
import json
import os
import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

ARMS = {"paper": None, "ur5": "ur5", "panda": "panda_arm"}
"""Panda is its 7-DoF arm (fingers locked): the full robot's mimic finger makes Pinocchio 4.1's
``*InParallel`` crash, so simulate_batch runs it one simulate per rollout."""
BATCHES = (1, 64, 1024)
ROLLOUT_STEPS = {"paper": 300_000, "ur5": 150_000, "panda": 100_000}
"""Rollout-steps per timed repeat at B = 1024 (fewer steps per rollout for smaller B)."""


CLOCK = time.perf_counter
"""Wall time; ``--cpu-time`` swaps in the process's CPU time (meaningful with ``--threads 1`` on
a machine whose cores other work shares, where wall time measures the neighbours)."""


def best_rate(fn: Callable[[], Any], work: int, repeat: int = 3) -> float:
    """``work`` / the best time of ``repeat`` calls [work/s]."""
    best = float("inf")
    for _ in range(repeat):
        start = CLOCK()
        fn()
        best = min(best, CLOCK() - start)
    return work / best


def setup(name: str) -> tuple[Any, Any, Any]:
    import numpy as np

    import pinarm

    arm = pinarm.load_arm(ARMS[name], gravity=9.8) if ARMS[name] else pinarm.load_arm(gravity=9.8)
    smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2, switching="sat")
    start = arm.angles(arm.neutral())
    step = pinarm.Step(start + 0.3, initial=start)
    return arm, smc, (step, np.asarray(start))


def bare_loop(arm: Any, rows: int, steps: int, threads: int, *, law: bool = True) -> None:
    """The closed loop in bare calls: SMC (sat) in numpy, RNEA and 4 ABA per RK4 step."""
    import numpy as np
    import pinocchio as pin

    model, nv = arm.model, arm.nv
    pool, cpool = pin.ModelPool(model, threads), pin.ModelPool(model, threads)
    nt = min(threads, rows)
    aba, rnea = pin.abaInParallel, pin.rneaInParallel
    q = np.tile(np.asarray(pin.neutral(model)), (rows, 1))
    v = np.zeros((rows, nv))
    qd = q[0] + 0.3
    lam, k, inv_phi, dt = 5.0, 20.0, 1.0 / 0.2, 1e-3
    h2, h6 = dt / 2.0, dt / 6.0
    a_cmd = np.zeros((rows, nv))
    for _ in range(steps):
        if law:
            e = q - qd
            s = v + lam * e
            a_cmd = -lam * v - k * np.clip(s * inv_phi, -1.0, 1.0)
        tau = rnea(nt, cpool, q.T, v.T, a_cmd.T)
        k1 = aba(nt, pool, q.T, v.T, tau).T
        if not law:  # the floor: the same Pinocchio calls, the state left as it is
            aba(nt, pool, q.T, v.T, tau), aba(nt, pool, q.T, v.T, tau), aba(nt, pool, q.T, v.T, tau)
            continue
        v2 = v + h2 * k1
        k2 = aba(nt, pool, (q + h2 * v).T, v2.T, tau).T
        v3 = v + h2 * k2
        k3 = aba(nt, pool, (q + h2 * v2).T, v3.T, tau).T
        v4 = v + dt * k3
        k4 = aba(nt, pool, (q + dt * v3).T, v4.T, tau).T
        q = q + h6 * (v + 2.0 * (v2 + v3) + v4)
        v = v + h6 * (k1 + 2.0 * (k2 + k3) + k4)


def measure(name: str, quick: bool, threads: int, probe: bool = False) -> dict[str, float]:
    """Every rate of one arm, in this process (its OpenMP settings); ``probe``: only batch and
    bare at B = 1024."""
    import numpy as np

    import pinarm

    arm, smc, (step, start) = setup(name)
    work = ROLLOUT_STEPS[name] // (10 if quick else 1)
    out: dict[str, float] = {}

    def batch(rows: int, steps: int, **kw: Any) -> Callable[[], Any]:
        q0 = np.tile(start, (rows, 1))
        nt = kw.pop("threads", threads)
        return lambda: pinarm.simulate_batch(
            arm, smc, step, steps * 1e-3, q0=q0, num_threads=nt, **kw
        )

    for rows in (1024,) if probe else (1, 1024) if quick else BATCHES:
        steps = max(work // max(rows, 64), 20) if rows > 1 else max(work // 200, 100)
        n = rows * steps
        out[f"batch B={rows}"] = best_rate(batch(rows, steps), n)
        out[f"bare B={rows}"] = best_rate(lambda r=rows, s=steps: bare_loop(arm, r, s, threads), n)
        out[f"pin-only B={rows}"] = best_rate(
            lambda r=rows, s=steps: bare_loop(arm, r, s, threads, law=False), n
        )
    if probe:
        return out
    steps = max(work // 1024, 20)
    out["batch B=1024 keep=final"] = best_rate(batch(1024, steps, keep="final"), 1024 * steps)
    out["batch B=1024 1 thread"] = best_rate(batch(1024, steps, threads=1), 1024 * steps)
    out["bare B=1024 1 thread"] = best_rate(lambda: bare_loop(arm, 1024, steps, 1), 1024 * steps)
    seq_steps = max(work // 200, 100)
    out["simulate sequential"] = best_rate(
        lambda: [pinarm.simulate(arm, smc, step, seq_steps * 1e-3) for _ in range(4)],
        4 * seq_steps,
    )
    rows = 256 if not quick else 64
    few = [arm.with_payload(m) for m in np.linspace(0.0, 2.0, 8)]
    steps = max(work // 4096, 10)
    grouped = [few[b % 8] for b in range(rows)]
    distinct = [arm.with_payload(m) for m in np.linspace(0.0, 2.0, rows)]
    for label, plants in (("8 plants", grouped), ("all-distinct plants", distinct)):
        out[f"batch B={rows} {label}"] = best_rate(
            batch(rows, steps, plants=plants), rows * steps, repeat=2
        )
    return out


def compare(names: list[str], quick: bool) -> dict[str, dict[str, float]]:
    """The one-loop figures of this tree (the baseline runs it too: only options both have)."""
    import numpy as np

    import pinarm

    out: dict[str, dict[str, float]] = {}
    # each tree's default thread count at B = 1024, read before any run (a parallel call with
    # num_threads=1 lowers OpenMP's maximum for the rest of the process)
    module = pinarm.simulation.batch
    if hasattr(module, "default_threads"):
        default = float(module.default_threads())
    else:  # the baseline's rule: one per 128 rollouts, at most OpenMP's maximum
        default = float(module._threads(None, 1024))
    for name in names:
        arm, smc, (step, start) = setup(name)
        work = ROLLOUT_STEPS[name] // (10 if quick else 1)
        rows, steps = 1024, max(work // 1024, 20)
        rng = np.random.default_rng(0)
        q0 = start + rng.uniform(-0.05, 0.05, (rows, arm.nv))
        today = "sensor" in inspect.signature(pinarm.simulate_batch).parameters

        def run(
            rows: int = rows, steps: int = steps, case: Any = (arm, smc, step, q0), **kw: Any
        ) -> Callable[[], Any]:
            arm_, smc_, step_, q0_ = case
            return lambda: pinarm.simulate_batch(
                arm_, smc_, step_, steps * 1e-3, q0=q0_[:rows], keep="final", **kw
            )

        r: dict[str, float] = {}
        global CLOCK
        CLOCK = time.process_time
        r["B=1 1 thread"] = best_rate(
            run(1, max(work // 200, 100), num_threads=1), max(work // 200, 100)
        )
        r["B=1024 1 thread"] = best_rate(run(num_threads=1), rows * steps)
        r["B=1024 friction 1 thread"] = best_rate(
            run(num_threads=1, friction=pinarm.Friction(0.05, 0.2)), rows * steps
        )
        if today:
            sensor = pinarm.Sensor(noise=1e-4, delay=1, velocity="filtered", seed=0)
            r["B=1024 sensor 1 thread"] = best_rate(
                run(num_threads=1, sensor=sensor, seeds=np.arange(rows)), rows * steps
            )
        CLOCK = time.perf_counter
        r["B=1024 default threads, wall"] = best_rate(run(), rows * steps)
        r["default threads"] = default
        out[name] = r
    return out


def against_baseline(names: list[str], quick: bool, baseline: str | None) -> None:
    """Print today's one loop against the baseline, each tree in its own child process."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import _baseline

    src = _baseline.resolve(baseline)
    if src is None:
        return
    args = ["--compare", *names] + (["--quick"] if quick else [])
    best: dict[str, dict[str, dict[str, float]]] = {}
    for _ in range(2):  # interleaved, the best of each
        for label, tree in (("baseline", src), ("today", None)):
            got = _baseline.run(__file__, args, tree)
            mine = best.setdefault(label, {})
            for name, rates in got.items():
                row = mine.setdefault(name, {})
                for key, value in rates.items():
                    row[key] = max(row.get(key, 0.0), value)
    print(f"\none loop (today) vs the baseline ({src}), rollout-steps/s, SMC (sat), RK4, 1 ms")
    for name in names:
        t, b = best["today"][name], best["baseline"][name]
        print(f"\n{name}")
        print(f"  {'':34s} {'today':>12s} {'baseline':>12s} {'ratio':>7s}")
        for key in ("B=1 1 thread", "B=1024 1 thread", "B=1024 default threads, wall"):
            print(f"  {key:34s} {t[key]:12,.0f} {b[key]:12,.0f} {t[key] / b[key]:7.3f}")
        print(
            f"  default threads: today {t['default threads']:.0f}, baseline {b['default threads']:.0f}"
        )
        for option in ("friction", "sensor"):
            key = f"B=1024 {option} 1 thread"
            cost = t["B=1024 1 thread"] / t[key]
            print(f"  {option} at B=1024, time with / without: {cost:.3f}  (target <= 1.3)")
    print("ratios: today / baseline (targets >= 0.95, CPU time on one thread)")


def run_worker(
    names: list[str], quick: bool, threads: int, policy: str | None, probe: bool = False
) -> dict[str, Any]:
    """Measure in a child process with ``OMP_WAIT_POLICY`` set (``None``: unset)."""
    env = dict(os.environ)
    env.pop("OMP_WAIT_POLICY", None)
    if policy is not None:
        env["OMP_WAIT_POLICY"] = policy
    args = [sys.executable, __file__, "--worker", "--threads", str(threads), *names]
    args += ["--quick"] if quick else []
    args += ["--probe"] if probe else []
    args += ["--cpu-time"] if CLOCK is time.process_time else []
    done = subprocess.run(args, env=env, capture_output=True, text=True, check=True)
    result: dict[str, Any] = json.loads(done.stdout.strip().splitlines()[-1])
    return result


def report(rates: dict[str, dict[str, float]], setting: str) -> None:
    print(f"rollout-steps/s (best of 3), SMC (sat), RK4, dt = 1 ms, {setting}")
    for name, r in rates.items():
        print(f"\n{name}")
        for key, value in r.items():
            print(f"  {key:34s} {value:12,.0f}")
        b = 1024
        print(
            f"  ratio batch / bare at B={b}:           {r[f'batch B={b}'] / r[f'bare B={b}']:.2f}"
        )
        print(
            f"  ratio batch / pin-only at B={b}:       {r[f'batch B={b}'] / r[f'pin-only B={b}']:.2f}"
        )
        print(
            f"  ratio batch B={b} / sequential simulate: {r[f'batch B={b}'] / r['simulate sequential']:.1f}"
        )
        print(
            f"  ratio batch B=1 / sequential simulate:  {r['batch B=1'] / r['simulate sequential']:.2f}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("arms", nargs="*", help=f"some of {', '.join(ARMS)} (default: all)")
    parser.add_argument("--quick", action="store_true", help="fewer steps, B = 1 and 1024 only")
    parser.add_argument("--threads", type=int, default=None, help="OpenMP threads (default: all)")
    parser.add_argument(
        "--policy", default="active", help="OMP_WAIT_POLICY of the main table (default: active)"
    )
    parser.add_argument(
        "--cpu-time", action="store_true", help="time by process CPU time (use with --threads 1)"
    )
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--probe", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--compare", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--baseline", default=None, help="the baseline's src folder")
    args = parser.parse_args()
    args.arms = args.arms or list(ARMS)
    if set(args.arms) - set(ARMS):
        parser.error(f"arms: choose from {', '.join(ARMS)}")
    threads = args.threads or os.cpu_count() or 1
    global CLOCK
    CLOCK = time.process_time if args.cpu_time else time.perf_counter
    if args.compare:
        print(json.dumps(compare(args.arms, args.quick)))
        return
    if args.worker:
        rates = {name: measure(name, args.quick, threads, args.probe) for name in args.arms}
        print(json.dumps(rates))
        return
    rates = run_worker(args.arms, args.quick, threads, args.policy)
    clock = "CPU time" if args.cpu_time else "wall time"
    report(rates, f"OMP_WAIT_POLICY={args.policy}, {threads} threads, {clock}")
    policy: dict[str, float] = {}
    for name in ("active", "passive", None):
        r = run_worker(["paper"], args.quick, threads, name, probe=True)["paper"]
        policy[str(name)] = r["batch B=1024"]
        policy[f"{name} bare"] = r["bare B=1024"]
    print(f"\nOMP_WAIT_POLICY on the paper's arm, B = 1024, {threads} threads (rollout-steps/s)")
    for name in ("active", "passive", "None"):
        print(
            f"  {name if name != 'None' else 'unset':8s} batch {policy[name]:12,.0f}   "
            f"bare {policy[f'{name} bare']:12,.0f}"
        )
    against_baseline(args.arms, args.quick, args.baseline)


if __name__ == "__main__":
    main()
