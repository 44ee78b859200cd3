"""The cost of pinarm's input checks: Arm methods vs the bare Pinocchio calls they wrap.

Prints, for the paper's arm, the time per call [µs] of ``arm.mass_matrix``, ``arm.bias`` and
``arm.forward_dynamics`` and of ``pin.crba``, ``pin.nonLinearEffects`` and ``pin.aba`` on the same
model and inputs in the same run, and their ratios (best of 7 repeats).

Run: ``.venv/bin/python benchmarks/bench_arm.py [ROBOT]`` (default: the paper's arm).
"""

from __future__ import annotations

import sys
import timeit
from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin

import pinarm


def per_call_us(fn: Callable[[], Any], number: int = 20_000) -> float:
    """The best time per call over 7 repeats [µs]."""
    return min(timeit.repeat(fn, number=number, repeat=7)) / number * 1e6


def main() -> None:
    """Print the table."""
    arm = pinarm.load_arm(sys.argv[1] if len(sys.argv) > 1 else None)
    model, data = arm.model, arm.model.createData()
    rng = np.random.default_rng(0)
    q = arm.random_configuration(rng)
    v = rng.uniform(-1, 1, arm.nv)
    tau = rng.uniform(-1, 1, arm.nv)
    pairs = {
        "mass_matrix": (lambda: arm.mass_matrix(q), lambda: pin.crba(model, data, q)),
        "bias": (lambda: arm.bias(q, v), lambda: pin.nonLinearEffects(model, data, q, v)),
        "forward_dynamics": (
            lambda: arm.forward_dynamics(q, v, tau),
            lambda: pin.aba(model, data, q, v, tau),
        ),
    }
    print(f"{arm.name} (nv = {arm.nv}): time per call [µs], best of 7")
    print(f"  {'method':18s} {'Arm':>8s} {'bare pin':>9s} {'ratio':>6s}")
    for name, (wrapped, bare) in pairs.items():
        t_arm, t_pin = per_call_us(wrapped), per_call_us(bare)
        print(f"  {name:18s} {t_arm:8.2f} {t_pin:9.2f} {t_arm / t_pin:6.2f}")


if __name__ == "__main__":
    main()
