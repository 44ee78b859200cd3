"""pinarm.identify: the regressor, the base parameters, the estimates and the identified model,
checked against independent truths — Pinocchio's RNEA, the paper's closed-form parameter
combinations, a perturbed true plant simulated by ``pinarm.simulate`` with friction and sensor
noise, and the URDF reloaded from disk."""

from __future__ import annotations

import numpy as np
import pytest

import pinarm
from pinarm.identify.base import base_map, random_states
from pinarm.identify.consistent import pseudo_inertia
from pinarm.identify.regressor import Regressor
from pinarm.references import FourierSeries

VISCOUS, COULOMB = 0.15, 0.25
"""The true plant's friction (every joint) [N·m·s/rad, N·m]."""


def true_torque(truth: pinarm.Arm, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """The true plant's joint torque at each row: RNEA plus the plant's friction law."""
    law = pinarm.Friction(viscous=VISCOUS, coulomb=COULOMB)
    rnea = np.array([truth.inverse_dynamics(*row) for row in zip(q, v, a, strict=True)])
    return rnea + VISCOUS * v + COULOMB * np.tanh(v / law.v_s)


def excitation_run(arm: pinarm.Arm, truth: pinarm.Arm, duration: float, noise: float, seed: int):
    """A CTC (with the wrong model ``arm``) tracking a random 4-harmonic Fourier series on the
    true plant with friction, the controller reading noisy positions."""
    rng = np.random.default_rng(seed)
    nv = arm.nv
    ref = FourierSeries(
        np.zeros(nv), rng.normal(0, 0.3, (nv, 4)), rng.normal(0, 0.3, (nv, 4)), 10.0
    )
    ctc = pinarm.ComputedTorquePD(arm, kp=100.0, kd=20.0)
    sensor = pinarm.Sensor(noise=noise, seed=seed) if noise else None
    friction = pinarm.Friction(viscous=VISCOUS, coulomb=COULOMB)
    return pinarm.simulate(truth, ctc, ref, duration, friction=friction, sensor=sensor)


def true_base(ident: pinarm.identify.Identification, truth: pinarm.Arm) -> np.ndarray:
    """The truth's base parameters: its own model parameters through the structural map K."""
    est = ident._estimate
    reg = est.regressor
    theta = Regressor(truth, reg.friction, reg.armature).prior()
    theta[reg.n_inertial :] = np.repeat([VISCOUS, COULOMB], truth.nv)
    return est.basis.K @ theta


@pytest.fixture(scope="module")
def paper_truth(paper_arm):
    """The paper's arm with masses off by +30 % and −20 % and a 0.3 kg payload."""
    return paper_arm.with_scaled_masses([1.3, 0.8]).with_payload(0.3)


@pytest.fixture(scope="module")
def noisy_paper(paper_arm, paper_truth):
    """40 s of excitation at 1 kHz, position noise σ = 1e-4 rad."""
    return excitation_run(paper_arm, paper_truth, 40.0, 1e-4, seed=3)


def test_regressor_times_urdf_parameters_is_rnea_plus_friction(ur5):
    """Y(q, q̇, q̈) θ_URDF equals RNEA plus each joint's f_v q̇ + f_c tanh(q̇/v_s) + o + J_a q̈."""
    reg = Regressor(ur5, ("viscous", "coulomb", "offset"), True)
    q, v, a = random_states(reg, np.random.default_rng(0), 7)
    theta = reg.prior()
    nb, nv = reg.n_inertial, ur5.nv
    fv, fc, off, arm_ = (np.arange(1, 7) * k for k in (0.1, 0.2, 0.3, 0.01))
    theta[nb:] = np.concatenate([fv, fc, off, arm_])
    tau = (reg.matrix(q, v, a) @ theta).reshape(-1, nv)
    expected = np.array([ur5.inverse_dynamics(*r) for r in zip(q, v, a, strict=True)])
    expected += fv * v + fc * np.tanh(v / pinarm.Friction().v_s) + off + arm_ * a
    np.testing.assert_allclose(tau, expected, rtol=1e-12, atol=1e-10)


def test_base_parameters_of_the_paper_arm_are_the_closed_form_combinations(paper_arm):
    """The planar arm's base parameters regroup link 2's mass into link 1 (l1 = 1 m), and their
    values at the URDF's parameters are the closed-form ones: m1 l1 + m2 l1 = 1 kg·m,
    I1 + m1 l1² + m2 l1² = 1 kg·m², m2 l2 = 0.4 kg·m, m2 l2² = 0.32 kg·m²."""
    reg = Regressor(paper_arm, (), False)
    basis = base_map(reg)
    values = dict(zip(basis.names, basis.K @ reg.prior(), strict=True))
    assert set(values) == {"link1.mx + link2.m", "link1.mz", "link1.Iyy + link2.m", "link2.mx",
                           "link2.mz", "link2.Iyy"}  # fmt: skip
    expected = {"link1.mx + link2.m": 1.0, "link1.Iyy + link2.m": 1.0, "link2.mx": 0.4,
                "link2.Iyy": 0.32, "link1.mz": 0.0, "link2.mz": 0.0}  # fmt: skip
    for name, value in expected.items():
        assert values[name] == pytest.approx(value, abs=1e-12), name


def test_base_map_reproduces_every_torque(ur5):
    """Y θ = Y_b (K θ) for arbitrary parameters θ at states the map was not built from."""
    reg = Regressor(ur5, ("viscous", "coulomb"), False)
    basis = base_map(reg, seed=0)
    W = reg.matrix(*random_states(reg, np.random.default_rng(11), 25))
    theta = np.random.default_rng(12).normal(size=len(reg.names))
    np.testing.assert_allclose(W[:, basis.independent] @ (basis.K @ theta), W @ theta, atol=1e-9)
    assert basis.rank == 48  # 36 inertial base parameters of a 6R arm like UR5, 12 friction


def test_exact_data_recover_the_truth(paper_arm, paper_truth):
    """Without noise the base parameters (friction included) are the truth's to 1e-7."""
    run = excitation_run(paper_arm, paper_truth, 10.0, 0.0, seed=1)
    ident = pinarm.identify(paper_arm, run, consistent=False)
    np.testing.assert_allclose(
        ident.base_parameters["value"], true_base(ident, paper_truth), rtol=1e-7, atol=1e-9
    )
    assert ident.relative_rms.max() < 1e-9


def test_noisy_paper_arm_meets_the_targets(paper_arm, paper_truth, noisy_paper):
    """With position noise: torques at random states within 2 % relative RMS of the true
    plant, every well-excited base parameter within 3 σ of the truth, the residual near the
    torque noise the sensor noise injects (relative residual < 2 %)."""
    ident = pinarm.identify(paper_arm, noisy_paper, consistent=False)
    reg = ident._estimate.regressor
    q, v, a = random_states(reg, np.random.default_rng(5), 300)
    truth = true_torque(paper_truth, q, v, a)
    predicted = ident.predict(q, v, a)
    rel = np.sqrt(np.mean((predicted - truth) ** 2)) / np.sqrt(np.mean(truth**2))
    assert rel < 0.02
    base = ident.base_parameters
    z = (base["value"] - true_base(ident, paper_truth)) / base["sigma"]
    well = base["relative_sigma"] < 10.0
    assert well.sum() >= 8
    assert np.abs(z[well]).max() < 3.0, base.assign(z=z)
    assert ident.relative_rms.max() < 0.02


def test_consistent_mode_is_physical_and_reloads_from_its_urdf(
    paper_arm, paper_truth, noisy_paper, tmp_path
):
    """Consistent mode: every body's pseudo-inertia is PSD, the torques still within 2 %, and
    the written URDF reloads with the same M, g and τ as ``.arm`` (1e-9) and its friction."""
    ident = pinarm.identify(paper_arm, noisy_paper, consistent=True)
    theta = ident.theta
    for b in range(paper_arm.model.njoints - 1):
        assert np.linalg.eigvalsh(pseudo_inertia(theta[10 * b : 10 * b + 10]))[0] >= 0.0
    assert (ident.parameters["min_eig_J"] >= 0).all()
    reg = ident._estimate.regressor
    q, v, a = random_states(reg, np.random.default_rng(6), 200)
    truth = true_torque(paper_truth, q, v, a)
    rel = np.sqrt(np.mean((ident.predict(q, v, a) - truth) ** 2) / np.mean(truth**2))
    assert rel < 0.02
    path = ident.to_urdf(tmp_path / "identified.urdf")
    back = pinarm.load_arm(path, gravity=paper_arm.gravity_magnitude)
    rng = np.random.default_rng(7)
    for _ in range(10):
        qi, vi, ai = back.random_configuration(rng), rng.normal(size=2), rng.normal(size=2)
        np.testing.assert_allclose(back.mass_matrix(qi), ident.arm.mass_matrix(qi), atol=1e-9)
        np.testing.assert_allclose(back.gravity(qi), ident.arm.gravity(qi), atol=1e-9)
        np.testing.assert_allclose(
            back.inverse_dynamics(qi, vi, ai), ident.arm.inverse_dynamics(qi, vi, ai), atol=1e-9
        )
    np.testing.assert_allclose(back.damping, ident.arm.damping, rtol=1e-15)
    np.testing.assert_allclose(back.friction, ident.arm.friction, rtol=1e-15)


def test_identified_arm_is_a_plant_with_the_identified_friction(paper_arm, noisy_paper):
    """``.arm`` with ``friction="urdf"`` is a plant whose torque balance is ``predict``'s:
    ABA's acceleration fed back into ``predict`` returns the applied torque."""
    ident = pinarm.identify(paper_arm, noisy_paper)
    q, v = np.array([0.3, -0.4]), np.array([0.5, -0.2])
    tau = np.array([4.0, 1.0])
    run = pinarm.simulate(ident.arm, lambda t, q_, v_, r: tau, None, 2e-3, dt=1e-3,
                          q0=q, v0=v, friction="urdf")  # fmt: skip
    np.testing.assert_allclose(ident.predict(run.q[0], run.v[0], run.a[0]), tau, atol=1e-3)


def test_validation_run_residual_is_the_model_error(paper_arm, paper_truth, noisy_paper):
    """On a second, noise-free run of the true plant (another trajectory), the identified
    model's torque residual is below 1 % of the applied torque: what remains of the noise of
    the identification run is in the parameters, and it is small."""
    ident = pinarm.identify(paper_arm, noisy_paper)
    check = excitation_run(paper_arm, paper_truth, 5.0, 0.0, seed=9)
    residual = check.tau - ident.predict(check.q, check.v, check.a)
    assert np.sqrt(np.mean(residual**2)) < 0.01 * np.sqrt(np.mean(check.tau**2))


def test_ur5_prediction_within_two_percent(ur5):
    """UR5 with masses off by up to ±30 % and a 1 kg payload, 20 s of noisy excitation:
    torques at random states within 2 % relative RMS of the true plant."""
    scales = np.random.default_rng(2).uniform(0.7, 1.3, 6)
    truth = ur5.with_scaled_masses(scales).with_payload(1.0)
    run = excitation_run(ur5, truth, 20.0, 1e-4, seed=4)
    ident = pinarm.identify(ur5, run)
    reg = ident._estimate.regressor
    q, v, a = random_states(reg, np.random.default_rng(8), 200)
    truth_tau = true_torque(truth, q, v, a)
    rel = np.sqrt(np.mean((ident.predict(q, v, a) - truth_tau) ** 2) / np.mean(truth_tau**2))
    assert rel < 0.02
    assert (ident.parameters["min_eig_J"] >= 0).all()


def test_predict_is_the_arm_plus_friction(paper_arm, noisy_paper):
    """``predict`` = ``.arm``'s RNEA + its damping q̇ + friction tanh(q̇ / v_s)."""
    ident = pinarm.identify(paper_arm, noisy_paper)
    rng = np.random.default_rng(9)
    q, v, a = rng.normal(size=(3, 5, 2))
    arm = ident.arm
    expected = np.array([arm.inverse_dynamics(*r) for r in zip(q, v, a, strict=True)])
    expected += arm.damping * v + arm.friction * np.tanh(v / pinarm.Friction().v_s)
    np.testing.assert_allclose(ident.predict(q, v, a), expected, atol=1e-10)
    np.testing.assert_allclose(ident.predict(q[0], v[0], a[0]), expected[0], atol=1e-10)


def test_table_data_give_the_same_estimate_as_the_result(paper_arm, noisy_paper, tmp_path):
    """A run written by ``pinarm simulate --csv``'s writer and read back (CSV, Parquet, and
    a DataFrame) identifies the same base parameters as the positions it holds."""
    pd = pytest.importorskip("pandas")
    from pinarm.cli.export import write_csv, write_parquet

    csv = write_csv(noisy_paper, paper_arm, tmp_path / "run.csv")
    a = pinarm.identify(paper_arm, csv, consistent=False)
    b = pinarm.identify(paper_arm, pd.read_csv(csv), consistent=False)
    np.testing.assert_allclose(a.base_parameters["value"], b.base_parameters["value"])
    pytest.importorskip("pyarrow")
    pq = write_parquet(noisy_paper, paper_arm, tmp_path / "run.parquet")
    c = pinarm.identify(paper_arm, pq, consistent=False)
    np.testing.assert_allclose(c.base_parameters["value"], a.base_parameters["value"], atol=1e-8)


def test_report_has_the_figures_and_tables(paper_arm, noisy_paper, tmp_path):
    """``report(dir)`` writes one HTML page with two embedded figures and the parameter tables."""
    ident = pinarm.identify(paper_arm, noisy_paper)
    page = ident.report(tmp_path / "rep").read_text(encoding="utf-8")
    assert page.count("data:image/png;base64,") == 2
    assert "link1.mx + link2.m" in page and "Friction" in page


def test_a_continuous_joint_is_identified_from_its_unwrapped_angle(tmp_path):
    """With joint 1 continuous (nq = 3, nv = 2) and swinging past ±π, exact data recover the
    truth's base parameters, and the written URDF keeps the joint continuous."""

    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "urdf" / "two_link.urdf").read_text()
    text = text.replace(
        '<joint name="joint1" type="revolute">', '<joint name="joint1" type="continuous">'
    )
    path = tmp_path / "continuous.urdf"
    path.write_text(text)
    arm = pinarm.load_arm(path)
    truth = arm.with_scaled_masses([1.2, 0.9])
    ctc = pinarm.ComputedTorquePD(arm, kp=100.0, kd=20.0)
    run = pinarm.simulate(truth, ctc, pinarm.Sinusoid([3.5, 0.8], [0.3, 0.5]), 6.0, dt=2e-3)
    assert np.ptp(run.q[:, 0]) > 2 * np.pi  # past ±π
    ident = pinarm.identify(arm, run, friction="none", consistent=False)
    reg = Regressor(truth, (), False)
    expected = ident._estimate.basis.K @ reg.prior()
    np.testing.assert_allclose(ident.base_parameters["value"], expected, rtol=1e-6, atol=1e-6)
    # consistent=False may leave a link non-physical (the least change from the URDF's point
    # masses): the file then loads with strict=False only
    with pytest.warns(pinarm.PhysicsWarning):
        back = pinarm.load_arm(ident.to_urdf(tmp_path / "out.urdf"), strict=False)
    assert back.nq == 3
