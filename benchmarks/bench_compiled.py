"""The compiled plant stepper: issue 18's speed figures, each a ratio measured in the same run.

The run: sliding mode control (boundary layer, exact model) holding a step, RK4 at 1 kHz.
Printed (steps/s or rollout-steps/s, best of 3, and the ratios with their targets):

- one rollout (``pinarm.simulate``, B = 1) with the compiled and the numpy stepper, against
  MuJoCo stepping the same model (its MJCF built here from the Pinocchio model: same joints,
  placements, inertias, armature and gravity; the largest |q̈| difference at random states is
  printed) with the same controller object called from Python every step; target ≥ 1.5 ×;
- B = 1024: 1024 distinct plants (payloads) against one shared plant (≥ 0.8 ×); one plant
  against the bare ``rneaInParallel`` + ``abaInParallel`` loop of ``bench_batch.py`` (≥ 1.0 ×);
  2 threads against 1 (≥ 1.7 ×; meaningful only when 2 cores are free);
- batched, B = 256: the full Panda (mimic finger, nv = 8) against its 7-DoF arm, and the paper's
  arm with a continuous elbow (nq = 3) against the paper's arm (≥ 0.8 × each).

- with ``--cli``: the wall time of ``pinarm compare --no-animations`` and of ``pinarm sweep`` on
  ``examples/sweeps/robustness_paper_arm.toml``, each with ``PINARM_BACKEND=numpy`` (before)
  and with the compiled stepper (after), in fresh processes.

Run: ``python benchmarks/bench_compiled.py [--quick] [--arms paper,ur5,panda] [--cli]`` (needs
``pip install 'pinarm[bench]'`` for MuJoCo; a few minutes, ``--quick`` about one).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

import pinarm
from pinarm.simulation import plant as plant_mod

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_batch import bare_loop

ARMS = {"paper": None, "ur5": "ur5", "panda": "panda_arm"}


CLOCK = time.process_time
"""CPU time of the process (the machines are shared: wall time measures the neighbours); the
thread-scaling figure uses wall time (``WALL``), meaningful only on two free cores."""
WALL = time.perf_counter


def best(fn: Callable[[], Any], work: int, repeat: int = 3, clock: Any = None) -> float:
    """``work`` / the best time of ``repeat`` calls (CPU time unless ``clock`` says otherwise)."""
    clock = clock or CLOCK
    t = float("inf")
    for _ in range(repeat):
        start = clock()
        fn()
        t = min(t, clock() - start)
    return work / t


def load(name: str) -> pinarm.Arm:
    return pinarm.load_arm(ARMS[name], gravity=9.8) if ARMS[name] else pinarm.load_arm(gravity=9.8)


def task(arm: pinarm.Arm) -> tuple[Any, Any, np.ndarray]:
    smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2, switching="sat")
    start = arm.angles(arm.neutral())
    return smc, pinarm.Step(start + 0.3, initial=start), np.asarray(arm.neutral())


# -- MuJoCo, built from the Pinocchio model ---------------------------------------------------------


def mjcf(model: pin.Model) -> str:
    """An MJCF of ``model`` (1-DoF revolute/prismatic joints): bodies at Pinocchio's joint
    placements, each joint's axis from its motion subspace, inertias as Pinocchio holds them."""
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    children: dict[int, list[int]] = {}
    for j in range(1, model.njoints):
        children.setdefault(model.parents[j], []).append(j)

    def body(j: int, indent: str) -> str:
        M = model.jointPlacements[j]
        quat = pin.Quaternion(M.rotation).coeffs()  # x y z w
        S = np.asarray(data.joints[j].S).reshape(6, -1)[:, 0]
        lin, ang = S[:3], S[3:]
        kind, axis = ("hinge", ang) if np.linalg.norm(ang) > 0.5 else ("slide", lin)
        inert = model.inertias[j]
        I = np.asarray(inert.inertia)  # noqa: E741
        p = " ".join(f"{x:.17g}" for x in M.translation)
        q = f"{quat[3]:.17g} {quat[0]:.17g} {quat[1]:.17g} {quat[2]:.17g}"
        full = " ".join(f"{x:.17g}" for x in (I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]))
        out = [
            f'{indent}<body name="b{j}" pos="{p}" quat="{q}">',
            f'{indent}  <joint name="j{j}" type="{kind}" axis="{" ".join(f"{x:.17g}" for x in axis)}"'
            f' armature="{model.armature[model.joints[j].idx_v]:.17g}" damping="0" limited="false"/>',
            f'{indent}  <inertial pos="{" ".join(f"{x:.17g}" for x in inert.lever)}" '
            f'mass="{inert.mass:.17g}" fullinertia="{full}"/>',
        ]
        out += [body(c, indent + "  ") for c in children.get(j, [])]
        out.append(f"{indent}</body>")
        return "\n".join(out)

    g = " ".join(f"{x:.17g}" for x in model.gravity.linear)
    bodies = "\n".join(body(c, "    ") for c in children.get(0, []))
    return (
        '<mujoco model="from_pinocchio">\n'
        '  <compiler boundmass="1e-9" boundinertia="1e-12"/>\n'
        f'  <option timestep="0.001" integrator="RK4" gravity="{g}">\n'
        '    <flag contact="disable" constraint="disable"/>\n  </option>\n'
        f"  <worldbody>\n{bodies}\n  </worldbody>\n</mujoco>\n"
    )


