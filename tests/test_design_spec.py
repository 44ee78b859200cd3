"""Gains from a spec (pinarm.tuning.design, earlier pinarm.design): the spec is met in an independent simulation, the CTC's
bandwidth matches the closed form, and infeasible specs are one clear error."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import pinarm
from pinarm import metrics
from pinarm.controllers.gains import pid_pole_ratio
from pinarm.tuning import _spec_search, design

CRITICAL_SETTLING = brentq(lambda x: (1 + x) * math.exp(-x) - 0.02, 1.0, 20.0)
"""ω t_s of a critically damped double pole for the 2 % band: (1 + x) e^(−x) = 0.02, x ≈ 5.834."""


README_START = np.array([-1.5708, 0.0])
README_TARGET = np.array([0.8, 0.4])
"""The README's task: the paper's arm hanging at rest, then a step to a pick pose [rad]."""


def achieved(
    arm: pinarm.Arm,
    d: design.SpecDesign,
    target: np.ndarray | None = None,
    start: np.ndarray | None = None,
) -> tuple[float, float]:
    """The settling time and overshoot of the design's gains, simulated afresh (worst joint), on
    a step from ``start`` (default neutral) to ``target`` (default 0.5 rad on every joint)."""
    begin = np.zeros(arm.nv) if start is None else start
    goal = begin + 0.5 if target is None else target
    r = pinarm.simulate(
        arm, d.controller(arm), pinarm.Step(goal, initial=begin), 3 * d.spec_settling_time
    )
    infos = metrics.step_info(r.t, r.q, begin, goal)
    return max(i.settling_time for i in infos), max(i.overshoot for i in infos)


@pytest.mark.parametrize(("kind", "ts", "os"), [("ctc", 1.0, 5.0), ("smc", 1.0, 2.0)])
def test_the_spec_is_met_in_simulation(paper_arm, kind, ts, os) -> None:
    d = design.gains_from_spec(paper_arm, kind, settling_time=ts, overshoot=os)
    assert d.kind == kind and d.spec_settling_time == ts and d.spec_overshoot == os
    t_s, overshoot = achieved(paper_arm, d)
    assert t_s == pytest.approx(d.settling_time, abs=1e-9)
    assert (1 - design.SETTLING_TOLERANCE) * ts <= t_s <= ts
    assert overshoot <= os and d.method == "rule"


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
    assert (1 - design.SETTLING_TOLERANCE) * 2.0 <= t_s <= 2.0
    assert overshoot <= 25.0
    assert set(d.gains) == {"kp", "ki", "kd"}


def test_a_design_says_its_task_and_another_task_is_measured_not_assumed(paper_arm) -> None:
    """The design names the step it was verified on; on the README's task the same gains miss
    the spec by far, and ``verify`` says so with the figures an independent simulation gives."""
    d = design.pid_from_spec(paper_arm, settling_time=2.0, overshoot=25.0)
    assert d.task == "a step of 0.5 rad on every joint from the neutral pose, at rest"
    assert d.task in str(d) and "verify" in str(d)
    check = d.verify(paper_arm, README_TARGET, README_START)
    t_s, overshoot = achieved(paper_arm, d, README_TARGET, README_START)
    assert (check.settling_time, check.overshoot) == pytest.approx((t_s, overshoot), abs=1e-9)
    assert t_s > 2.0 or overshoot > 25.0  # missed on this task ...
    assert not check.met and str(check).startswith("misses the spec (2 s, 25 %) on a step of")
    assert "from [-1.571, 0] rad" in check.task


def test_a_design_on_the_users_task_meets_the_spec_there(paper_arm) -> None:
    """Given the README's task (start= and step=), the design is verified on it."""
    d = design.ctc_from_spec(
        paper_arm, 1.0, 5.0, start=README_START, step=README_TARGET - README_START
    )
    assert d.task == "a step of [2.371, 0.4] rad from [-1.571, 0] rad, at rest"
    t_s, overshoot = achieved(paper_arm, d, README_TARGET, README_START)
    assert t_s <= 1.0 and overshoot <= 5.0
    assert d.verify(paper_arm, README_TARGET, README_START).met


def test_an_overshoot_above_the_allowed_is_not_met() -> None:
    """10.24 % for 10 % allowed misses the spec; a settling time past the spec's does too."""
    check = design.SpecCheck("a step", 1.0, 10.24, (1.0,), 2.0, 10.0)
    assert not check.met and str(check).startswith("misses")
    assert design.SpecCheck("a step", 2.0, 10.0, (1.0,), 2.0, 10.0).met
    assert not design.SpecCheck("a step", 2.001, 0.0, (1.0,), 2.0, 10.0).met


