"""Gains from a spec (pinarm.tuning.design, earlier pinarm.design): the spec is met in an independent simulation, the CTC's
bandwidth matches the closed form, and infeasible specs are one clear error."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import pinarm
from pinarm import metrics
from pinarm.tuning import design

CRITICAL_SETTLING = brentq(lambda x: (1 + x) * math.exp(-x) - 0.02, 1.0, 20.0)
"""ω t_s of a critically damped double pole for the 2 % band: (1 + x) e^(−x) = 0.02, x ≈ 5.834."""


def achieved(arm: pinarm.Arm, d: design.SpecDesign, step: float = 0.5) -> tuple[float, float]:
    """The settling time and overshoot of the design's gains, simulated afresh (worst joint)."""
    start = np.zeros(arm.nv)
    target = start + step
    r = pinarm.simulate(
        arm, d.controller(arm), pinarm.Step(target, initial=start), 3 * d.spec_settling_time
    )
    infos = metrics.step_info(r.t, r.q, start, target)
    return max(i.settling_time for i in infos), max(i.overshoot for i in infos)


@pytest.mark.parametrize(("kind", "ts", "os"), [("ctc", 1.0, 5.0), ("smc", 1.0, 2.0)])
def test_the_spec_is_met_in_simulation(paper_arm, kind, ts, os) -> None:
    d = design.gains_from_spec(paper_arm, kind, settling_time=ts, overshoot=os)
    assert d.kind == kind and d.spec_settling_time == ts and d.spec_overshoot == os
    t_s, overshoot = achieved(paper_arm, d)
    assert t_s == pytest.approx(d.settling_time, abs=1e-9)
    assert abs(t_s / ts - 1) <= design.SETTLING_TOLERANCE
    assert overshoot <= os + design.OVERSHOOT_TOLERANCE


def test_the_ctc_bandwidth_is_the_closed_form_one(paper_arm) -> None:
    """On the nominal arm the CTC loop is a critically damped double pole at −ω, so the achieved
    settling time is x/ω with (1 + x) e^(−x) = 0.02, and there is no overshoot."""
    d = design.ctc_from_spec(paper_arm, settling_time=0.8, overshoot=0.0)
    assert d.settling_time == pytest.approx(CRITICAL_SETTLING / d.bandwidth, abs=2e-3)
    assert d.overshoot == 0.0
    assert d.gains == {"kp": [d.bandwidth**2] * 2, "kd": [2 * d.bandwidth] * 2}


def test_the_pid_meets_a_lenient_spec(paper_arm) -> None:
    d = design.pid_from_spec(paper_arm, settling_time=2.0, overshoot=25.0)
    t_s, overshoot = achieved(paper_arm, d)
    assert abs(t_s / 2.0 - 1) <= design.SETTLING_TOLERANCE
    assert overshoot <= 25.0 + design.OVERSHOOT_TOLERANCE
    assert set(d.gains) == {"kp", "ki", "kd"}


def test_a_spec_too_fast_for_the_torque_limit_is_infeasible(paper_arm) -> None:
    with pytest.raises(design.InfeasibleSpecError) as info:
        design.ctc_from_spec(paper_arm, settling_time=0.2, overshoot=5.0, torque_limit=20.0)
    text = str(info.value)
    assert "0.2 s is out of reach" in text and "torque limit" in text and "closest found" in text
    assert isinstance(info.value, pinarm.PinarmError) and len(text.splitlines()) == 1


def test_less_overshoot_than_the_structure_gives_is_infeasible(paper_arm, monkeypatch) -> None:
    """With only the triple pole to try, the PID cannot settle without overshoot on this arm."""
    monkeypatch.setattr(design, "PID_RATIOS", (1.0,))
    with pytest.raises(design.InfeasibleSpecError, match=r"overshoot: 0 % is out of reach"):
        design.pid_from_spec(paper_arm, settling_time=1.5, overshoot=0.0)


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"settling_time": 0.01}, "settling_time: must be"),
        ({"settling_time": 1.0, "overshoot": -1.0}, "overshoot: must be"),
        ({"settling_time": 1.0, "kind": "none"}, "no gains to design"),
        ({"settling_time": 1.0, "kind": "lqr"}, "controller: expected one of"),
        ({"settling_time": 1.0, "step": 0.0}, "step:"),
    ],
)
def test_bad_specs_are_one_clear_error(paper_arm, kwargs, words) -> None:
    args = {"kind": "ctc", "overshoot": 5.0, **kwargs}
    with pytest.raises(pinarm.ConfigurationError, match=words):
        design.gains_from_spec(paper_arm, **args)


def test_pinarm_design_is_the_tuning_module_under_its_earlier_name() -> None:
    """``pinarm.design`` (the README's name) and ``import pinarm.design`` reach the tuning module."""
    import importlib

    assert pinarm.design is design
    assert importlib.import_module("pinarm.design") is design
    assert pinarm.design.pid_from_spec is pinarm.tuning.pid_from_spec