def mujoco_setup(arm: pinarm.Arm) -> tuple[Any, Any, float]:
    """MuJoCo's model and data of ``arm``, and the largest |q̈_mujoco − q̈_pinocchio|."""
    import mujoco

    m = mujoco.MjModel.from_xml_string(mjcf(arm.model))
    d = mujoco.MjData(m)
    rng = np.random.default_rng(0)
    worst = 0.0
    pdata = arm.model.createData()
    for _ in range(20):
        q, v, tau = (rng.uniform(-1, 1, arm.nv) for _ in range(3))
        d.qpos[:], d.qvel[:], d.qfrc_applied[:] = q, v, tau
        mujoco.mj_forward(m, d)
        a = pin.aba(arm.model, pdata, q, v, tau)
        worst = max(worst, float(np.abs(d.qacc - a).max()))
    return m, d, worst


def mujoco_loop(arm: pinarm.Arm, m: Any, d: Any, steps: int) -> None:
    """MuJoCo steps the plant; the same pinarm controller, called from Python every step."""
    import mujoco

    smc, step, q0 = task(arm)
    smc.bind(arm, rows=1)
    d.qpos[:], d.qvel[:] = q0, 0.0
    mujoco.mj_forward(m, d)
    Q, V = np.empty((steps, arm.nq)), np.empty((steps, arm.nv))
    dt = 1e-3
    compute, mj_step = smc.compute, mujoco.mj_step
    for i in range(steps):
        t = i * dt
        q, v = d.qpos.copy(), d.qvel.copy()
        Q[i], V[i] = q, v
        tau = compute(t, q[None], v[None], step(t))
        d.qfrc_applied[:] = tau[0]
        mj_step(m, d)


# -- the figures ------------------------------------------------------------------------------------


def one_rollout(name: str, quick: bool) -> dict[str, float]:
    arm = load(name)
    smc, step, q0 = task(arm)
    steps = 1000 if quick else 3000
    out: dict[str, float] = {}
    for backend in ("compiled", "numpy"):
        plant_mod.BACKEND = backend
        out[backend] = best(lambda: pinarm.simulate(arm, smc, step, steps * 1e-3, q0=q0), steps)
    plant_mod.BACKEND = None
    m, d, worst = mujoco_setup(arm)
    out["mujoco"] = best(lambda: mujoco_loop(arm, m, d, steps), steps)
    out["agreement"] = worst
    return out


def batch_rate(arm: pinarm.Arm, rows: int, steps: int, clock: Any = None, **kw: Any) -> float:
    smc, step, q0 = task(arm)
    q = np.tile(q0, (rows, 1))

    def run() -> None:
        pinarm.simulate_batch(arm, smc, step, steps * 1e-3, q0=q, keep="final", **kw)

    return best(run, rows * steps, repeat=2, clock=clock)


