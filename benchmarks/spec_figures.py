"""The figures of issue 23.2 (gains from a spec) for the closing note: what each design reaches,
on which task, how many simulations it took and how long (on this machine, now).

    python benchmarks/spec_figures.py
"""

from __future__ import annotations

import time

import numpy as np

import pinarm
from pinarm.tuning import InfeasibleSpecError, gains_from_spec

README_START = np.array([-1.5708, 0.0])
README_TARGET = np.array([0.8, 0.4])


def main() -> None:
    """One line per case."""
    arm = pinarm.load_arm(gravity=9.8)
    readme = {"start": README_START, "step": README_TARGET - README_START}
    cases = [
        ("pid", 2.0, 5.0, {}),
        ("pid", 2.0, 5.0, readme),
        ("smc", 1.0, 5.0, readme),
        ("ctc", 1.0, 5.0, readme),
        ("pid", 1.5, 0.0, {}),
        ("ctc", 0.2, 10.0, {"torque_limit": 10.0}),
        ("smc", 0.2, 10.0, {"torque_limit": 10.0}),
        ("pid", 0.2, 10.0, {"torque_limit": 10.0}),
    ]
    for kind, ts, os, options in cases:
        start = time.perf_counter()
        try:
            d = gains_from_spec(arm, kind, ts, os, **options)
        except InfeasibleSpecError as err:
            print(
                f"{kind} {ts:g} s / {os:g} %: InfeasibleSpecError ({time.perf_counter() - start:.1f} s): {err}"
            )
            continue
        line = f"{kind} {ts:g} s / {os:g} % ({time.perf_counter() - start:.1f} s): {d}"
        if not options:
            line += f"\n    on the README's task: {d.verify(arm, README_TARGET, README_START)}"
        print(line)


if __name__ == "__main__":
    main()
