"""Whether ``pinarm.simulate`` gives the numbers of an earlier pinarm, bit for bit, for every
controller kind: the check that the controllers' rows rewrite (issue 17) changed no arithmetic.

Runs the same cases under two source trees, each in its own process, and compares q, τ, s and
the message of every run exactly (``numpy.array_equal``). The cases: the paper's arm, UR5 and the
paper's arm with continuous joints × PID (both derivative forms), SlidingMode (sign, sat, tanh),
ComputedTorquePD, SuperTwistingSMC, IntegralSMC (on and off the surface), AdaptiveSMC and
ZeroTorque, with and without a torque limit of 15 N·m (paper's arm and UR5); and the
operational-space controller on a pick-and-place task of the paper's arm.

Run (baseline f9b2c64, the commit before the rewrite)::

    git worktree add --detach /tmp/pinarm-base f9b2c64
    .venv/bin/python benchmarks/same_as_before.py /tmp/pinarm-base/src
"""

from __future__ import annotations

import pickle
import subprocess
import sys
import tempfile
from pathlib import Path

CASES = r"""
import pathlib, pickle, sys, tempfile
import numpy as np, pinarm

def kinds(arm):
    n = arm.nv
    yield "pid", pinarm.PID(kp=np.linspace(40, 60, n), ki=5.0, kd=8.0)
    yield "pid-err", pinarm.PID(kp=30.0, ki=3.0, kd=4.0, derivative="error")
    for sw in ("sign", "sat", "tanh"):
        yield f"smc-{sw}", pinarm.SlidingMode(arm, 5.0, np.linspace(10, 20, n), 0.2, sw)
    yield "ctc", pinarm.ComputedTorquePD(arm, kp=25.0, kd=10.0)
    yield "sta", pinarm.SuperTwistingSMC(arm, lam=5.0, k1=6.0, k2=20.0)
    yield "ismc", pinarm.IntegralSMC(arm, lam=10.0, ki=25.0, k=10.0, phi=0.05)
    yield "ismc-off", pinarm.IntegralSMC(arm, 10.0, 25.0, 10.0, 0.05, start_on_surface=False)
    yield "asmc", pinarm.AdaptiveSMC(arm, 5.0, 20.0, 0.05, 0.2, k0=1.0, k_min=0.5)
    yield "zero", pinarm.ZeroTorque()

def keep(r):
    return (r.q.copy(), r.tau.copy(), None if r.s is None else r.s.copy(), r.message)

out = {}
paper, ur5 = pinarm.load_arm(gravity=9.8), pinarm.load_arm("ur5")
refs = {"paper": pinarm.Step([0.8, 0.4], initial=[-1.5708, 0.0]),
        "ur5": pinarm.Step(np.linspace(0.3, -0.3, 6))}
for name, arm in (("paper", paper), ("ur5", ur5)):
    for kind, ctl in kinds(arm):
        for limit in (None, 15.0):
            kw = {} if limit is None else {"torque_limit": limit}
            out[(name, kind, limit)] = keep(
                pinarm.simulate(arm, ctl, refs[name], 0.6, control_dt=0.002, **kw))
points = {"home": [1.2, 0.0, 0.6], "pick": [1.0, 0.0, -0.8], "place": [-0.5, 0.0, 1.0]}
task = pinarm.CartesianPickAndPlace(paper, "ee", points, 1.0, 0.5, t0=0.2)
osc = pinarm.OperationalSpaceController(paper, task, kp=25.0, kd=10.0, null_kp=4.0)
out[("paper", "osc", None)] = keep(pinarm.simulate(paper, osc, task, 1.0))
path = pathlib.Path(tempfile.mkdtemp()) / "continuous.urdf"
path.write_text(pinarm.arm.robots.default_urdf().read_text()
                .replace('type="revolute"', 'type="continuous"'))
cont = pinarm.load_arm(path, gravity=9.8)
for kind, ctl in kinds(cont):
    out[("continuous", kind, None)] = keep(pinarm.simulate(cont, ctl, pinarm.Step([3.0, -0.4]), 0.5))
pickle.dump(out, open(sys.argv[1], "wb"))
"""


def run(src: str, folder: Path, tag: str) -> dict:
    script, result = folder / "cases.py", folder / f"{tag}.pkl"
    script.write_text(CASES)
    subprocess.run([sys.executable, str(script), str(result)], check=True, cwd=folder,
                   env={"PYTHONPATH": src, "PATH": "/usr/bin:/bin"})  # fmt: skip
    with result.open("rb") as f:
        return pickle.load(f)


def main() -> None:
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    here = str(Path(__file__).resolve().parents[1] / "src")
    with tempfile.TemporaryDirectory() as tmp:
        before, now = run(sys.argv[1], Path(tmp), "before"), run(here, Path(tmp), "now")
    differ = []
    for case, old in before.items():
        new = now[case]
        for what, a, b in zip(("q", "tau", "s", "message"), old, new, strict=True):
            same = (
                a == b if a is None or isinstance(a, str) else a.shape == b.shape and (a == b).all()
            )
            if not same:
                differ.append(f"{case} {what}")
    print(f"{len(before)} simulate runs compared bit for bit; {len(differ)} differ")
    for line in differ:
        print("  ", line)


if __name__ == "__main__":
    main()