@pytest.mark.parametrize("kind", ["ctc", "smc", "pid"])
def test_a_spec_the_torque_limit_forbids_is_infeasible_not_an_assertion(paper_arm, kind) -> None:
    """0.2 s under a 10 N·m limit: one line with the best reached, for every rule."""
    with pytest.raises(design.InfeasibleSpecError) as info:
        design.gains_from_spec(paper_arm, kind, 0.2, 10.0, torque_limit=10.0)
    text = str(info.value)
    assert text.startswith("settling_time: 0.2 s is out of reach") and "closest found" in text
    assert "under the torque limit 10" in text and len(text.splitlines()) == 1
    assert ("search of kp, ki, kd" in text) == (kind == "pid")


def test_a_spec_too_fast_for_the_torque_limit_is_infeasible(paper_arm) -> None:
    with pytest.raises(design.InfeasibleSpecError) as info:
        design.ctc_from_spec(paper_arm, settling_time=0.2, overshoot=5.0, torque_limit=20.0)
    text = str(info.value)
    assert text.startswith("settling_time: 0.2 s") and "is out of reach" in text
    assert "torque limit" in text and "closest found" in text
    assert isinstance(info.value, pinarm.PinarmError) and len(text.splitlines()) == 1


def test_the_pid_search_finds_gains_the_pole_rule_cannot(paper_arm, monkeypatch) -> None:
    """With only the triple pole to try, the rule cannot settle without overshoot on this arm;
    the search over kp, ki, kd per joint finds gains that do, checked by a fresh simulation."""
    monkeypatch.setattr(design, "PID_RATIOS", (1.0,))
    d = design.pid_from_spec(paper_arm, settling_time=1.5, overshoot=0.0)
    assert d.method == "search" and set(d.gains) == {"kp", "ki", "kd"}
    t_s, overshoot = achieved(paper_arm, d)
    assert t_s <= 1.5 and overshoot == 0.0
    assert (t_s, overshoot) == pytest.approx((d.settling_time, d.overshoot), abs=1e-9)
    triple = pinarm.PID(**pid_pole_ratio(paper_arm, d.bandwidth, 1.0))
    r = pinarm.simulate(paper_arm, triple, pinarm.Step([0.5, 0.5]), 4.5)
    assert max(i.overshoot for i in metrics.step_info(r.t, r.q, 0.0, 0.5)) > 0.0


def test_a_spec_beyond_the_search_is_infeasible_and_names_what_it_misses(
    paper_arm, monkeypatch
) -> None:
    """With the triple pole alone and one generation of the search, 1.5 s without overshoot is
    out of reach: the error names both figures the best reached misses and what to change."""
    monkeypatch.setattr(design, "PID_RATIOS", (1.0,))
    monkeypatch.setattr(_spec_search, "GENERATIONS", 1)
    with pytest.raises(design.InfeasibleSpecError) as info:
        design.pid_from_spec(paper_arm, settling_time=1.5, overshoot=0.0)
    text = str(info.value)
    assert text.startswith(
        "settling_time: 1.5 s with overshoot <= 0 % is out of reach for the pid rule "
        "(ω, 1 pole ratio) and a search of kp, ki, kd on the arm 'two_link', on a step of 0.5 rad"
    )
    assert "closest found settles in" in text and len(text.splitlines()) == 1
    assert text.endswith(
        "ask for a slower settling time and more overshoot, or a model-based controller (smc, ctc)"
    )
    with pytest.raises(design.InfeasibleSpecError) as info:  # the rule alone, no search
        design.pid_from_spec(paper_arm, settling_time=1.5, overshoot=0.0, pid_search=False)
    assert "(ω, 1 pole ratio) on the arm" in str(info.value)


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"settling_time": 0.01}, "settling_time: must be"),
        ({"settling_time": 1.0, "overshoot": -1.0}, "overshoot: must be"),
        ({"settling_time": 1.0, "kind": "none"}, "no gains to design"),
        ({"settling_time": 1.0, "kind": "lqr"}, "controller: expected one of"),
        ({"settling_time": 1.0, "step": 0.0}, "step:"),
        ({"settling_time": 1.0, "pid_search": "yes"}, "pid_search: expected True or False"),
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


def test_the_gain_search_is_found_under_its_earlier_name() -> None:
    """``pinarm.sweep.search`` (the name scripts and the old README used) is the tuning module."""
    import importlib

    from pinarm.sweep.search import search_gains

    search = importlib.import_module("pinarm.tuning.search")
    assert search_gains is search.search_gains
    assert importlib.import_module("pinarm.sweep.search") is search
