"""Closed-loop simulation speed: pinarm.simulate against the same loop in bare Pinocchio calls.

The run: computed-torque sliding mode control (boundary layer, exact model) holding a step, RK4
at dt = 1 ms for 10 s (10,000 steps), on the paper's two-link arm, UR5 and Panda.

Baselines, measured in the same process, interleaved with pinarm's runs, best of ``--repeat``:

- "bare crba+nle": the loop as the issue states it, with no pinarm code: the SMC law written out
  with ``pin.crba`` and ``pin.nonLinearEffects`` (τ = M a + h), then RK4 with 4 × ``pin.aba``,
  recording q, v and τ in preallocated arrays.
- "bare rnea": the same, with the controller's torque as one ``pin.rnea(q, v, a)`` call
  (= M a + h), which is what pinarm's SlidingMode does; the ratio to this one is pinarm's
  overhead for the same arithmetic.

pinarm's time includes everything simulate() does: input checks, allocation, the reference and
controller calls, recording t, q, v, a, τ, the reference and s, and building the result.
Each baseline's final state is checked against pinarm's, so the loops compute the same run.

With ``--plant`` (the default; ``--no-plant`` skips it) the same three run again with joint
friction (viscous + smooth Coulomb, τ_f = −b q̇ − F_c tanh(q̇ / v_s), evaluated at each RK4
stage) and the joint limits (clamp + velocity reset after each step) on: pinarm with
``friction=Friction(...)`` and ``joint_limits=True``, the bare loops with the same arithmetic
written out. The issue's target: pinarm within 1.25 × the bare loop, with friction and limits on.

Then, in the same run, today's simulate against the baseline's (``--baseline SRC``, default
``/tmp/base17/src``, the commit f9b2c64 before issue 17 made ``simulate`` the B = 1 case of the one
batch loop): each in its own child process, interleaved, CPU time (the machine is shared), best of
``--repeat``; the ratio today / baseline in steps/s (target ≥ 0.95 on each arm).

Run: ``.venv/bin/python benchmarks/bench_simulate.py`` (``--repeat 5`` for steadier figures).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

import pinarm
from pinarm.arm.mimic import has_mimic

DT, DURATION = 1e-3, 10.0
N_STEPS = round(DURATION / DT)
LAM, K, PHI = 5.0, 10.0, 0.05
VISCOUS, COULOMB, V_S = 0.05, 0.2, 0.01


def bare_loop(
    model: Any, q0: np.ndarray, q_d: np.ndarray, *, rnea: bool, plant: bool = False
) -> np.ndarray:
    """SMC (sat) + RK4 in bare Pinocchio and numpy; returns the final (q, v). With ``plant``,
    friction at every stage and the joint-limit clamp after every step."""
    data = model.createData()
    nv = model.nv
    nb, nfc, inv_vs = np.full(nv, -VISCOUS), np.full(nv, -COULOMB), 1.0 / V_S
    lo, hi = np.array(model.lowerPositionLimit), np.array(model.upperPositionLimit)

    def fric(v: np.ndarray) -> np.ndarray:
        return nb * v + nfc * np.tanh(v * inv_vs)

    lam, k, inv_phi = np.full(nv, LAM), np.full(nv, K), np.full(nv, 1.0 / PHI)
    qd_d, qdd_d = np.zeros(nv), np.zeros(nv)
    h = np.full(nv, DT)
    h2, h6 = h / 2.0, h / 6.0
    Q, V, TAU = (
        np.empty((N_STEPS + 1, nv)),
        np.empty((N_STEPS + 1, nv)),
        np.empty((N_STEPS + 1, nv)),
    )
    q, v = q0.copy(), np.zeros(nv)
    for i in range(N_STEPS + 1):
        e = q - q_d
        ed = v - qd_d
        x = (ed + lam * e) * inv_phi
        np.minimum(x, 1.0, out=x)
        np.maximum(x, -1.0, out=x)
        a = qdd_d - lam * ed - k * x
        if rnea:
            tau = pin.rnea(model, data, q, v, a)
        else:
            tau = pin.crba(model, data, q) @ a + pin.nonLinearEffects(model, data, q, v)
        Q[i], V[i], TAU[i] = q, v, tau
        if i == N_STEPS:
            break
        if plant:
            k1 = pin.aba(model, data, q, v, tau + fric(v))
            v2 = v + h2 * k1
            k2 = pin.aba(model, data, q + h2 * v, v2, tau + fric(v2))
            v3 = v + h2 * k2
            k3 = pin.aba(model, data, q + h2 * v2, v3, tau + fric(v3))
            v4 = v + h * k3
            k4 = pin.aba(model, data, q + h * v3, v4, tau + fric(v4))
        else:
            k1 = pin.aba(model, data, q, v, tau)
            v2 = v + h2 * k1
            k2 = pin.aba(model, data, q + h2 * v, v2, tau)
            v3 = v + h2 * k2
            k3 = pin.aba(model, data, q + h2 * v2, v3, tau)
            v4 = v + h * k3
            k4 = pin.aba(model, data, q + h * v3, v4, tau)
        q = q + h6 * (v + 2.0 * (v2 + v3) + v4)
        v = v + h6 * (k1 + 2.0 * (k2 + k3) + k4)
        if plant and ((q > hi).any() or (q < lo).any()):
            up, down = q > hi, q < lo
            v = np.where((up & (v > 0)) | (down & (v < 0)), 0.0, v)
            q = np.minimum(np.maximum(q, lo), hi)
    return np.concatenate((q, v))


def pinarm_run(
    arm: pinarm.Arm, q0: np.ndarray, q_d: np.ndarray, *, plant: bool = False
) -> np.ndarray:
    """The same run through pinarm.simulate; returns the final (q, v)."""
    smc = pinarm.SlidingMode(arm, LAM, K, PHI, switching="sat")
    extra: dict[str, Any] = (
        {"friction": pinarm.Friction(VISCOUS, COULOMB, V_S), "joint_limits": True} if plant else {}
    )
    r = pinarm.simulate(arm, smc, pinarm.Step(q_d), DURATION, dt=DT, q0=q0, **extra)
    assert r.success, r.message
    return np.concatenate((r.q[-1], r.v[-1]))


def timed(fn: Any, *args: Any, **kwargs: Any) -> tuple[float, np.ndarray]:
    start = time.perf_counter()
    out = fn(*args, **kwargs)
    return time.perf_counter() - start, out


def bench(name: str, arm: pinarm.Arm, repeat: int, plant: bool = False) -> dict[str, float]:
    q0 = np.clip(arm.neutral(), arm.lower, arm.upper)  # the Panda's neutral is off joint 4's range
    q_d = q0 + 0.3 * np.where(np.arange(arm.nv) % 2 == 0, 1.0, -1.0)
    q_d = np.clip(q_d, arm.lower, arm.upper)
    best = {"pinarm": np.inf, "bare crba+nle": np.inf, "bare rnea": np.inf}
    if plant:
        best["pinarm ideal"] = np.inf  # the same process, interleaved: the plant's own cost
    finals: dict[str, np.ndarray] = {}
    for _ in range(repeat):
        for label in best:
            if label.startswith("pinarm"):
                elapsed, final = timed(pinarm_run, arm, q0, q_d, plant=label == "pinarm" and plant)
            else:
                rnea = label == "bare rnea"
                elapsed, final = timed(bare_loop, arm.model, q0, q_d, rnea=rnea, plant=plant)
            best[label] = min(best[label], elapsed)
            finals[label] = final
    for label in ("bare crba+nle", "bare rnea"):
        gap = float(np.abs(finals[label] - finals["pinarm"]).max())
        # stick-slip under Coulomb friction (the Panda's joint 7) magnifies the round-off
        # between crba·a + nle and rnea to ~1e-6; rnea is pinarm's arithmetic, bit for bit
        tol = 1e-5 if plant and label == "bare crba+nle" else 1e-9
        assert gap < tol, f"{name}: {label} ends {gap:g} away from pinarm's run"
    return best


def worker(arms: list[str], repeat: int) -> None:
    """Print {arm: steps/s} of ``pinarm_run`` by CPU time, best of ``repeat`` (one JSON line)."""
    rates = {}
    for name in arms:
        arm = (
            pinarm.load_arm(name, gravity=9.8)
            if name != "two_link"
            else pinarm.load_arm(gravity=9.8)
        )
        q0 = np.clip(arm.neutral(), arm.lower, arm.upper)
        q_d = np.clip(
            q0 + 0.3 * np.where(np.arange(arm.nv) % 2 == 0, 1.0, -1.0), arm.lower, arm.upper
        )
        best = np.inf
        for _ in range(repeat):
            start = time.process_time()
            pinarm_run(arm, q0, q_d)
            best = min(best, time.process_time() - start)
        rates[name] = N_STEPS / best
    print(json.dumps(rates))


def against_baseline(arms: list[str], repeat: int, baseline: str | None) -> None:
    """Today's simulate against the baseline's, interleaved child processes."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import _baseline

    src = _baseline.resolve(baseline)
    if src is None:
        return
    best: dict[str, dict[str, float]] = {"today": {}, "baseline": {}}
    for _ in range(repeat):
        for label, tree in (("baseline", src), ("today", None)):
            got = _baseline.run(__file__, ["--worker", "--repeat", "1", "--arms", *arms], tree)
            for name, rate in got.items():
                best[label][name] = max(best[label].get(name, 0.0), rate)
    print(f"\nsimulate today vs the baseline ({src}), CPU time, best of {repeat} interleaved runs:")
    print(f"{'arm':10} {'today':>12} {'baseline':>12} {'ratio':>7}   [steps/s]")
    for name in arms:
        t, b = best["today"][name], best["baseline"][name]
        print(f"{name:10} {t:>12,.0f} {b:>12,.0f} {t / b:>7.3f}")
    print("ratio = today's steps/s / the baseline's (target >= 0.95); one row, no threads")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per loop; the best counts")
    parser.add_argument("--arms", nargs="*", default=["two_link", "ur5", "panda"])
    parser.add_argument(
        "--plant",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="also time the runs with friction and joint limits on (default on)",
    )
    parser.add_argument("--baseline", default=None, help="the baseline's src folder")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        worker(args.arms, args.repeat)
        return
    print(
        f"SMC (sat) + RK4, dt = {DT * 1e3:g} ms, {DURATION:g} s = {N_STEPS} steps; "
        f"best of {args.repeat}; pin {pin.__version__}, numpy {np.__version__}"
    )
    header = f"{'arm':10} {'nv':>3} {'pinarm':>14} {'bare crba+nle':>16} {'bare rnea':>14} {'ratio':>8} {'ratio':>8}"
    print(header)
    print(
        f"{'':10} {'':>3} {'[steps/s]':>14} {'[steps/s]':>16} {'[steps/s]':>14} {'(crba)':>8} {'(rnea)':>8}"
    )
    for plant in (False, True) if args.plant else (False,):
        if plant:
            print(
                f"with friction (b = {VISCOUS:g} N·m·s/rad, F_c = {COULOMB:g} N·m, "
                f"v_s = {V_S:g} rad/s) and joint limits on, in pinarm and in the bare loops:"
            )
        for name in args.arms:
            arm = pinarm.load_arm(name, gravity=9.8)
            if has_mimic(arm.model):
                print(
                    f"{name:10} {arm.nv:>3}  skipped: the bare loops' pin.aba takes no mimic joint"
                )
                continue
            best = bench(name, arm, args.repeat, plant)
            rate = {k: N_STEPS / v for k, v in best.items()}
            tail = (
                f"  ({best['pinarm'] / best['pinarm ideal']:.3f} × pinarm without)" if plant else ""
            )
            print(
                f"{name:10} {arm.nv:>3} {rate['pinarm']:>14,.0f} {rate['bare crba+nle']:>16,.0f} "
                f"{rate['bare rnea']:>14,.0f} {best['pinarm'] / best['bare crba+nle']:>8.3f} "
                f"{best['pinarm'] / best['bare rnea']:>8.3f}{tail}"
            )
    print("ratio = pinarm's time / the bare loop's time (target ≤ 1.25 against crba+nle)")
    against_baseline(args.arms, args.repeat, args.baseline)


if __name__ == "__main__":
    main()