def batched(name: str, quick: bool) -> dict[str, float]:
    arm = load(name)
    rows, steps = 1024, 40 if quick else 150
    rng = np.random.default_rng(1)
    plants = [arm.with_payload(float(x)) for x in rng.uniform(0.1, 2.0, rows)]
    out = {
        "stepper_shared": stepper_rate(arm, rows, steps),
        "stepper_distinct": stepper_rate(arm, rows, steps, plants),
        "shared": batch_rate(arm, rows, steps, num_threads=1),
        "distinct": batch_rate(arm, rows, steps, plants=plants, num_threads=1),
        "shared_1t_wall": batch_rate(arm, rows, steps, clock=WALL, num_threads=1),
        "shared_2t_wall": batch_rate(arm, rows, steps, clock=WALL, num_threads=2),
    }
    plant_mod.BACKEND = "numpy"
    out["numpy_shared"] = batch_rate(arm, rows, steps, num_threads=1)
    out["numpy_distinct"] = batch_rate(arm, rows, steps, plants=plants, num_threads=1)
    plant_mod.BACKEND = None
    out["bare"] = best(lambda: bare_loop(arm, rows, steps, 1), rows * steps, repeat=2)
    return out


def stepper_rate(arm: pinarm.Arm, rows: int, steps: int, plants: list[Any] | None = None) -> float:
    """The compiled stepper alone (no controller, no loop): ``steps`` intervals of one RK4 step,
    a constant torque, ``rows`` rows [rollout-steps/s]."""
    from pinarm.simulation.plant import PlantRows, compiled

    models = (arm.model,) if plants is None else tuple(p.model for p in plants)
    group = np.zeros(rows, dtype=np.intp) if plants is None else np.arange(rows, dtype=np.intp)
    s = compiled.CompiledStepper(PlantRows(models, group, "rk4", 1e-3))
    q0, v0 = np.tile(arm.neutral(), (rows, 1)), np.zeros((rows, arm.nv))
    tau = np.full((rows, arm.nv), 0.1)
    Q, V, A = np.empty((1, rows, arm.nq)), np.empty((1, rows, arm.nv)), np.empty((1, rows, arm.nv))

    def run() -> None:
        q, v = q0, v0
        for _ in range(steps):
            out = s.step_interval(q, v, tau, None, 1, True, Q, V, A, None)
            q, v = out.q, out.v

    return best(run, rows * steps, repeat=2)


def continuous_paper_arm() -> pinarm.Arm:
    """The paper's arm with its elbow a continuous joint (nq = 3, nv = 2)."""
    text = Path(pinarm.load_arm().urdf_path).read_text()
    head, _, tail = text.partition('<joint name="joint2" type="revolute"')
    import tempfile

    path = Path(tempfile.mkdtemp()) / "two_link_continuous.urdf"
    path.write_text(head + '<joint name="joint2" type="continuous"' + tail)
    return pinarm.load_arm(str(path), gravity=9.8)


def special_joints(quick: bool) -> dict[str, float]:
    rows, steps = 256, 40 if quick else 120
    out = {
        "panda_full": batch_rate(pinarm.load_arm("panda", gravity=9.8), rows, steps),
        "panda_arm": batch_rate(load("panda"), rows, steps),
        "continuous": batch_rate(continuous_paper_arm(), rows, steps),
        "paper": batch_rate(load("paper"), rows, steps),
    }
    for name, arm in (("panda_full", pinarm.load_arm("panda", gravity=9.8)),
                      ("panda_arm", load("panda")), ("continuous", continuous_paper_arm()),
                      ("paper", load("paper"))):  # fmt: skip
        out[f"stepper_{name}"] = stepper_rate(arm, rows, 4 * steps)
    plant_mod.BACKEND = "numpy"
    out["numpy_panda_full"] = batch_rate(pinarm.load_arm("panda", gravity=9.8), rows, steps)
    out["numpy_continuous"] = batch_rate(continuous_paper_arm(), rows, steps)
    plant_mod.BACKEND = None
    return out


def cli_times() -> dict[str, float]:
    """Wall time [s] of ``pinarm compare`` and ``pinarm sweep`` per backend, fresh processes."""
    import os
    import subprocess
    import tempfile

    root = Path(__file__).resolve().parents[1]
    out: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        commands = {
            "compare": ["compare", "--no-animations", "--out", f"{tmp}/compare"],
            "sweep": ["sweep", "--config", str(root / "examples/sweeps/robustness_paper_arm.toml"),
                      "--out", f"{tmp}/sweep"],
        }  # fmt: skip
        for backend in ("numpy", "compiled"):
            for name, argv in commands.items():
                env = {**os.environ, "PINARM_BACKEND": backend}
                start = time.perf_counter()
                subprocess.run([sys.executable, "-m", "pinarm.cli", *argv], env=env, check=True,
                               capture_output=True, timeout=1800)  # fmt: skip
                out[f"{name} {backend}"] = time.perf_counter() - start
    return out


