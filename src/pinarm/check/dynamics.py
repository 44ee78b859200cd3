"""Dynamics identities at random states within the limits, for the arm as loaded (mimic included).

Each identity is one a correct rigid-body model satisfies to rounding (or to the finite
difference's error): M symmetric positive definite, Ṁ − 2C skew-symmetric, RNEA(ABA(τ)) = τ, CRBA's
M against RNEA's columns, g = ∂V/∂q, and the energy of a passive run kept by the integrator. A
failure here means the model Pinocchio built is unusable (a singular M, NaN) or that the arm's
terms disagree with one another, which no file defect alone explains: report it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pinarm.arm import Arm
from pinarm.check.result import Check, grade
from pinarm.controllers import ZeroTorque
from pinarm.errors import PinarmError
from pinarm.simulation import simulate

FD_STEP = 1e-6
"""The central finite difference's step [rad or m]."""
CONDITION = (1e8, 1e14)
"""cond(M): above the first the integration needs tiny steps, above the second M is singular to
double precision."""
ROUNDING = (1e-8, 1e-5)
"""Relative error of an identity that holds to rounding (warn, fail)."""
FINITE_DIFFERENCE = (1e-4, 1e-2)
"""Relative error of an identity checked by finite differences (warn, fail)."""
ENERGY = (1e-3, 5e-2)
"""Relative energy drift of a passive run (warn, fail): RK4 at 1 ms keeps a well-conditioned
arm's energy to about 1e-6 over the run."""
PASSIVE_DURATION = 0.5
"""[s]"""


@dataclass(frozen=True)
class State:
    """A sampled state: configuration (nq,), velocity (nv,) and torque (nv,)."""

    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray


def sample_states(arm: Arm, samples: int, seed: int) -> list[State]:
    """``samples`` states: configurations uniform within the limits, velocities in ±1 rad/s and
    torques of the size of gravity's; the neutral configuration first."""
    rng = np.random.default_rng(seed)
    states = []
    for k in range(samples):
        q = arm.neutral() if k == 0 else arm.random_configuration(rng)
        v = rng.uniform(-1.0, 1.0, arm.nv)
        scale = float(np.abs(arm.gravity(q)).max()) or 1.0
        states.append(State(q, v, rng.uniform(-scale, scale, arm.nv)))
    return states


def dynamics_checks(arm: Arm, states: list[State]) -> list[Check]:
    """Every identity at every state, one finding per identity (the worst state)."""
    worst: dict[str, tuple[float, int, int]] = {}
    # the gravity torque's size over all states: at a pose where g vanishes (a leg hanging
    # straight) the finite difference's rounding must not count as a relative error
    g_scale = max(float(np.abs(arm.gravity(s.q)).max()) for s in states) or 1.0

    def note(name: str, value: float, k: int, joint: int = -1) -> None:
        if name not in worst or not value <= worst[name][0]:
            worst[name] = (value, k, joint)

    for k, s in enumerate(states):
        M = arm.mass_matrix(s.q)
        scale = float(np.abs(M).max())
        note("symmetric", float(np.abs(M - M.T).max()) / scale, k)
        eig = np.linalg.eigvalsh(0.5 * (M + M.T))
        note("positive", -float(eig.min()) / scale, k)
        note("condition", float(eig.max() / eig.min()) if eig.min() > 0 else math.inf, k)
        note("skew", _skew(arm, s, M), k)
        h = arm.bias(s.q, s.v)
        a = arm.forward_dynamics(s.q, s.v, s.tau)
        back = arm.inverse_dynamics(s.q, s.v, a)
        size = float(np.abs(s.tau).max() + np.abs(h).max()) or 1.0
        err = np.abs(back - s.tau) / size
        note("rnea_aba", float(err.max()), k, int(err.argmax()))
        g = arm.gravity(s.q)
        zero = np.zeros(arm.nv)
        cols = np.array([arm.inverse_dynamics(s.q, zero, e) - g for e in np.eye(arm.nv)]).T
        err = np.abs(cols - M).max(axis=0) / scale
        note("crba_rnea", float(err.max()), k, int(err.argmax()))
        err = _gravity_gradient(arm, s.q, g, g_scale)
        note("gravity", float(err.max()), k, int(err.argmax()))
    out = [
        _finding(
            arm,
            "dynamics.mass_symmetric",
            worst["symmetric"],
            ROUNDING,
            states,
            "M(q) is not symmetric",
            "max |M − Mᵀ| / max |M|",
        ),
        _positive(arm, worst["positive"], states),
        _finding(
            arm,
            "dynamics.condition",
            worst["condition"],
            CONDITION,
            states,
            "M(q) is ill-conditioned: a link with a tiny mass or inertia beside heavy ones "
            "(check the smallest links' inertias)",
            "the largest cond(M)",
        ),
        _finding(
            arm,
            "dynamics.skew",
            worst["skew"],
            FINITE_DIFFERENCE,
            states,
            "Ṁ − 2C is not skew-symmetric: the Coriolis matrix disagrees with M",
            "max |(Ṁ − 2C) + (Ṁ − 2C)ᵀ| / (|M| |v|)",
        ),
        _finding(
            arm,
            "dynamics.rnea_aba",
            worst["rnea_aba"],
            ROUNDING,
            states,
            "RNEA(ABA(τ)) ≠ τ: forward and inverse dynamics disagree",
            "max |RNEA(q, v, ABA(q, v, τ)) − τ| / (|τ| + |h|)",
        ),
        _finding(
            arm,
            "dynamics.crba_rnea",
            worst["crba_rnea"],
            ROUNDING,
            states,
            "CRBA's M(q) differs from RNEA's columns",
            "max |M e_j − (RNEA(q, 0, e_j) − g)| / |M|",
        ),
        _finding(
            arm,
            "dynamics.gravity",
            worst["gravity"],
            FINITE_DIFFERENCE,
            states,
            "g(q) differs from ∂V/∂q: the gravity torque and the potential energy disagree",
            "max |g − ∂V/∂q| / max |g| over the states, by central differences",
        ),
    ]
    out.append(_energy(arm, states[min(1, len(states) - 1)]))
    return out


