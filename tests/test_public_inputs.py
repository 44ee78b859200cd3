"""Public functions given values of the wrong type: one PinarmError line naming the argument,
never a raw ValueError, TypeError or AttributeError from numpy or Python."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

import pinarm
from pinarm.sweep import Grid, Space, Uniform

ARM = pinarm.load_arm()
SMC = pinarm.SlidingMode(ARM, lam=5.0, k=20.0, phi=0.2)
STEP = pinarm.Step([0.8, 0.4])

CASES: dict[str, tuple[Callable[[], object], str]] = {
    "simulate_batch q0 text": (
        lambda: pinarm.simulate_batch(ARM, SMC, STEP, 0.1, q0=[["a", "b"]]),
        "q0: expected numbers",
    ),
    "simulate_batch v0 ragged": (
        lambda: pinarm.simulate_batch(ARM, SMC, STEP, 0.1, q0=np.zeros((2, 2)), v0=[[0], [0, 1]]),
        "v0: expected numbers",
    ),
    "simulate_batch 10 M rollouts": (
        lambda: pinarm.simulate_batch(ARM, SMC, STEP, 0.1, q0=np.zeros((10**7, 2)), keep="final"),
        "MAX_ROLLOUTS",
    ),
    "load_arm package_dirs=5": (lambda: pinarm.load_arm(package_dirs=5), "package_dirs"),
    "load_arm locked=5": (lambda: pinarm.load_arm(locked=5), "locked: expected joint names"),
    "load_arm strict='no'": (lambda: pinarm.load_arm(strict="no"), "strict must be"),
    "load_arm xacro_args list": (lambda: pinarm.load_arm(xacro_args=["a"]), "xacro_args"),
    "Uniform('a', 1.0)": (lambda: Uniform("a", 1.0), "Uniform: low must be a number"),
    "Uniform step text": (lambda: Uniform(0.0, 1.0, "x"), "step must be a number"),
    "Grid text": (lambda: Grid(["a"]), "Grid: the values must be numbers"),
    "Grid.linspace num 2.5": (lambda: Grid.linspace(0, 1, 2.5), "whole number"),
    "Space n text": (lambda: Space({"k": Uniform(0, 1)}, n="a", seed=0), "whole number"),
    "Space n 1e9": (lambda: Space({"k": Uniform(0, 1)}, n=1e9, seed=0), "MAX_ROLLOUTS"),
    "Space crossed 1e15": (
        lambda: Space(
            {f"q0[{j}]": Grid(np.arange(10**5.0)) for j in range(2)}
            | {"k": Grid(np.arange(10**5.0))}
        ),
        "MAX_ROLLOUTS",
    ),
    "Space seed -1": (lambda: Space({"k": Uniform(0, 1)}, n=2, seed=-1), "seed must be"),
    "sweep chunk text": (
        lambda: pinarm.sweep(ARM, SMC, STEP, 0.1, q0=[0, 0], chunk="a"),
        "chunk: expected a number",
    ),
    "sweep metrics 5": (
        lambda: pinarm.sweep(ARM, SMC, STEP, 0.1, q0=[0, 0], metrics=5),
        "metrics: expected a list",
    ),
    "Sensor delay 1e9": (lambda: pinarm.Sensor(delay=10**9), "MAX_DELAY"),
    "Sensor seed -1": (lambda: pinarm.Sensor(seed=-1), "Sensor seed"),
    "Sensor velocity list": (lambda: pinarm.Sensor(velocity=["true"]), "Sensor velocity"),
    "with_payload text": (lambda: ARM.with_payload("a"), "payload mass: expected a number"),
    "record fps text": (
        lambda: pinarm.viz.record(ARM, pinarm.simulate(ARM, SMC, STEP, 0.02), fps="a"),
        "fps: expected a number",
    ),
}


@pytest.mark.parametrize("name", list(CASES))
def test_a_wrong_type_is_one_pinarm_error_line(name: str) -> None:
    """Each case ends in a PinarmError whose one line names what is wrong."""
    make, words = CASES[name]
    with pytest.raises(pinarm.PinarmError, match=words) as err:
        make()
    assert "\n" not in str(err.value)
