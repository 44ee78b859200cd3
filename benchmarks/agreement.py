"""How closely Pinocchio's dynamics terms match the closed-form two-link model, as numbers.

Prints, for the paper's arm (gravity 9.8 m/s²), the largest norm-relative error
``‖pinocchio − closed form‖ / max(‖closed form‖, 1e-6)`` of M, C, C v, g, RNEA and ABA over random
states: angles in [−π, π], |v| ≤ 5 rad/s, |a| ≤ 20 rad/s², |τ| ≤ 20 N·m (seed 0).

Run: ``.venv/bin/python benchmarks/agreement.py [N_STATES]`` (default 10000).
"""

from __future__ import annotations

import sys

import numpy as np

import pinarm
from pinarm import analytic

FLOOR = 1e-6


def max_relative_errors(n: int, seed: int = 0) -> dict[str, float]:
    """The largest relative error of each term over ``n`` random states."""
    p = analytic.PAPER
    arm = pinarm.load_arm(gravity=p.g)
    no_gravity = pinarm.load_arm(gravity=0.0)
    rng = np.random.default_rng(seed)
    worst = dict.fromkeys(("M", "C", "Cv", "g", "rnea", "aba"), 0.0)
    for _ in range(n):
        q = rng.uniform(-np.pi, np.pi, 2)
        v = rng.uniform(-5.0, 5.0, 2)
        a = rng.uniform(-20.0, 20.0, 2)
        tau = rng.uniform(-20.0, 20.0, 2)
        C = analytic.coriolis_matrix(q, v, p)
        pairs = {
            "M": (arm.mass_matrix(q), analytic.mass_matrix(q, p)),
            "C": (arm.coriolis_matrix(q, v), C),
            "Cv": (no_gravity.bias(q, v), C @ v),
            "g": (arm.gravity(q), analytic.gravity(q, p)),
            "rnea": (arm.inverse_dynamics(q, v, a), analytic.inverse_dynamics(q, v, a, p)),
            "aba": (arm.forward_dynamics(q, v, tau), analytic.forward_dynamics(q, v, tau, p)),
        }
        for key, (x, y) in pairs.items():
            err = np.linalg.norm(x - y) / max(float(np.linalg.norm(y)), FLOOR)
            worst[key] = max(worst[key], float(err))
    return worst


def main() -> None:
    """Print the table."""
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10000
    print(
        f"paper's arm, {n} random states, max ‖pin − closed form‖ / max(‖closed form‖, {FLOOR:g})"
    )
    for key, err in max_relative_errors(n).items():
        print(f"  {key:5s} {err:.2e}")


if __name__ == "__main__":
    main()
