"""The verdict: settled or not, saturation, and the sampled switching law's stability bound,
checked against polynomial roots and against the simulated sliding variable."""

from __future__ import annotations

import json

import numpy as np
import pytest

import pinarm
from pinarm.cli import main
from pinarm.metrics.verdict import sampled_radius, switching_bound, verdict


@pytest.mark.parametrize("d", [0, 1, 2, 3, 5])
def test_the_bound_is_where_a_root_of_z_d1_minus_z_d_plus_g_leaves_the_unit_circle(d) -> None:
    bound = switching_bound(d)

    def radius(g: float) -> float:
        poly = np.zeros(d + 2)
        poly[0] = 1.0
        poly[1] -= 1.0
        poly[-1] += g
        return float(np.abs(np.roots(poly)).max())

    assert radius(bound * (1 - 1e-6)) < 1.0 < radius(bound * (1 + 1e-6))
    assert switching_bound(0) == pytest.approx(2.0) and switching_bound(1) == pytest.approx(1.0)


@pytest.mark.parametrize("d", [0, 1, 2])
def test_the_full_sampled_loop_tends_to_the_bound_when_lam_t_is_small(d) -> None:
    T, bound = 1e-3, switching_bound(d)
    for g, unstable in ((bound * 0.97, False), (bound * 1.03, True)):
        assert (sampled_radius(1e-3, g / T, T, d) >= 1.0) is unstable


def _smc_run(paper_arm, g: float, d: int) -> tuple[pinarm.SimulationResult, float]:
    T, lam, k = 0.01, 2.0, 20.0
    phi = k * T / g
    smc = pinarm.SlidingMode(paper_arm, lam=lam, k=k, phi=phi, switching="sat")
    run = pinarm.simulate(
        paper_arm,
        smc,
        pinarm.Step([0.3, -0.2]),
        4.0,
        control_dt=T,
        q0=[0.25, -0.15],
        sensor=pinarm.Sensor(delay=d) if d else None,
    )
    return run, phi


@pytest.mark.parametrize(
    "g, d, unstable", [(0.5, 0, False), (2.4, 0, True), (0.8, 1, False), (1.2, 1, True)]
)
def test_the_verdict_flags_exactly_the_sampled_loops_that_do_not_converge(
    paper_arm, g, d, unstable
) -> None:
    """The exact-model SMC with K·T/Φ = g and a delay of d periods: s dies out below the bound
    and keeps switching above it (a delay of one period halves the bound, 2 → 1)."""
    run, phi = _smc_run(paper_arm, g, d)
    v = verdict(run)
    assert v.switching_gain == pytest.approx(g)
    assert v.switching_bound == pytest.approx(switching_bound(d))
    late = np.abs(run.s[run.t > 3.0]).max()
    if unstable:
        assert v.radius >= 1.0 and not v.ok
        assert "likely UNSTABLE" in str(v)
        assert late > 0.2 * phi
    else:
        assert v.radius < 1.0
        assert late < 1e-3 * phi
        assert "UNSTABLE" not in str(v)


def test_a_settled_run_says_so(paper_arm) -> None:
    smc = pinarm.SlidingMode(paper_arm, lam=5.0, k=20.0, phi=0.2)
    run = pinarm.simulate(paper_arm, smc, pinarm.Step([0.8, 0.4], initial=[-1.5708, 0.0]), 3.0)
    v = verdict(run)
    assert v.ok and v.settled and v.saturated == 0.0 and v.limit_hits == 0
    late = np.abs(run.e).max(axis=1)
    assert (late[run.t >= v.settle_time] <= 0.01).all()
    assert late[round(v.settle_time / 1e-3) - 1] > 0.01
    assert v.headline.startswith("settled within 0.01 rad at t = ")


def test_ur5_under_a_5_nm_limit_is_not_ok(tmp_path, capsys) -> None:
    """The example of the issue: the arm collapses; the summary says so instead of "ok"."""
    out = tmp_path / "ur5"
    args = ["simulate", "--arm", "ur5", "--controller", "smc", "--torque-limit", "5"]
    assert main([*args, "--duration", "2", "--out", str(out)]) == 0
    head = capsys.readouterr().out.splitlines()[0]
    assert head.startswith("SMC (sat): NOT SETTLED: max |e| = ")
    assert " ok " not in head
    with open(out / "metrics.json", encoding="utf-8") as fh:
        v = json.load(fh)["verdict"]
    assert v["settled"] is False and v["ok"] is False
    assert v["final_error"] > 1.0 and v["saturated"] > 0.5
    assert any(line.startswith("torque saturated") for line in v["lines"])


def test_a_failed_run_is_its_message(paper_arm) -> None:
    run = pinarm.simulate(paper_arm, lambda t, q, v, ref: np.full(2, 1e12), None, 1.0)
    v = verdict(run)
    assert not v.completed and not v.ok and v.headline.startswith("FAILED: the state blew up")
