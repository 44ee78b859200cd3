"""Integral SMC against closed forms on a double integrator, and the two new kinds in the factory.

The plant is the 2 kg mass of :mod:`tests.test_super_twisting` (no gravity) and the model is the
plant, so ṡ = −K φ(s) + δ exactly, with δ = (disturbance force) / mass.
"""

from __future__ import annotations

import numpy as np
import pytest
from tests.test_super_twisting import MASS, mass  # noqa: F401 (the fixture)

import pinarm
from pinarm.controllers.factory import KINDS, LABELS, default_gains, label, make_controller
from pinarm.style import CONTROLLER_STYLES

FORCE = 3.0
"""The constant disturbance [N]: δ = FORCE / MASS = 1.5 m/s²."""


def constant_force(t: float) -> np.ndarray:
    return np.array([FORCE])


def test_the_integral_removes_the_offset_the_boundary_layer_leaves(mass) -> None:  # noqa: F811
    """Under a constant δ the sat-SMC settles at e = Φ δ / (K Λ) (closed form); the integral SMC
    settles at e = 0, with s = Φ δ / K and σ = Φ δ / (K K_i)."""
    lam, ki, k, phi = 4.0, 4.0, 3.0, 0.3
    delta = FORCE / MASS
    step = pinarm.Step([0.5], initial=[0.0])
    smc = pinarm.simulate(
        mass, pinarm.SlidingMode(mass, lam, k, phi), step, 8.0, disturbance=constant_force
    )
    assert smc.e[-1, 0] == pytest.approx(phi * delta / (k * lam), rel=1e-6)
    ismc = pinarm.IntegralSMC(mass, lam, ki, k, phi)
    r = pinarm.simulate(mass, ismc, step, 8.0, disturbance=constant_force)
    assert abs(r.e[-1, 0]) < 1e-4 * smc.e[-1, 0]
    assert r.s[-1, 0] == pytest.approx(phi * delta / k, rel=1e-6)
    assert ismc.integral[0, 0] == pytest.approx(phi * delta / (k * ki), rel=1e-4)


def test_starting_on_the_surface_leaves_the_linear_error_dynamics(mass) -> None:  # noqa: F811
    """With σ_0 = −(ė_0 + Λ e_0)/K_i, s = 0 from the start (up to the sampling) and e(t) is the
    critically damped e_0 (1 + ωt) e^{−ωt} of ë + 2ω ė + ω² e = 0, whatever K (a large step,
    no reaching phase); both gaps are first order in the control period."""
    w, e0 = 3.0, -2.0
    gaps = []
    for dt in (1e-3, 5e-4):
        ismc = pinarm.IntegralSMC(mass, lam=2 * w, ki=w * w, k=50.0, phi=0.5)
        r = pinarm.simulate(mass, ismc, pinarm.Step([-e0], initial=[0.0]), 3.0, dt=dt)
        closed = e0 * (1 + w * r.t) * np.exp(-w * r.t)
        gaps.append((np.abs(r.s).max(), np.abs(r.e[:, 0] - closed).max()))
    (s1, e1), (s2, e2) = gaps
    assert s1 < 1e-3 and e1 < 1e-4 * abs(e0)
    assert s1 / s2 == pytest.approx(2.0, rel=0.1) and e1 / e2 == pytest.approx(2.0, rel=0.1)


def test_without_the_start_on_the_surface_s_starts_at_the_plain_sliding_variable(mass):  # noqa: F811
    ismc = pinarm.IntegralSMC(mass, lam=4.0, ki=4.0, k=3.0, phi=0.3, start_on_surface=False)
    ref = pinarm.RefSample(np.array([0.5]), np.zeros(1), np.zeros(1))
    ismc(0.0, np.zeros(1), np.array([0.1]), ref)
    assert ismc.s[0].tolist() == pytest.approx([0.1 - 4.0 * 0.5])
    ismc(0.5, np.zeros(1), np.array([0.1]), ref)  # trapezoid: σ += (e_{k−1} + e_k) Δt / 2
    ismc(1.0, np.full(1, 0.5), np.array([0.1]), ref)
    assert ismc.integral[0].tolist() == pytest.approx([-0.5 * 0.5 - 0.25 * 0.5])
    ismc.reset()
    assert ismc.s is None and ismc.integral.tolist() == [[0.0]]


@pytest.mark.parametrize("bad", [{"ki": 0.0}, {"lam": -1.0}, {"phi": 0.0}, {"switching": "x"}])
def test_bad_gains_are_one_clear_error(mass, bad) -> None:  # noqa: F811
    gains = {"lam": 4.0, "ki": 4.0, "k": 3.0, "phi": 0.3, **bad}
    with pytest.raises(pinarm.PinarmError, match=next(iter(bad))):
        pinarm.IntegralSMC(mass, **gains)


@pytest.mark.parametrize("kind", ["super-twisting", "integral-smc"])
@pytest.mark.parametrize("rule", ["design", "bandwidth"])
def test_the_factory_builds_the_new_kinds_from_their_rules(paper_arm, kind, rule) -> None:
    """Each kind is named, styled and built from its rule, and the rule follows the module's
    formulas from the same rule's SMC gains."""
    assert kind in KINDS and kind in LABELS and kind in CONTROLLER_STYLES
    w = 4.0
    smc = default_gains(
        paper_arm, "smc", w, rule=rule, largest_step=[0.5, 0.5], control_period=1e-3
    )
    gains = default_gains(
        paper_arm, kind, w, rule=rule, largest_step=[0.5, 0.5], control_period=1e-3
    )
    if kind == "super-twisting":
        lip = w * np.array(smc["k"])
        assert gains["lam"] == smc["lam"]
        assert gains["k1"] == pytest.approx(1.5 * np.sqrt(lip), rel=1e-5)
        assert gains["k2"] == pytest.approx(1.1 * lip, rel=1e-5)
    else:
        assert gains == {"lam": [2 * w] * 2, "ki": [w * w] * 2, "k": smc["k"], "phi": smc["phi"]}
    controller = make_controller(kind, paper_arm, **gains)
    assert controller.name.startswith(LABELS[kind])
    assert label(kind) == LABELS[kind]
    step = pinarm.Step([0.5, -0.5], initial=[0.0, 0.0])
    r = pinarm.simulate(paper_arm.with_payload(0.25), controller, step, 4.0)
    assert r.success and np.abs(r.e[-1]).max() < 1e-3


def test_anti_windup_holds_the_integral_while_the_torque_limit_clamps(paper_arm) -> None:
    """A 1 rad step under a tight limit: without anti-windup the integral winds up and the arm
    overshoots by half the step or more; with it, the arm settles and overshoots far less."""
    step = pinarm.Step([1.0, -1.0], initial=[0.0, 0.0])
    runs = {}
    for anti_windup in (True, False):
        ismc = pinarm.IntegralSMC(paper_arm, 10.0, 25.0, 20.0, 0.2, anti_windup=anti_windup)
        r = pinarm.simulate(paper_arm, ismc, step, 6.0, torque_limit=[15.0, 4.0])
        runs[anti_windup] = pinarm.metrics.step_info(r.t, r.q, [0.0, 0.0], [1.0, -1.0]), r
    (held, r_held), (wound, _) = runs[True], runs[False]
    assert np.abs(r_held.e[-1]).max() < 1e-4
    assert max(i.overshoot for i in wound) > 45.0
    assert max(i.overshoot for i in held) < 0.5 * max(i.overshoot for i in wound)
    assert np.abs(r_held.tau).max(axis=0) == pytest.approx([15.0, 4.0])  # it did clamp
