"""Adaptive-gain SMC on the double integrator of :mod:`tests.test_super_twisting`: the gain settles
where the closed form says, K = |δ| Φ / ε, without knowing δ."""

from __future__ import annotations

import numpy as np
import pytest
from tests.test_super_twisting import MASS, mass  # noqa: F401 (the fixture)

import pinarm


def test_the_gain_adapts_to_the_disturbance_it_meets(mass) -> None:  # noqa: F811
    """Under a constant δ the gain starts far too small and settles at δ Φ / ε, with |s| = ε."""
    force, lam, gamma, eps, phi = 3.0, 4.0, 50.0, 0.05, 0.3
    delta = force / MASS
    asmc = pinarm.AdaptiveSMC(mass, lam, gamma, eps, phi, k0=0.1)
    r = pinarm.simulate(
        mass, asmc, pinarm.Step([0.5], initial=[0.0]), 10.0, disturbance=lambda t: np.array([force])
    )
    assert asmc.k[0, 0] == pytest.approx(delta * phi / eps, rel=1e-3)
    assert r.s[-1, 0] == pytest.approx(eps, rel=1e-3)
    assert r.e[-1, 0] == pytest.approx(eps / lam, rel=1e-3)


def test_k_advances_with_the_held_s_and_reset_restores_k0(paper_arm) -> None:
    """K_k = max(K_{k−1} + γ |s_{k−1}| sign(|s_{k−1}| − ε) Δt, K_min)."""
    asmc = pinarm.AdaptiveSMC(
        paper_arm, lam=5.0, gamma=2.0, eps=[0.1, 5.0], phi=0.2, k0=1.0, k_min=0.5
    )
    ref = pinarm.RefSample(np.array([0.5, -0.2]), np.zeros(2), np.zeros(2))
    asmc(0.0, np.zeros(2), np.zeros(2), ref)  # s = Λ e = (−2.5, 1.0)
    assert asmc.k.tolist() == [[1.0, 1.0]]  # one row: (rows, nv)
    asmc(0.5, np.zeros(2), np.zeros(2), ref)
    assert asmc.k[0] == pytest.approx([1.0 + 2.0 * 2.5 * 0.5, 0.5])  # joint 2: floored at K_min
    asmc.reset()
    assert asmc.k.tolist() == [[1.0, 1.0]] and asmc.s is None


@pytest.mark.parametrize("bad", [{"gamma": 0.0}, {"eps": -1.0}, {"k_min": -1.0}])
def test_bad_gains_are_one_clear_error(paper_arm, bad) -> None:
    gains = {"lam": 5.0, "gamma": 2.0, "eps": 0.1, "phi": 0.2, **bad}
    with pytest.raises(pinarm.PinarmError, match=next(iter(bad))):
        pinarm.AdaptiveSMC(paper_arm, **gains)