def _finding(
    arm: Arm,
    name: str,
    worst: tuple[float, int, int],
    limits: tuple[float, float],
    states: list[State],
    problem: str,
    what: str,
) -> Check:
    value, k, joint = worst
    status = grade(value, *limits)
    element = arm.joint_names[joint] if joint >= 0 and status != "pass" else None
    at = f" at q = {np.round(arm.angles(states[k].q), 3).tolist()}" if status != "pass" else ""
    message = f"{what} = {value:.3g}{at}"
    if status != "pass":
        message = f"{problem}: {message}"
    return Check(
        name, element, status, value, limits[1] if status == "fail" else limits[0], message
    )


def _positive(arm: Arm, worst: tuple[float, int, int], states: list[State]) -> Check:
    value, k, _ = worst
    if value < 0:
        return Check(
            "dynamics.mass_positive",
            None,
            "pass",
            -value,
            0.0,
            "M(q) positive definite at every state",
        )
    return Check(
        "dynamics.mass_positive",
        None,
        "fail",
        -value,
        0.0,
        f"M(q) is not positive definite at q = {np.round(arm.angles(states[k].q), 3).tolist()} "
        "(smallest eigenvalue ≤ 0): a moving link with no mass or a negative inertia",
    )


def _step(arm: Arm, q: np.ndarray, dx: np.ndarray) -> np.ndarray:
    return arm.configuration(arm.angles(q) + dx)


def _skew(arm: Arm, s: State, M: np.ndarray) -> float:
    eps = FD_STEP
    dM = arm.mass_matrix(_step(arm, s.q, eps * s.v)) - arm.mass_matrix(_step(arm, s.q, -eps * s.v))
    dM /= 2 * eps
    N = dM - 2 * arm.coriolis_matrix(s.q, s.v)
    return float(np.abs(N + N.T).max()) / (
        float(np.abs(M).max()) * max(float(np.abs(s.v).max()), 1e-12)
    )


def _gravity_gradient(arm: Arm, q: np.ndarray, g: np.ndarray, scale: float) -> np.ndarray:
    grad = np.empty(arm.nv)
    for i, e in enumerate(np.eye(arm.nv)):
        up = arm.potential_energy(_step(arm, q, FD_STEP * e))
        down = arm.potential_energy(_step(arm, q, -FD_STEP * e))
        grad[i] = (up - down) / (2 * FD_STEP)
    return np.abs(grad - g) / scale


def _energy(arm: Arm, s: State) -> Check:
    name = "dynamics.energy"
    try:
        run = simulate(arm, ZeroTorque(), None, PASSIVE_DURATION, q0=s.q, v0=s.v)
    except PinarmError as err:
        return Check(name, None, "fail", None, None, f"the passive run failed: {err}")
    energy = np.array(
        [
            arm.kinetic_energy(q, v) + arm.potential_energy(q)
            for q, v in zip(run.q, run.v, strict=True)
        ]
    )
    kinetic = max(arm.kinetic_energy(q, v) for q, v in zip(run.q[::10], run.v[::10], strict=True))
    scale = max(kinetic, float(np.ptp(energy)), 1e-12)
    drift = float(np.abs(energy - energy[0]).max()) / scale
    status = grade(drift, *ENERGY)
    message = (
        f"energy drift of a {PASSIVE_DURATION:g} s passive run (RK4, 1 ms) = {drift:.3g} of its "
        "kinetic energy"
    )
    if status != "pass":
        message += ": the arm is stiff (a tiny inertia beside heavy links) or its terms disagree"
    return Check(name, None, status, drift, ENERGY[1] if status == "fail" else ENERGY[0], message)
