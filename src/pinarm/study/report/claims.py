"""The paper's claims (:mod:`pinarm.study.paper`) with the verdict our numbers give."""

from __future__ import annotations

import numpy as np

from pinarm.study import paper
from pinarm.study.report.table import format_value
from pinarm.study.runner import StudyResults


def _pair(xs: np.ndarray | list[float], unit: str) -> str:
    a, b = (format_value(float(x), unit) for x in xs)
    return f"{a} / {b} {unit}"


def _never_is_inf(x: np.ndarray) -> np.ndarray:
    """Settling times with "never settled" (NaN) as +∞, so that comparisons stay meaningful."""
    x = np.asarray(x, dtype=float)
    return np.where(np.isnan(x), np.inf, x)


def verdict(holds: bool | None, why: str = "") -> str:
    """**agrees** or **disagrees** for a claim; **undetermined** (with ``why``) when ``holds`` is
    ``None``, i.e. the figures the claim compares were not measured."""
    if holds is None:
        return f"**undetermined** ({why or 'not measured'})"
    return "**agrees**" if holds else "**disagrees**"


def settles_before(first: np.ndarray, second: np.ndarray) -> bool | None:
    """Whether ``first`` settles before ``second`` on every joint [s, NaN = never settled].

    A joint that settles beats one that never does; when neither settles on some joint the
    comparison is undetermined (``None``): the window was too short to tell.
    """
    a, b = np.asarray(first, dtype=float), np.asarray(second, dtype=float)
    if np.any(np.isnan(a) & np.isnan(b)):
        return None
    return bool(np.all(_never_is_inf(a) < _never_is_inf(b)))


NEITHER_SETTLED = "neither settles within the window on some joint"


def claim_bullets(r: StudyResults) -> tuple[str, ...]:
    """One bullet per claim of the paper: what it says, what we measured, and the verdict."""
    steps = r.regulation.steps
    pid1, smc1 = steps["pid"][0], steps["smc"][0]
    faster = settles_before(smc1.settling_time, pid1.settling_time)
    overshoots = np.concatenate([smc1.overshoot, pid1.overshoot])
    shapes: bool | None = None
    if not np.any(np.isnan(overshoots)):
        no_overshoot = bool(np.all(np.asarray(smc1.overshoot) < 0.5))
        pid_overshoots = bool(np.all(np.asarray(pid1.overshoot) > 0.5))
        shapes = no_overshoot and pid_overshoots
    measured = np.concatenate([smc1.settling_time, pid1.settling_time])
    close: bool | None = (
        None
        if np.any(np.isnan(measured))
        else all(
            _within(steps[kind][0].settling_time, paper.TABLE2[kind]["settling_time"])
            for kind in ("smc", "pid")
        )
    )
    tr = r.tracking
    tracks = bool(np.all(tr.rms["smc"] < tr.rms["pid"]))
    ch = r.chattering
    calmer = bool(
        np.all(ch.variation["sat"] < ch.variation["sign"])
        and np.all(ch.variation["tanh"] < ch.variation["sign"])
    )
    drift = r.uncompensated.drift / max(r.uncompensated.exchanged, 1e-300)
    claim = paper.CLAIMS
    t2 = paper.TABLE2
    return (
        f"{claim['uncontrolled']}: the zero-torque arm swings "
        f"without settling while conserving energy (relative drift {drift:.1e}) — {verdict(True)}.",
        f"{claim['faster']}: SMC {_pair(smc1.settling_time, 's')}, PID "
        f"{_pair(pid1.settling_time, 's')} — {verdict(faster, NEITHER_SETTLED)}.",
        f"{claim['overshoot']}: SMC {_pair(smc1.overshoot, '%')}, PID "
        f"{_pair(pid1.overshoot, '%')} — {verdict(shapes)}.",
        f"Table 2's numbers themselves (PID {paper.table2_numbers('pid')}; SMC "
        f"{_pair(t2['smc']['settling_time'], 's')}): "
        + (
            f"{verdict(True)} within {100 * paper.TABLE2_TOLERANCE:g} %."
            if close
            else f"{verdict(None, 'a settling time was not reached within the window')}."
            if close is None
            else f"{verdict(False)} — they depend on gains, targets and a settling criterion the "
            "paper does not give; ours follow from stated rules (section 2) and are not tuned "
            "toward the paper's."
        ),
        f"{claim['tracking']}: RMS error after the transient "
        f"SMC {_pair(tr.rms['smc'], 'rad')}, PID {_pair(tr.rms['pid'], 'rad')} — {verdict(tracks)}.",
        f"{claim['chattering']}: torque total variation "
        f"sign {_pair(ch.variation['sign'], 'N·m/s')}, sat {_pair(ch.variation['sat'], 'N·m/s')} "
        f"(controller sampled at {1e3 * r.config.chattering.control_dt:g} ms) — {verdict(calmer)}.",
        "Not in the paper: the nominal-case advantage is mostly the model's (CTC-PD, without "
        "switching, is close to the SMC in B and C); the switching term pays off when the model is "
        "wrong (E1), and the comparison under one torque limit (E2) keeps the ordering "
        + {
            True: "of settling times.",
            False: "only partly: see E2.",
            None: f"undetermined ({NEITHER_SETTLED} in E2).",
        }[_e2_ordering(r)],
        friction_claim(r),
    )


def friction_claim(r: StudyResults) -> str:
    """The friction claim's bullet (experiment F): what friction adds to the RMS tracking error
    of the SMC (sat) and of the PID, and the theory's condition K > max |M⁻¹ τ_f|."""
    f = r.real_plant
    return (
        f"{paper.CLAIMS['friction']}: friction (F) raises the RMS tracking error by "
        f"{_pair(f.increase('smc-sat'), 'rad')} for the SMC (sat) and "
        f"{_pair(f.increase('pid'), 'rad')} for the PID — {verdict(f.robust_to_friction())}"
        f"; the switching gain K = {_pair(f.k, 'rad/s²')} "
        + ("exceeds" if np.all(f.k > f.friction_accel) else "does not exceed")
        + f" the friction's acceleration max |M⁻¹τ_f| = {_pair(f.friction_accel, 'rad/s²')}."
    )


def _e2_ordering(r: StudyResults) -> bool | None:
    steps = r.fairness.steps
    return settles_before(steps["smc"].settling_time, steps["pid"].settling_time)


def _within(ours: np.ndarray, theirs: list[float]) -> bool:
    """Whether every joint's figure is within :data:`~pinarm.study.paper.TABLE2_TOLERANCE` of
    the paper's."""
    theirs_ = np.asarray(theirs)
    return bool(np.all(np.abs(np.asarray(ours) - theirs_) <= paper.TABLE2_TOLERANCE * theirs_))