def verdict(ratio: float, target: float) -> str:
    return f"{ratio:6.2f} x   (target >= {target:g}: {'met' if ratio >= target else 'NOT met'})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--arms", default="paper,ur5,panda")
    parser.add_argument("--cli", action="store_true", help="also time pinarm compare and sweep")
    args = parser.parse_args()
    from pinarm.simulation.plant import compiled

    if not compiled.available():
        raise SystemExit(compiled.unavailable_reason())
    arms = args.arms.split(",")
    print("one rollout, B = 1 (pinarm.simulate; SMC sat, RK4, 1 kHz) [steps/s]")
    for name in arms:
        r = one_rollout(name, args.quick)
        print(f"  {name:6s} compiled {r['compiled']:9.0f}  numpy {r['numpy']:9.0f}  "
              f"MuJoCo+Python controller {r['mujoco']:9.0f}  (max |a_mj - a_pin| "
              f"{r['agreement']:.1e} rad/s^2)")  # fmt: skip
        print(f"         compiled / MuJoCo   {verdict(r['compiled'] / r['mujoco'], 1.5)}")
        print(f"         compiled / numpy    {r['compiled'] / r['numpy']:6.2f} x")
    print("B = 1024, keep='final' [rollout-steps/s]")
    for name in arms:
        r = batched(name, args.quick)
        print(f"  {name:6s} shared {r['shared']:9.0f}  distinct {r['distinct']:9.0f}  "
              f"2 threads (wall) {r['shared_2t_wall']:9.0f}  bare rnea+aba loop {r['bare']:9.0f}  "
              f"numpy shared {r['numpy_shared']:9.0f}  numpy distinct {r['numpy_distinct']:9.0f}")  # fmt: skip
        print(f"         distinct / shared   {verdict(r['distinct'] / r['shared'], 0.8)}")
        print(f"           the stepper alone: {r['stepper_distinct']:9.0f} / "
              f"{r['stepper_shared']:9.0f} = {r['stepper_distinct'] / r['stepper_shared']:5.2f} x")  # fmt: skip
        print(f"         shared / bare loop  {verdict(r['shared'] / r['bare'], 1.0)}")
        print(
            f"         2 / 1 threads       {verdict(r['shared_2t_wall'] / r['shared_1t_wall'], 1.7)}"
        )
        print(f"         distinct: compiled / numpy {r['distinct'] / r['numpy_distinct']:6.2f} x")
    print("B = 256, mimic and continuous joints [rollout-steps/s]")
    r = special_joints(args.quick)
    print(f"  full Panda (mimic, nv = 8) {r['panda_full']:9.0f}  Panda arm (nv = 7) "
          f"{r['panda_arm']:9.0f}  -> {verdict(r['panda_full'] / r['panda_arm'], 0.8)}")  # fmt: skip
    print(f"  paper arm, continuous elbow {r['continuous']:9.0f}  paper arm {r['paper']:9.0f}  "
          f"-> {verdict(r['continuous'] / r['paper'], 0.8)}")  # fmt: skip
    for a, b_ in (("panda_full", "panda_arm"), ("continuous", "paper")):
        x, y = r[f"stepper_{a}"], r[f"stepper_{b_}"]
        print(f"  the stepper alone: {a} {x:9.0f} / {b_} {y:9.0f} = {x / y:5.2f} x")
    print(f"  compiled / numpy: full Panda {r['panda_full'] / r['numpy_panda_full']:6.2f} x, "
          f"continuous {r['continuous'] / r['numpy_continuous']:6.2f} x")  # fmt: skip
    if args.cli:
        t = cli_times()
        for name in ("compare", "sweep"):
            before, after = t[f"{name} numpy"], t[f"{name} compiled"]
            print(f"  pinarm {name}: numpy stepper {before:6.1f} s, compiled {after:6.1f} s "
                  f"({before / after:4.2f} x)")  # fmt: skip


if __name__ == "__main__":
    main()
